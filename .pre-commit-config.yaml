# pre-commit with local hooks only: nothing is fetched, everything runs from .venv
# (scripts/bootstrap.sh test installs ruff and pre-commit). `.venv/bin/pre-commit install`
# runs them before each commit; `.venv/bin/pre-commit run --all-files` runs them on the tree.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: quick-tests
        name: the quick tests (pytest)
        entry: .venv/bin/python -m pytest -q -x
        language: system
        pass_filenames: false
        always_run: false
        files: ^(hairvtk|tests|examples|docs)/
        stages: [pre-commit]
