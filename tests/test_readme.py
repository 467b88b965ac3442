"""The README's Python examples run as written."""

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parent.parent / "README.md"
BLOCKS = re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), re.S)


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_readme_python_block_runs(index, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(BLOCKS[index], f"README block {index}", "exec"), {})


#: The README's test command, which CI runs exactly: the full run.
FULL_RUN = "scripts/bootstrap.sh test && .venv/bin/python -m pytest --all"


def test_readme_has_the_two_quick_start_commands():
    text = README.read_text(encoding="utf-8")
    assert "scripts/bootstrap.sh && .venv/bin/hairvtk render --preset fig13 -o fig13.png" in text
    assert f"\n{FULL_RUN}\n" in text
    assert "\n## Tests\n" in text  # the quick start links to it: the quick set and the full run
    ci = (README.parent / ".ci" / "run").read_text(encoding="utf-8")
    assert [line for line in ci.splitlines() if "python -m pytest" in line] == [FULL_RUN]
