"""VTK's own messages kept off the terminal: hairvtk reports one line instead.

:func:`quiet_vtk` is the one way hairvtk silences VTK (a base mesh read by
pyvista, :mod:`hairvtk.mesh.bases`; hair as VTK polylines,
:mod:`hairvtk.io.vtk_lines`).
"""

from __future__ import annotations

import contextlib
import logging
import re
import warnings

#: The first line of a VTK message: ``ERROR: In vtkX.cxx, line 12`` (or ``Generic Warning: ...``).
_WHERE = re.compile(r"^[A-Za-z][\w ]*: In .*, line \d+$")
#: The sender before a message's text: ``vtkXMLParser (0x55d0c0ffee00): ``.
_SENDER = re.compile(r"^vtk\w+ \(0x[0-9a-fA-F]+\): ")


def vtk_alerts(text: str) -> list:
    r"""The first line of each message's text in what VTK's output window wrote.

    Parameters
    ----------
    text : str
        A ``vtkStringOutputWindow``'s output: messages of a where line
        (``ERROR: In file, line n``) and the sender's text, blank lines between.

    Returns
    -------
    list of str
        Each message's first line of text, without its where line and sender.

    Examples
    --------
    >>> vtk_alerts("ERROR: In a.cxx, line 3\nvtkXMLParser (0x1f): Error parsing XML\nat 1\n\n"
    ...            "Generic Warning: In b.cxx, line 9\nError reading binary data!\n\n")
    ['Error parsing XML', 'Error reading binary data!']
    """
    alerts = []
    for block in re.split(r"\n\s*\n", text):
        lines = [line.strip() for line in block.splitlines() if line.strip()]
        if lines and _WHERE.match(lines[0]):
            lines = lines[1:]
        if lines:
            alerts.append(_SENDER.sub("", lines[0]))
    return alerts


@contextlib.contextmanager
def quiet_vtk():
    """Silence VTK (and pyvista's logging of it) inside the block; collect its messages.

    VTK prints its errors and warnings to the terminal (its logger and its
    output window) and pyvista forwards them to Python's root logger and as
    warnings; a caller that turns a failure into one line of its own wants
    none of that. Inside the block VTK's output window is a string window and
    its logger's terminal output is off; warnings raised inside the block
    become errors (a reader's complaint means a bad file).

    Yields
    ------
    list of str
        Receives the first line of each message: what Python's root logger
        got inside the block, then, when the block ends, each VTK message
        (:func:`vtk_alerts`), generic warnings among them.
    """
    from ._vtk import vtkLogger, vtkOutputWindow, vtkStringOutputWindow

    messages = []

    def keep(record):
        messages.append(record.getMessage().strip().splitlines()[0] if record.getMessage() else "")
        return False

    catcher = vtkStringOutputWindow()
    previous = vtkOutputWindow.GetInstance()
    verbosity = vtkLogger.GetCurrentVerbosityCutoff()
    vtkOutputWindow.SetInstance(catcher)
    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    root = logging.getLogger()
    root.addFilter(keep)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            yield messages
    finally:
        root.removeFilter(keep)
        vtkOutputWindow.SetInstance(previous)
        vtkLogger.SetStderrVerbosity(verbosity)
        messages.extend(vtk_alerts(catcher.GetOutput()))
