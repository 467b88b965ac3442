"""Hair that moves: strands as inextensible chains with bending stiffness, position-based.

Each substep takes the bending implicitly (backward Euler on the discrete
Euler-Bernoulli energy, one banded solve along every chain), projects the
lengths back (Goldenthal et al.'s fast projection), collides with the base
and takes the velocities from the positions (Müller et al.'s position-based
dynamics, in XPBD's small-steps split).

numpy only, no VTK. :func:`simulate` steps a groom's guides in time and
returns an :class:`Animation` whose frame 0 is the groom; the children of an
``interpolate`` modifier follow their guides, and the modifiers after it run
on every frame. The model and its references are in :mod:`.solver`; the
evenly spaced chains it steps, and how the guides' own points follow them, in
:mod:`.follow`; what is stepped and how each frame's groom is made from it (the
:class:`Rig`) in :mod:`.rig`; collisions with the base in :mod:`.colliders`; wind in
:mod:`.wind`. Self-collision is not modelled.
"""

from .animation import (
    DAMPING,
    METERS_PER_UNIT,
    STIFFNESS,
    Animation,
    Simulation,
    auto_substeps,
    check_settings,
    default_gravity,
    meters_per_unit,
    rigidity_of,
    simulate,
)
from .colliders import (
    Collider,
    GridCollider,
    PlaneCollider,
    SphereCollider,
    TorusCollider,
    collider_for,
)
from .rig import Rig
from .solver import Chains
from .wind import Wind

__all__ = ["Animation", "Chains", "Collider", "DAMPING", "GridCollider", "METERS_PER_UNIT",
           "PlaneCollider", "Rig", "STIFFNESS", "Simulation", "SphereCollider", "TorusCollider",
           "Wind", "auto_substeps", "check_settings", "collider_for", "default_gravity",
           "meters_per_unit", "rigidity_of", "simulate"]
