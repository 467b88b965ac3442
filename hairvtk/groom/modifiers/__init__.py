"""The modifier stack: grooming operations on strand curves, after the paper's growth.

Grooming tools (Blender's hair node groups, Houdini's groom, XGen's
modifiers) shape hair with a few operations on curves. Each is a class here
that converts to and from a plain dict (:attr:`hairvtk.HairParams.modifiers`
stores the dicts, in order):

* :class:`Interpolate` guides and children,
* :class:`Clump` strands pulled towards their cluster's guide curve,
* :class:`Curl` a helix around the strand,
* :class:`Frizz` seeded noise growing along the strand,
* :class:`Cut` trims strands to a fraction of their length,
* :class:`Gravity` bends strands towards a world direction, keeping length.

:func:`apply_modifiers` runs a stack on :class:`~hairvtk.groom.Curves`
(vectorized over all strands and points: numpy only), :func:`modify` on any
:class:`~hairvtk.Groom` (a loaded one too).

The face of the package: the modifiers' parameter schema is in
:mod:`~hairvtk.groom.modifiers.schema`, the strands while a stack runs and
the kernels on them in :mod:`~hairvtk.groom.modifiers.state`, the threads
that share their blocks in :mod:`~hairvtk.groom.modifiers.pool`, and the
stack in :mod:`~hairvtk.groom.modifiers.stack`; each modifier has its
module (:mod:`~hairvtk.groom.modifiers.clump`, ``interpolate``, ``length``,
``shape``).

**Working state.** While a stack runs the strands are planar arrays
``(3, n, m)`` of points relative to their roots (the roots float64, apart),
float32 for points on the curve (:data:`~hairvtk.groom.modifiers.state.DENSE_DTYPE`),
and every modifier works through them in blocks of strands that stay in the
CPU cache (:func:`~hairvtk.groom.modifiers.pool.blocks`), in place, two
threads sharing the blocks (:func:`~hairvtk.groom.modifiers.pool.each_block`).
Random draws are made for all strands before the blocks, so the result does
not depend on the block size or the threads.

**Points along a strand.** A modifier that moves points off the paper's
control polygon (curl, frizz, cut, gravity) works on points *on the
centreline*: the stack first samples every strand's centreline at ``m``
points of even arc length, ``m`` the largest of the strand's own count,
``4 parts + 1`` (:data:`~hairvtk.groom.modifiers.length.POINTS_PER_SPAN`
per span of the paper's centreline), 16 points per curl turn and 6 per
frizz kink over the longest strand (capped at :data:`~hairvtk.groom.modifiers.stack.MAX_POINTS`).
Clump and interpolate alone combine control points linearly, which combines the curves exactly, and
keep the strands' own points. The result is the tube's control polygon (``through_points=False``, as
the paper's ring centres are): a polygon of 16 points a turn is within 0.1 % of its degree-2
B-spline's radius once widened (see :class:`Curl`), and the tube needs no interpolation matrix per
point count. The tessellation along the strand follows: ``samples_along = max(params.samples_along,
m)``, one ring of the tube per control point, so what a modifier asks for is what the tube shows.

**Seeds.** Modifier ``i`` of the stack draws from its own generator,
``SeedSequence(seed, spawn_key=(13, i))``: changing one modifier changes
no other's draws, and the paper's growth draws nothing from them.

**Length scale.** With ``length_scale="base"`` the lengths of a groom
(``length_range``, ``rest_angle_range``, ``thickness`` and every length
parameter of its modifiers; frequencies per unit length inversely) are
fractions of the base's size (plane side, sphere radius, torus major
radius, mesh diagonal). Hair longer than ten times the base's size gets a
warning.
"""

from .clump import Clump
from .interpolate import Interpolate
from .length import Cut, Gravity
from .schema import MODIFIERS, Modifier, check_modifiers
from .shape import Curl, Frizz
from .stack import apply_modifiers, modifier_rng, modify, stack_memory, strand_points
from .state import Sizes

#: The window's slider for each modifier's main parameter: ``{type: (key, (low, high), integer)}``.
SLIDERS = {
    "interpolate": ("count", (100, 50000), True),
    "clump": ("tightness", (0.0, 1.0), False),
    "curl": ("radius", (0.0, 20.0), False),
    "frizz": ("amplitude", (0.0, 10.0), False),
    "cut": ("fraction", (0.05, 1.0), False),
    "gravity": ("strength", (0.0, 5.0), False),
}

__all__ = ["MODIFIERS", "SLIDERS", "Clump", "Curl", "Cut", "Frizz", "Gravity", "Interpolate",
           "Modifier", "Sizes", "apply_modifiers", "check_modifiers", "modify", "modifier_rng",
           "stack_memory", "strand_points"]
