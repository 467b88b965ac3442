"""The notebooks run from top to bottom and print no warning (issue 5).

Each notebook is executed with nbclient in a temporary copy (the saved one,
with its outputs, is left alone), from the notebooks folder so relative paths
resolve as they do for a reader, each in a fresh kernel of its own. In a full
run they all start at the session's first test, two kernels at a time, beside
the other tests (the ``executions`` fixture in conftest.py), and each test here
waits for its own notebook. Every output (streams, text, HTML, markdown) is
searched for warning text, including VTK's "bad X server connection".
"""

import sys
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
NAMES = ["messy_vs_combed.ipynb", "density.ipynb", "sweep.ipynb", "real_hair.ipynb",
         "grooming.ipynb", "dynamics.ipynb"]
FORBIDDEN = ("warning", "bad x server", "traceback")


def output_texts(notebook):
    """Every piece of text a notebook's outputs show, with the cell index."""
    for index, cell in enumerate(notebook.cells):
        for output in cell.get("outputs", []):
            if output.get("output_type") == "stream":
                yield index, output.get("name", "stream"), output.get("text", "")
            elif output.get("output_type") == "error":
                yield index, "error", "\n".join(output.get("traceback", []))
            for mime, value in output.get("data", {}).items():
                if mime.startswith("text/") or mime == "application/json":
                    yield index, mime, value if isinstance(value, str) else "".join(value)


def run(path: Path, workdir: Path, env: dict | None = None, log: Path | None = None):
    """Execute a notebook in a fresh kernel (which sets its own VTK window variable), with
    the environment ``env`` (default: this process's). ``log``: a file for the kernel
    process's own output (its logging; the notebook's streams come through the kernel's
    messages), which otherwise goes where this process's file descriptors 1 and 2 point when
    the kernel starts: in a test run, the capture of whichever test runs then."""
    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(workdir)}})
    options = {} if env is None else {"env": env}
    if log is None:
        client.execute(**options)
        return notebook
    with open(log, "ab") as out:
        client.execute(stdout=out, stderr=out, **options)
    return notebook


@pytest.mark.parametrize("name", NAMES)
def test_saved_notebook_has_outputs_and_no_warnings(name):
    notebook = nbformat.read(NOTEBOOKS / name, as_version=4)
    code = [cell for cell in notebook.cells if cell.cell_type == "code"]
    assert code and all(cell.get("execution_count") for cell in code), "saved without running"
    assert any(o.get("output_type") == "display_data" and "image/png" in o.get("data", {})
               for cell in code for o in cell.get("outputs", [])), "saved without its figures"
    for index, kind, text in output_texts(notebook):
        assert not any(word in text.lower() for word in FORBIDDEN), (index, kind, text[:300])


@pytest.mark.parametrize("name", NAMES)
def test_notebook_executes_without_errors_or_warnings(name, executions):
    executed = executions(name)
    errors = [o for cell in executed.cells for o in cell.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors, "\n".join("\n".join(o["traceback"]) for o in errors)
    for index, kind, text in output_texts(executed):
        assert not any(word in text.lower() for word in FORBIDDEN), (index, kind, text[:300])
    stderr = [text for _, kind, text in output_texts(executed) if kind == "stderr"]
    assert not stderr, stderr


if __name__ == "__main__":  # python tests/test_notebooks.py NAME...: execute and save in place
    for name in sys.argv[1:] or NAMES:
        path = NOTEBOOKS / name
        executed = run(path, NOTEBOOKS)
        nbformat.write(executed, path)
        print("saved", path)
