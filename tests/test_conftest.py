"""The suite's own rules (tests/conftest.py): under CI a skip for a missing dependency fails."""

import os
import subprocess
import sys
from pathlib import Path

TESTS = Path(__file__).resolve().parent


def test_a_skip_fails_under_ci_unless_the_test_cannot_run_there(tmp_path):
    (tmp_path / "test_inner.py").write_text(
        "import pytest\n\n"
        "def test_missing():\n    pytest.importorskip('no_such_module_here')\n\n"
        "def test_elsewhere():\n    pytest.skip(\"madvise and /proc are Linux's\")\n\n"
        "@pytest.mark.xfail(reason='known', strict=True)\n"
        "def test_known():\n    assert False\n\n"
        "def test_runs():\n    pass\n")
    (tmp_path / "test_module.py").write_text("import pytest\n\n"
                                             "pytest.importorskip('no_such_module_here')\n")
    outcomes = {}
    for ci in ("true", ""):
        env = dict(os.environ, CI=ci, PYTHONPATH=f"{TESTS}{os.pathsep}{TESTS.parent}")
        result = subprocess.run(  # as .ci/run runs the suite, with this suite's conftest.py
            [sys.executable, "-m", "pytest", "-p", "conftest", "-p", "no:cacheprovider",
             "-p", "no:xvfb", "--continue-on-collection-errors", "-q", "-rs", "."],
            cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)
        outcomes[ci] = result.stdout.strip().splitlines()[-1]
        assert result.returncode == (1 if ci else 0), result.stdout
    # under CI the missing module fails (the test's and the module's); the other system stands
    assert outcomes["true"].startswith("1 failed, 1 passed, 1 skipped, 1 xfailed, 1 error")
    assert outcomes[""].startswith("1 passed, 3 skipped, 1 xfailed")
