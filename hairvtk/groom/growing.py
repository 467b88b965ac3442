"""Growing the paper's groom from its parameters: :func:`grow`, its guides, its base, its size.

:func:`grow` checks the memory guard (:mod:`hairvtk.groom.memory`), grows the
paper's strands on the base (:func:`grow_guides`: the roots, the twist of
Figure 9, a density map), runs the modifier stack
(:mod:`hairvtk.groom.modifiers`) and hands the strands to a
:class:`~hairvtk.groom.model.Groom`. The plane, sphere and torus are made
here; a mesh file as base is read above this layer and handed in as its
:class:`~hairvtk.groom.shapes.Shape` (``shape=``, what :func:`hairvtk.grow`
does).
"""

from __future__ import annotations

import numpy as np

from . import tubes
from .curves import Curves
from .density_map import read_density_map, sample_density
from .errors import ParamError
from .growth import combed_directions, ring_offsets
from .memory import check_memory, check_output, growth_bytes, params_bytes
from .model import Groom
from .modifiers import apply_modifiers, stack_memory
from .params import BASES, HairParams
from .roots import place_roots
from .shapes import base_shape

__all__ = ["estimate_bytes", "grow", "grow_guides", "make_shape"]


def make_shape(params: HairParams, *, shape=None):
    """The base :class:`~hairvtk.groom.shapes.Shape` of ``params``.

    Parameters
    ----------
    params : HairParams
    shape : Shape, optional
        The base already read, for a mesh-file base (``params.base`` a path):
        the groom layer reads no mesh files, :func:`hairvtk.mesh.bases.mesh_shape`
        does (as :func:`hairvtk.grow` does before it calls :func:`grow`).

    Returns
    -------
    Shape
        The plane, sphere or torus of ``params`` (built once and shared), or ``shape``.

    Raises
    ------
    ParamError
        A mesh-file base without its ``shape``; a ``shape`` for a named base.
    """
    if params.base in BASES:
        if shape is not None:
            raise ParamError(f"shape is for a mesh-file base; base {params.base!r} is made here")
        return base_shape(params.base, size=params.base_size, resolution=params.base_resolution,
                          minor_radius=params.minor_radius)
    if shape is None:
        raise ParamError(f"base {params.base!r} is a mesh file, which the groom layer does not "
                         f"read: pass shape=hairvtk.mesh.bases.mesh_shape(base, size=base_size), "
                         f"or grow with hairvtk.grow, which reads it")
    return shape


def grow(params: HairParams | None = None, *, progress: bool | None = None,
         tessellate: bool | None = None, output: str = "tubes", shape=None, **changes) -> Groom:
    """Grow the paper's groom: clusters of twisted NURBS strands on a base.

    The memory guard refuses a groom over the limit (``params.max_memory``,
    default half the available memory) before its work: the growth from the
    parameters alone, a modifier stack once the guides are grown and before
    any modifier runs (:mod:`hairvtk.groom.memory`).

    Parameters
    ----------
    params : HairParams, optional
        The parameters (default ``HairParams()``); keyword ``changes`` replace fields.
    progress : bool, optional
        Show a tqdm bar while tessellating; by default only for large grooms on a terminal.
    tessellate : bool, optional
        Evaluate the strand surfaces now (default: for ``output="tubes"``).
        With ``False`` the curves, roots and centrelines are ready at once and
        :attr:`Groom.points` / :attr:`Groom.normals` are evaluated on first
        use (a level-of-detail render that never needs the full tessellation
        skips it).
    output : str, default: "tubes"
        What the groom is made for, which the memory guard counts: its tubes
        (a mesh, a picture), only its curves (``"curves"``), or a curve file
        (its suffix, ``".hair"``, ``".usdc"``: the curves and what its writer
        takes, :data:`~hairvtk.groom.memory.WRITERS`); only tubes are tessellated here.
    shape : Shape, optional
        A mesh-file base, read (:func:`make_shape`); :func:`hairvtk.grow` reads it.
    **changes
        Fields of :class:`HairParams` to replace in ``params`` (e.g. ``clusters=10``),
        validated as :meth:`HairParams.replace` does.

    Returns
    -------
    Groom
        The grown groom: its guides' roots and ring centres, the strands after
        the modifier stack, and (with ``tessellate``) their tube surfaces.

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
    if params is None:
        params = HairParams()
    if not isinstance(params, HairParams):
        raise TypeError(f"params must be a HairParams, got {type(params).__name__}")
    if changes:
        params = params.replace(**changes)
    check_output(output)
    if tessellate is None:
        tessellate = output == "tubes"
    elif tessellate and output != "tubes":
        raise ValueError(f"tessellate=True makes tubes, which output={output!r} does not count")
    check_memory(params, output=output)
    strands, shape = grow_guides(params, shape=shape)
    strands, samples_along = apply_modifiers(strands, params, shape=shape, output=output)
    groom = Groom(strands, through_points=False, base=shape, params=params,
                  samples_along=samples_along, samples_around=params.samples_around,
                  rings=params.rings)
    if tessellate:
        groom.tessellate(progress=progress)
    return groom


def grow_guides(params: HairParams, *, shape=None):
    """The paper's strands of ``params``, before its modifier stack: ``(Curves, Shape)``.

    Parameters
    ----------
    params : HairParams
    shape : Shape, optional
        A mesh-file base, read (:func:`make_shape`).

    Returns
    -------
    strands : Curves
        ``parts + 1`` ring centres a strand, ``point_data["radius"]`` and
        ``curve_data`` ``root``, ``direction``, ``cluster_id``, ``root_uv``
        (in absolute lengths: ``length_scale`` is the stack's).
    shape : Shape
        The base.
    """
    shape = make_shape(params, shape=shape)
    root_rng, twist_rng, density_rng = (np.random.default_rng(s)
                                        for s in np.random.SeedSequence(params.seed).spawn(3))
    n_c, per = params.clusters, params.strands_per_cluster
    cluster_ids = np.repeat(np.arange(n_c, dtype=np.int32), per)
    roots, normals, uv = place_roots(shape, n_c, per, root_rng, mode=params.roots)
    if params.style == "messy":
        draws = twist_rng.random((n_c * per, params.parts, 3))
    else:  # combed: one draw per cluster, shared by its strands
        draws = np.repeat(twist_rng.random((n_c, params.parts, 3)), per, axis=0)
    keep_draws = density_rng.random(n_c * per)
    if params.density_map is not None:
        keep = keep_draws < sample_density(read_density_map(params.density_map), uv)
        if not keep.any():
            raise ParamError(f"density_map leaves no strand: {params.density_map!r} is black "
                             f"wherever the {len(keep)} roots fall; lighten it or add clusters")
        roots, normals, uv, draws, cluster_ids = (a[keep] for a in (roots, normals, uv, draws,
                                                                     cluster_ids))
    if params.style == "combed":  # parallel copies within a cluster (see combed_directions)
        normals = combed_directions(normals, cluster_ids)
    offsets = ring_offsets(normals, draws, length_range=params.length_range,
                           rest_angle_range=params.rest_angle_range, twist=params.twist)
    centers = roots[:, None, :] + offsets
    k = params.parts + 1
    radius = np.broadcast_to(tubes.taper_radii(params.thickness, params.taper, k),
                             (len(roots), k)).reshape(-1)
    strands = Curves.from_array(centers, point_data={"radius": radius},
                                curve_data={"root": roots, "direction": normals,
                                            "cluster_id": cluster_ids, "root_uv": uv})
    return strands, shape


def estimate_bytes(params: HairParams, *, output: str = "tubes", shape=None) -> int:
    """Estimated bytes of the groom at its peak, before it is grown (arrays and working space).

    Parameters
    ----------
    params : HairParams
        Its strands (``clusters * strands_per_cluster``), ``parts``,
        tessellation (``samples_along``, ``samples_around``) and modifier stack.
    output : str, default: "tubes"
        What the groom is made for (:data:`~hairvtk.groom.memory.OUTPUTS`): its tubes, its curves,
        or a curve file (``".usdc"``, a key of :data:`~hairvtk.groom.memory.WRITERS`).
    shape : Shape, optional
        A mesh-file base, read (:func:`make_shape`), for a stack's guides.

    Returns
    -------
    int
        Without a stack, the growth and what is made: :func:`~hairvtk.groom.memory.tube_bytes` of
        the tubes plus the random draws and one block's working space, or
        the larger of :func:`~hairvtk.groom.memory.growth_bytes` and the curves with their
        writer's bytes (:func:`~hairvtk.groom.memory.output_bytes`). With a stack, the largest
        step of :func:`hairvtk.groom.modifiers.stack_memory`, which needs the guides:
        they are grown here (the paper's growth, a small part of the groom).

    Examples
    --------
    >>> from hairvtk import HairParams
    >>> from hairvtk.groom.modifiers import Curl
    >>> params = HairParams(clusters=10, strands_per_cluster=10, parts=4)
    >>> curled = params.replace(modifiers=[Curl(radius=1, frequency=0.5)])
    >>> estimate_bytes(params, output="curves") < estimate_bytes(params) < estimate_bytes(curled)
    True
    """
    check_output(output)
    if not params.modifiers:
        return params_bytes(params, output)
    guides, shape = grow_guides(params, shape=shape)
    steps = stack_memory(guides, params, shape=shape, output=output)
    return max([growth_bytes(params)] + [step.n_bytes for step in steps])
