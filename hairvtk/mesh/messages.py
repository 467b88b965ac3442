"""VTK's own messages kept off the terminal: hairvtk reports one line instead."""

from __future__ import annotations

import contextlib
import logging
import warnings


@contextlib.contextmanager
def quiet_vtk():
    """Silence VTK and pyvista's reports of VTK errors inside the block; collect them.

    VTK prints its errors to the terminal (its logger) and pyvista forwards
    them to Python's root logger and as warnings; a caller that turns a
    failure into one line of its own wants none of that. Yields a list that
    receives the first line of each VTK message; warnings raised inside the
    block become errors (a reader's complaint means a bad file).
    """
    import pyvista as pv

    messages = []

    def keep(record):
        messages.append(record.getMessage().strip().splitlines()[0] if record.getMessage() else "")
        return False

    root = logging.getLogger()
    root.addFilter(keep)
    try:
        with pv.vtk_verbosity("off"), warnings.catch_warnings():
            warnings.simplefilter("error")
            yield messages
    finally:
        root.removeFilter(keep)
