#!/usr/bin/env bash
# Build the manual into docs/_build/html, from scratch: the gallery's examples and the notebooks
# are run, the API pages written from each package's __all__, with warnings as errors (a broken
# cross-reference, a missing API page, a failing example or notebook fails the build). Offline:
# nothing is fetched. Needs the docs extra (scripts/bootstrap.sh test installs it).
#   scripts/docs.sh            build
#   scripts/docs.sh -j 2       extra arguments go to sphinx-build
set -euo pipefail
cd "$(dirname "$0")/.."
python="${PYTHON:-.venv/bin/python}"
"$python" -c "import sphinx, numpydoc, sphinx_gallery, myst_nb, pydata_sphinx_theme" \
  2>/dev/null || { echo "docs: the docs extra is missing: pip install -e '.[docs]'" >&2; exit 2; }

rm -rf docs/_build docs/auto_examples docs/api/generated docs/api/modules docs/jupyter_execute \
       docs/sg_execution_times.rst
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"
export VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow  # off-screen through Mesa's EGL, no X
export PYVISTA_OFF_SCREEN=true MPLBACKEND=agg
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1      # the examples' Dask workers and notebooks share 2 cores
if [ -z "${HAIRVTK_BPY_PYTHON:-}" ] && [ -x .venv-blender/bin/python ]; then
  export HAIRVTK_BPY_PYTHON="$PWD/.venv-blender/bin/python"  # Blender for the .blend example
fi
start=$(date +%s)
"$python" -m sphinx -b html -W --keep-going -n -q -j 2 "$@" docs docs/_build/html
echo "docs: built docs/_build/html in $(( $(date +%s) - start )) s" >&2
