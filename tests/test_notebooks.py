"""The notebooks run from top to bottom and print no warning (issue 5).

Each notebook is executed with nbclient in a temporary copy (the saved one,
with its outputs, is left alone), from the notebooks folder so relative paths
resolve as they do for a reader; each in a fresh kernel of its own, two kernels
at a time (the ``executions`` fixture: each kernel spends much of its time on
one core), and each test waits for its notebook. Every output (streams, text,
HTML, markdown) is searched for warning text, including VTK's "bad X server
connection".
"""

import os
import shutil
import sys
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
NAMES = ["messy_vs_combed.ipynb", "density.ipynb", "sweep.ipynb", "real_hair.ipynb", "grooming.ipynb"]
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


def run(path: Path, workdir: Path):
    """Execute a notebook in a fresh kernel (which sets its own VTK window variable)."""
    notebook = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(workdir)}})
    client.execute()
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


@pytest.fixture(scope="module")
def executions(tmp_path_factory):
    """``executions(name)``: the notebook executed (started with all the others, two at a
    time, when the first test asks for one)."""
    from concurrent.futures import ThreadPoolExecutor

    pool = ThreadPoolExecutor(max_workers=2, thread_name_prefix="notebook")
    futures = {}

    def executed(name):
        if not futures:
            for each in NAMES:  # the folders made here, the kernels run in the pool's threads
                folder = tmp_path_factory.mktemp(each.removesuffix(".ipynb"))
                work = folder / "notebooks"
                work.mkdir()
                shutil.copy(NOTEBOOKS / each, work / each)
                if (NOTEBOOKS.parent / "data").is_dir():  # notebooks read ../data/density/*.png
                    os.symlink(NOTEBOOKS.parent / "data", folder / "data")
                futures[each] = pool.submit(run, work / each, work)
        return futures[name].result()

    yield executed
    for future in futures.values():
        future.cancel()
    pool.shutdown(wait=True)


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
