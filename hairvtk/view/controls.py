"""The controls a scene offers, as data: what each is, and the ranges of the fixed ones.

A :class:`Control` says what :meth:`hairvtk.view.scene.Scene.set` takes and how a front end
shows it (a slider, a toggle, a choice, a colour, a clock); :class:`ControlError` names a
control a scene does not have. The window, the web page and the player each lay out a
scene's :meth:`~hairvtk.view.scene.Scene.controls` from these; the scene checks the values.
No toolkit here.
"""

from __future__ import annotations

import dataclasses

#: The paper's sliders (its Figure 17), in its order: name, range, integer?
PARAM_SLIDERS = (
    ("rest_angle_range", (0.0, 120.0), False),
    ("parts", (1, 30), True),
    ("length_range", (1.0, 120.0), False),
    ("strands_per_cluster", (1, 200), True),
    ("clusters", (1, 400), True),
)
#: Range of a live simulation's wind sliders (length units / s^2) and of its gravity slider
#: (times the gravity it started with).
WIND_RANGE, GRAVITY_RANGE = (-3000.0, 3000.0), (0.0, 3.0)
#: Longest control name a scene looks at (a browser can send anything).
MAX_NAME = 64


class ControlError(ValueError):
    """A name that is not one of the scene's controls (the message names it)."""


@dataclasses.dataclass(frozen=True)
class Control:  # numpydoc ignore=PR02
    """One control a scene offers.

    Parameters
    ----------
    name, label : str
        What :meth:`~hairvtk.view.scene.Scene.set` takes, and what a front end shows.
    kind : {"slider", "toggle", "choice", "color", "clock"}, default: "slider"
        ``"color"`` takes a colour's text; ``"clock"`` is a live simulation's time (forward only).
    low, high : float, default: 0.0, 1.0
        A slider's range (a limit too when ``bounded``).
    integer : bool, default: False
    choices : tuple of str, default: ()
        A ``"choice"``'s values.
    group : {"view", "params", "modifier", "motion"}, default: "view"
        ``"params"`` regrows the paper's hair, ``"modifier"`` sets the stack, ``"motion"``.
    main : bool, default: True
        A modifier's main parameter (the window shows those only).
    bounded : bool, default: False
        Values outside ``low``-``high`` are refused.
    """

    name: str
    label: str
    kind: str = "slider"
    low: float = 0.0
    high: float = 1.0
    integer: bool = False
    choices: tuple = ()
    group: str = "view"
    main: bool = True
    bounded: bool = False
