"""Growing and simulating on any base: a mesh base is made ready here, at the VTK edge.

The groom layer reads no mesh files and builds no distance fields (it
imports nothing of VTK). A :class:`~hairvtk.HairParams` whose ``base`` is a
mesh file is read here into its :class:`~hairvtk.groom.shapes.Shape`
(:func:`read_base`, through :func:`hairvtk.mesh.bases.mesh_shape`), and a
mesh base's signed distances, which a simulation collides with, are built
here (:func:`hairvtk.mesh.sdf.signed_distance_grid`); then the groom layer's
function runs on the arrays. :func:`hairvtk.grow`, :func:`hairvtk.simulate`
and :func:`hairvtk.estimate_bytes` are these. Importing this module loads no
VTK: a mesh is read only for a mesh base.
"""

from __future__ import annotations

from ..groom import growing
from ..groom.dynamics import animation
from ..groom.params import BASES, HairParams

__all__ = ["estimate_bytes", "grow", "read_base", "simulate", "simulation"]


def read_base(params: HairParams):
    """The base of ``params`` read from its mesh file, or ``None`` for a named base.

    Parameters
    ----------
    params : HairParams

    Returns
    -------
    Shape or None
        :func:`hairvtk.mesh.bases.mesh_shape` of ``params.base`` at
        ``params.base_size``; ``None`` for the plane, sphere and torus, which
        the groom layer makes.

    Raises
    ------
    ParamError
        The file is not a readable mesh or has no surface.
    """
    if params.base in BASES:
        return None
    from .bases import mesh_shape

    return mesh_shape(params.base, size=params.base_size)


def grow(params: HairParams | None = None, *, progress: bool | None = None,
         tessellate: bool | None = None, output: str = "tubes", **changes):
    """Grow the paper's groom on any base: :func:`hairvtk.groom.growing.grow`.

    A mesh base is read first.

    Parameters
    ----------
    params : HairParams, optional
        The parameters (default ``HairParams()``); keyword ``changes`` replace fields.
        A ``base`` that is a mesh file is read here (:func:`read_base`).
    progress, tessellate, output
        As for :func:`hairvtk.groom.growing.grow`.
    **changes
        Fields of ``params`` to replace.

    Returns
    -------
    Groom

    Raises
    ------
    MemoryLimitError
        The groom, or a step of its modifier stack, would take more than the limit.

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> groom = grow(HairParams(clusters=4, strands_per_cluster=3, parts=4))
    >>> groom.roots.shape, groom.ring_centers.shape, groom.strands.n_curves
    ((12, 3), (12, 5, 3), 12)
    """
    params = _params(params, changes)
    return growing.grow(params, progress=progress, tessellate=tessellate, output=output,
                        shape=read_base(params))


def estimate_bytes(params: HairParams, *, output: str = "tubes") -> int:
    """:func:`hairvtk.groom.growing.estimate_bytes` on any base (a mesh base read first).

    Parameters
    ----------
    params : HairParams
    output : str, default: "tubes"
        As for :func:`hairvtk.groom.growing.estimate_bytes`.

    Returns
    -------
    int
        Estimated bytes of the groom at its peak.

    Examples
    --------
    >>> from hairvtk import HairParams, estimate_bytes
    >>> params = HairParams(clusters=10, strands_per_cluster=10, parts=4)
    >>> estimate_bytes(params, output="curves") < estimate_bytes(params)
    True
    """
    shape = read_base(params) if params.modifiers else None  # only a stack grows the guides
    return growing.estimate_bytes(params, output=output, shape=shape)


def simulate(groom_or_params, *, sdf=None, collide: bool = True, **settings):
    """Simulate on any base: :func:`hairvtk.groom.dynamics.simulate`, a mesh base made ready.

    A mesh-file base of ``HairParams`` is read (:func:`read_base`), and a mesh
    base's signed-distance grid built (:func:`hairvtk.mesh.sdf.signed_distance_grid`)
    when the hair collides with it.

    Parameters
    ----------
    groom_or_params : Groom, HairParams or Rig
    sdf : (origin, spacing, values), optional
        A mesh base's signed-distance grid (default: built here).
    collide : bool, default: True
        Collide with the base.
    **settings
        The settings of :func:`hairvtk.groom.dynamics.simulate` (``seconds``, ``fps``, ...).

    Returns
    -------
    Animation

    Examples
    --------
    >>> from hairvtk import HairParams, simulate
    >>> animation = simulate(HairParams(clusters=2, strands_per_cluster=2, parts=4), seconds=0.2)
    >>> animation.n_frames, animation.points.shape
    (7, (7, 20, 3))
    """
    shape, sdf = _ready(groom_or_params, sdf, collide)
    return animation.simulate(groom_or_params, sdf=sdf, collide=collide, shape=shape, **settings)


def simulation(groom_or_params, *, sdf=None, collide: bool = True, **settings):
    """A :class:`~hairvtk.groom.dynamics.Simulation` on any base (a mesh base made ready).

    Parameters
    ----------
    groom_or_params : Groom, HairParams or Rig
    sdf : (origin, spacing, values), optional
        A mesh base's signed-distance grid (default: built here).
    collide : bool, default: True
        Collide with the base.
    **settings
        The settings of :class:`~hairvtk.groom.dynamics.Simulation` (``fps``, ...).

    Returns
    -------
    Simulation
    """
    shape, sdf = _ready(groom_or_params, sdf, collide)
    return animation.Simulation(groom_or_params, sdf=sdf, collide=collide, shape=shape,
                                **settings)


def _params(params, changes) -> HairParams:
    if params is None:
        params = HairParams()
    if not isinstance(params, HairParams):
        raise TypeError(f"params must be a HairParams, got {type(params).__name__}")
    return params.replace(**changes) if changes else params


def _ready(source, sdf, collide):
    """``(shape, sdf)``: a mesh-file base and its distance grid.

    The mesh-file base of parameters read (for the groom layer's ``shape=``), and the distance grid
    of a mesh base the hair collides with.
    """
    shape = read_base(source) if isinstance(source, HairParams) else None
    base = shape if isinstance(source, HairParams) else getattr(source, "shape", None)
    if collide and sdf is None and base is not None and base.kind == "mesh":
        from .sdf import signed_distance_grid

        sdf = signed_distance_grid(base)
    return shape, sdf
