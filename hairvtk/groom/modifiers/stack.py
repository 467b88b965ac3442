"""The modifier stack: the modifiers of :mod:`hairvtk.groom.modifiers` run in order on strands.

:func:`apply_modifiers` resolves a stack (the modifiers' dicts, the length
scale, the points along a strand), has the memory guard count every step
(:func:`stack_memory`), builds the working :class:`~hairvtk.groom.modifiers.state.State`
and runs each modifier on it with its own generator (:func:`modifier_rng`);
:func:`modify` does it for any :class:`~hairvtk.Groom`. The rules (points
along a strand, seeds, the length scale) are in the package's notes
(:mod:`hairvtk.groom.modifiers`).
"""

from __future__ import annotations

import warnings

import numpy as np

from ..._checks import check_array
from ...nurbs.basis import local_basis
from ...nurbs.exact import banded
from .. import tubes
from .._pages import empty as fresh_array
from ..curves import Curves
from ..memory import FLOOR, Step, check_output, check_steps, curve_bytes, output_bytes
from ..model import Groom
from .length import POINTS_PER_SPAN
from .pool import block_work, each_block
from .schema import SEED_KEY, Modifier, check_modifiers
from .state import (
    CARRIED,
    DENSE_DTYPE,
    Sizes,
    State,
    arc_lengths,
    carried_rows,
    resample,
    state_bytes,
)

__all__ = ["apply_modifiers", "modify", "modifier_rng", "stack_memory", "strand_points"]


#: Most points along a strand a stack may ask for.
MAX_POINTS = 2048
#: Hair over this many times the base's size gets a warning.
WARN_SIZE = 10.0
#: Fine samples per span of a strand's centreline, sampled before resampling by arc length
#: (the chords of 32 samples a span sit within 1e-3 of a span's length of the curve).
FINE = 32


def modifier_rng(seed: int, index: int) -> np.random.Generator:
    """The generator of modifier ``index`` of a stack under ``seed``.

    Parameters
    ----------
    seed : int
        The stack's seed (a grown groom's ``params.seed``).
    index : int
        The modifier's place in the stack.

    Returns
    -------
    numpy.random.Generator
        From ``SeedSequence(seed, spawn_key=(SEED_KEY, index))``: independent of the
        growth's draws and of the other modifiers'.
    """
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(SEED_KEY, index)))


def _polygon_lengths(points):
    return np.linalg.norm(np.diff(points, axis=1), axis=-1).sum(axis=1)


def strand_points(modifiers, lengths, n_points: int) -> int:
    """The points along every strand a stack needs (the rule in the module's notes).

    Parameters
    ----------
    modifiers : sequence of Modifier
    lengths : (n,) ndarray
        Strand lengths.
    n_points : int
        Points each strand has now.

    Returns
    -------
    int
        ``n_points`` when no modifier needs points on the curve.
    """
    return _points_along(modifiers, lengths, n_points)[0]


def _points_along(modifiers, lengths, n_points: int, first_index: int = 0):
    """``(m, key)``: :func:`strand_points` and the parameter that asks for the most points.

    ``key`` is such as ``"modifiers[1].frequency"``, or None when the strands' own count (or 4 a
    span) rules.
    """
    m, key = n_points, None
    for i, modifier in enumerate(modifiers):
        if modifier.dense:
            m = max(m, POINTS_PER_SPAN * (n_points - 1) + 1)
        need = modifier.points_needed(lengths)
        name = "frequency" if "frequency" in modifier.values else modifier.main
        if need > MAX_POINTS:
            raise ValueError(f"modifiers[{first_index + i}].{name} needs {need} points along the "
                             f"longest strand "
                             f"(over {MAX_POINTS}), got {modifier.values[name]!r}; lower it or cut "
                             f"the hair first")
        if need > m:
            m, key = need, f"modifiers[{first_index + i}].{name}"
    return m, key


def _dense_state(strands, control, m, *, shape, params, curve_data, carried=None):
    """Every strand's centreline at ``m`` points of even arc length, and its radius there.

    And the ``carried`` values, ``{name: (n_points, w)}``: the strands' colour, opacity.

    The centreline is sampled at :data:`FINE` points a span and those chords
    resampled by arc length, block by block (:func:`~hairvtk.groom.modifiers.pool.blocks`),
    in :data:`~hairvtk.groom.modifiers.state.DENSE_DTYPE` relative to the root.
    """
    n, offsets = strands.n_curves, strands.offsets
    # enough to follow the original centreline (FINE samples per span), not the output's m
    fine_count = FINE * (int(strands.counts.max(initial=2)) - 1) + 1
    u = tubes.along_parameters(fine_count)
    roots = np.array(control[offsets[:-1]], dtype=float)
    radius_control = strands.point_attribute_per_point("radius", 1.0)
    xyz = fresh_array((3, n, m), DENSE_DTYPE)  # large and fresh: on ordinary pages (_pages)
    radius = fresh_array((n, m), DENSE_DTYPE)
    carried = carried or {}
    # the carried values follow the radius as more rows: the same B-spline, the same resampling
    widths = [values.shape[1] for values in carried.values()]
    extra = np.concatenate(list(carried.values()), axis=1) if carried else None
    extra_out = fresh_array((sum(widths), n, m), DENSE_DTYPE)
    for k, group in tubes.count_groups(strands.counts):  # over the (few) point counts
        # the basis's band (fixed-order sums, no BLAS: a strand's bits do not depend on its block)
        columns, weights, _ = local_basis(tubes.centerline_knots(k), tubes.centerline_degree(k), u,
                                          derivative=False)
        rows = np.arange(n)[group]
        index = offsets[:-1][rows][:, None] + np.arange(k)  # (g, k) control points
        # x, y, z relative to the root, radius, then the carried values
        values = np.empty((4 + sum(widths), len(rows), k), DENSE_DTYPE)
        values[:3] = (control[index] - roots[rows][:, None]).transpose(2, 0, 1)
        values[3] = radius_control[index]
        if extra is not None:
            values[4:] = extra[index].transpose(2, 0, 1)
        constant = np.all(values[3] == values[3, :, :1])  # a constant radius stays
        rows_sampled = len(values) if extra is not None else 3 if constant else 4

        def work(block):  # one block of strands
            fine = banded(columns, weights, values[:rows_sampled, block], axis=-1)  # (3+, c, fine)
            dense = resample(fine, m)[0]  # with the radius as a fourth row unless constant
            r = values[3, block, :1] if constant else dense[3]
            target = block if isinstance(group, slice) else rows[block]
            xyz[:, target], radius[target] = dense[:3], r
            if extra is not None:
                extra_out[:, target] = dense[4:]
        each_block(work, len(rows), max(m, fine_count))
    point_data, row = {}, 0
    for name, width in zip(carried, widths):
        point_data[name] = extra_out[row:row + width]
        row += width
    return State(roots, xyz, radius, dict(curve_data), shape=shape, dense=True, params=params,
                 point_data=point_data)


def apply_modifiers(strands: Curves, params=None, *, modifiers=None, shape=None, seed=None,
                    through_points: bool = False, samples_along=None, length_scale=None,
                    first_index: int = 0, memo: dict | None = None, output: str = "tubes",
                    max_memory: float | None = None, held: int = 0, samples_around=None):
    """Run a modifier stack on strands: ``(Curves, samples_along)``.

    Before any modifier runs, the memory guard adds up what every step of the
    stack will hold (:func:`stack_memory`) and refuses the stack when the
    largest is over the limit.

    Parameters
    ----------
    strands : Curves
        The strands; ``point_data["radius"]``, the strands' own ``color`` and
        ``opacity`` (point or curve attributes: resampled and combined as the
        radius is, so a colour along a strand stays along it) and
        ``curve_data`` (``root``, ``direction``, ``cluster_id``, ``root_uv``)
        are carried along; other point attributes are dropped.
    params : HairParams, optional
        Supplies ``modifiers``, ``seed``, ``samples_along``,
        ``samples_around``, ``max_memory``, ``density_map`` and ``length_scale``.
    modifiers : sequence of dict or Modifier, optional
        Instead of ``params.modifiers``.
    shape : Shape, optional
        The base (children are rooted on it; maps read its texture coordinates).
    seed : int, optional
        Instead of ``params.seed`` (default 0).
    through_points : bool, default: False
        How the strands' points define their centrelines (as for :class:`~hairvtk.Groom`).
    samples_along : int, optional
        Instead of ``params.samples_along`` (default 20).
    length_scale : {"absolute", "base"}, optional
        Instead of ``params.length_scale``.
    first_index : int, default: 0
        Where ``modifiers`` start in the whole stack (the seeds of modifier
        ``first_index + i``): the part of a stack after the guides, run on
        every frame of an animation (:mod:`hairvtk.groom.dynamics`).
    memo : dict, optional
        Kept between calls on strands of the same topology: the points along
        every strand, and what ``interpolate`` computes once (the children's
        roots, guides and weights, which depend on the guides' roots only).
    output : str, default: "tubes"
        What the strands are for, which the guard counts: their tubes, only
        their curves (``"curves"``), or a curve file (its suffix, ``".usdc"``:
        :data:`~hairvtk.groom.memory.WRITERS`).
    max_memory : float, optional
        The guard's limit in bytes, instead of ``params.max_memory`` (default:
        half the available memory).
    held : int, default: 0
        Bytes the caller keeps alive beside ``strands`` while the stack runs,
        counted by the guard.
    samples_around : int, optional
        The tubes' samples around (instead of ``params.samples_around``,
        default 20), for the guard's count of the tubes.

    Returns
    -------
    strands : Curves
        Equal point counts; the points are the tubes' control points.
    samples_along : int
        Rings along every tube: ``max(samples_along, points per strand)``
        when the stack resampled the strands, else ``samples_along``.

    Raises
    ------
    MemoryLimitError
        When a step of the stack would take more than the limit (one line
        naming the step and what to lower), before any modifier runs.

    Examples
    --------
    >>> import numpy as np
    >>> from hairvtk import HairParams, grow
    >>> from hairvtk.groom.modifiers import Curl
    >>> groom = grow(HairParams(clusters=2, strands_per_cluster=2, parts=4,
    ...                         modifiers=[Curl(radius=2, frequency=0.1)]))
    >>> plain = grow(HairParams(clusters=2, strands_per_cluster=2, parts=4))
    >>> steps = np.diff(plain.sample_centerlines(400), axis=1)
    >>> longest = max(np.linalg.norm(steps, axis=-1).sum(axis=1))
    >>> # 16 points a turn
    >>> bool(groom.samples_along == groom.strands.uniform_count() >= 16 * 0.1 * longest)
    True
    """
    plan = _plan(strands, params, modifiers=modifiers, shape=shape, through_points=through_points,
                 samples_along=samples_along, samples_around=samples_around,
                 length_scale=length_scale, first_index=first_index, memo=memo, output=output,
                 held=held)
    strands, stack, samples_along = plan.strands, plan.stack, plan.samples_along
    if not stack:
        _warn_size(strands, shape)
        return strands, samples_along
    if max_memory is None and params is not None:
        max_memory = params.max_memory
    check_steps(plan.steps, limit=max_memory)
    seed = (0 if params is None else params.seed) if seed is None else seed
    control, k, m, dense = plan.control, plan.k, plan.m, plan.dense
    polygon = Curves(control, strands.offsets, point_data=strands.point_data)
    carried = carried_rows(strands)  # the strands' own colour and opacity, as the radius
    if dense:
        state = _dense_state(polygon, control, m, shape=shape, params=params,
                             curve_data=strands.curve_data, carried=carried)
    else:
        state = State.from_points(control.reshape(-1, k, 3),
                                  strands.point_attribute_per_point("radius", 1.0).reshape(-1, k),
                                  dict(strands.curve_data), shape=shape, dense=False, params=params)
        state.point_data = {name: np.ascontiguousarray(values.reshape(-1, k, values.shape[1])
                                                       .transpose(2, 0, 1))
                            for name, values in carried.items()}
    for i, modifier in enumerate(stack, start=first_index):  # over the (few) modifiers
        try:
            state.memo, state.memo_key = memo, i
            state = modifier.apply(state, modifier_rng(seed, i))
        except ValueError as error:
            text = str(error)
            prefix = f"{modifier.kind}."
            text = text[len(prefix):] if text.startswith(prefix) else text
            raise ValueError(f"modifiers[{i}].{text}" if text != str(error) else
                             f"modifiers[{i}]: {text}") from None
    n, m = state.n, state.m
    out_along = max(samples_along, m) if dense else samples_along
    # the output's arrays, filled block by block: the points, radius and carried values in
    # float64, each written once, on both threads (no whole-array conversion after the blocks),
    # on ordinary pages when large (a fresh process's first touch of huge pages stalls: _pages)
    points = fresh_array((n, m, 3), float)
    radius = fresh_array((n, m), float)
    carried = {name: fresh_array((n, m, len(values)), float)
               for name, values in state.point_data.items()}
    infinite = []  # blocks whose points are not all finite (the output's one finite check)

    def _work(block):  # one block of strands
        xyz = sharpen(state.xyz[:, block]) if dense else state.xyz[:, block]
        for i in range(3):  # over the coordinates
            np.add(xyz[i], state.roots[block, i, None], out=points[block, :, i])
        if not np.isfinite(points[block]).all():
            infinite.append(block)
        radius[block] = state.radius[block]
        for name, values in state.point_data.items():  # (w, n, m) -> (n, m, w), within [0, 1]
            np.clip(values[:, block].transpose(1, 2, 0), 0.0, 1.0, out=carried[name][block])
    each_block(_work, n, m)
    if infinite:  # Curves' own message, naming a value
        check_array(points[min(infinite, key=lambda block: block.start)], "points")
    curve_data = dict(state.curve_data)
    curve_data["root"] = state.roots.copy()
    point_data = {"radius": radius.reshape(-1)}
    for name, values in carried.items():  # (n * m, w), or (n * m,)
        values = values.reshape(n * m, -1)
        point_data[name] = values[:, 0] if values.shape[1] == 1 else values
    out = Curves._from_checked(points.reshape(n * m, 3), np.arange(n + 1, dtype=np.int64) * m,
                               point_data=point_data, curve_data=curve_data)
    if shape is not None and n:  # the size warning on the planar state (_warn_size's sample)
        sample = state.xyz[:, ::-(-n // WARN_SAMPLE)]
        sample = sharpen(sample) if dense else sample
        _warn_longest(float(arc_lengths(sample)[:, -1].max(initial=0.0)), shape, stacklevel=3)
    return out, out_along


def stack_memory(strands: Curves, params=None, *, modifiers=None, shape=None,
                 through_points: bool = False, samples_along=None, samples_around=None,
                 length_scale=None, first_index: int = 0, output: str = "tubes",
                 held: int = 0) -> list:
    """What every step of a modifier stack will hold at its peak, before it runs.

    Each modifier states what it allocates from the sizes it is handed
    (:meth:`Modifier.memory`); this adds them up along the stack with the
    strands handed in (and ``held``), the working state, the blocks' working
    space (:func:`~hairvtk.groom.modifiers.pool.block_work`) and what is made
    in the end: the modified strands' curves, and their tubes for ``output="tubes"``
    or a curve file's writer (:func:`~hairvtk.groom.memory.output_bytes`). The memory guard of
    :func:`apply_modifiers` refuses the stack on the largest
    (:func:`~hairvtk.groom.memory.check_steps`).

    Parameters
    ----------
    strands, params, modifiers, shape, through_points, samples_along, samples_around
        As for :func:`apply_modifiers`.
    length_scale, first_index
        As for :func:`apply_modifiers`.
    output : str, default: "tubes"
        As for :func:`apply_modifiers`.
    held : int, default: 0
        Bytes the caller keeps beside ``strands``.

    Returns
    -------
    list of Step
        The resampling of the strands (or their copy as a working state),
        every modifier, the modified strands, and what is made of them; empty
        without a stack. Each step's ``n_bytes`` is all that is alive then.

    Examples
    --------
    >>> from hairvtk import HairParams
    >>> from hairvtk.groom.growing import grow_guides
    >>> params = HairParams(clusters=10, strands_per_cluster=10, parts=4,
    ...                     modifiers=[{"type": "interpolate", "count": 5000}])
    >>> guides, shape = grow_guides(params)
    >>> for step in stack_memory(guides, params, shape=shape, output="curves"):
    ...     print(step.what)
    the working state (100 strands of 5 points)
    modifiers[0] (interpolate: 5000 strands of 5 points)
    the modified strands (5000 strands of 5 points)
    their curves
    """
    return _plan(strands, params, modifiers=modifiers, shape=shape, through_points=through_points,
                 samples_along=samples_along, samples_around=samples_around,
                 length_scale=length_scale, first_index=first_index, output=output,
                 held=held).steps


class _Plan:
    """A stack ready to run: its strands (scaled), modifiers, control points, points, steps.

    Parameters
    ----------
    **values
        Its attributes by name (``strands``, ``stack``, ``samples_along``, ``steps``, and
        for a stack that runs ``control``, ``k``, ``m``, ``dense``).
    """

    def __init__(self, **values):
        self.__dict__.update(values)


def _plan(strands, params, *, modifiers, shape, through_points, samples_along, samples_around,
          length_scale, first_index, output, held, memo=None) -> _Plan:
    """The stack of :func:`apply_modifiers` resolved and counted, before anything is allocated.

    Nothing is allocated for its output (the scaled strands and their control points are of the
    input's size).
    """
    check_output(output)
    if modifiers is None:
        modifiers = () if params is None else params.modifiers
    stack = [Modifier.from_dict(m, name=f"modifiers[{first_index + i}]")
             for i, m in enumerate(modifiers)]
    if samples_along is None:
        samples_along = 20 if params is None else params.samples_along
    if samples_around is None:
        samples_around = 20 if params is None else params.samples_around
    if length_scale is None:
        length_scale = "absolute" if params is None else params.length_scale
    copies = 0  # bytes of the input's copies the stack holds (scaled points, control points)
    if length_scale == "base" and shape is not None:
        size = float(shape.size)
        roots = strands.points[strands.offsets[:-1]]
        root_of_point = np.repeat(roots, strands.counts, axis=0)
        radius = strands.point_attribute_per_point("radius", 1.0) * size
        strands = strands.replace(points=root_of_point + size * (strands.points - root_of_point),
                                  point_data={**strands.point_data, "radius": radius})
        stack = [m.scaled(size) for m in stack]
        copies += strands.points.nbytes + radius.nbytes
    plan = _Plan(strands=strands, stack=stack, samples_along=samples_along, steps=[])
    if not stack:
        return plan
    control = tubes.control_points(strands, through_points=through_points)
    if control is not strands.points:
        copies += control.nbytes
    k = strands.uniform_count()
    lengths = _lengths(control, strands.offsets)
    n_points = k if k is not None else int(strands.counts.max(initial=2))
    if memo is not None and "points_along" in memo:
        m, key = memo["points_along"], None
    else:
        m, key = _points_along(stack, lengths, n_points, first_index)
        if memo is not None:
            memo["points_along"] = m
    dense = k is None or m > k or any(mod.dense for mod in stack) or through_points
    plan.__dict__.update(control=control, k=k, m=m, dense=dense)
    plan.steps = _steps(stack, strands, lengths, m, dense=dense, key=key, shape=shape,
                        first_index=first_index, output=output, samples_along=samples_along,
                        samples_around=samples_around, held=held, copies=copies)
    return plan


def _carried_width(strands) -> int:
    """Values a point of :func:`carried_rows` (colour 3, opacity 1), without making them."""
    width = 0
    for name in CARRIED:
        values = strands.point_data.get(name, strands.curve_data.get(name))
        if values is not None:
            width += 1 if np.ndim(values) == 1 else int(np.shape(values)[1])
    return width


def _steps(stack, strands, lengths, m, *, dense, key, shape, first_index, output, samples_along,
           samples_around, held, copies) -> list:
    """The steps of :func:`stack_memory` (see there), from the strands' sizes alone."""
    n, p = strands.n_curves, len(strands.points)
    width = _carried_width(strands)
    strand_bytes = sum(np.asarray(v).nbytes for v in strands.curve_data.values()) // max(n, 1)
    ids = strands.curve_data.get("cluster_id")
    clusters = int(np.max(ids)) + 1 if ids is not None and n else 0
    corners = [strands.points[strands.offsets[:-1]]] if n else []
    if shape is not None:
        corners.append(np.asarray(shape.points))
    extent = float(np.linalg.norm(np.ptp(np.concatenate(corners), axis=0))) if corners else 0.0
    sizes = Sizes(n=n, m=m, width=width, itemsize=np.dtype(DENSE_DTYPE).itemsize if dense else 8,
                  clusters=max(clusters, 0), longest=float(np.max(lengths, initial=0.0)),
                  extent=extent, curve_bytes=strand_bytes)
    counts = strands.counts
    fine = FINE * (int(counts.max(initial=2)) - 1) + 1
    # held all along: the caller's, the strands handed in, their copies, lengths and carried values
    inputs = held + FLOOR + strands.points.nbytes + strands.offsets.nbytes + sum(
        np.asarray(v).nbytes for v in (*strands.point_data.values(), *strands.curve_data.values()))
    base = inputs + copies + n * 8 + p * 8 * width
    along = f"{n} strands of {m} points"
    resampled = (key,) if key is not None else ()
    if dense:  # the centrelines sampled at m points: the fine samples, the gathered control points
        first = p * (8 + 8 * width + 4 * (4 + width) + 8 + 48) + block_work(n, max(m, fine))
        what = f"resampling {n} strands at {m} points each" + (f" (for {key})" if key else "")
    else:  # a copy of the control polygon
        first = p * 24
        what = f"the working state ({along})"
    steps = [Step(what, base + state_bytes(sizes) + first, resampled)]
    lower = resampled
    for i, modifier in enumerate(stack, start=first_index):  # over the (few) modifiers
        after, n_bytes = modifier.memory(sizes)
        if modifier.kind == "interpolate":
            lower = (f"modifiers[{i}].count",) + resampled
        work = block_work(max(sizes.n, after.n), m)
        steps.append(Step(f"modifiers[{i}] ({modifier.kind}: {after.n} strands of {m} points)",
                          base + state_bytes(sizes) + n_bytes + work, lower))
        sizes = after
    n = sizes.n
    w = sizes.width
    made = curve_bytes(n, n * m, width=w, strand_bytes=sizes.curve_bytes + 24)
    # the points (float64), radius and carried values, each made once in the blocks (and checked
    # finite there); the size warning's sample of strands, sharpened and measured
    warn = min(n, WARN_SAMPLE) * m * sizes.itemsize * 11 if shape is not None else 0
    out = made + warn
    steps.append(Step(f"the modified strands ({n} strands of {m} points)",
                      base + state_bytes(sizes) + out + block_work(n, m), lower))
    out_along = max(samples_along, m) if dense else samples_along
    if output == "tubes":
        what, lower = f"their tubes ({n} strands, {out_along}x{samples_around} samples)", (
            lower + ("samples_around",))
    else:
        what = "their curves" if output == "curves" else f"writing them as {output} ({n} " \
            f"strands of {m} points)"
    steps.append(Step(what, inputs + made + output_bytes(output, n, n * m, out_along,
                                                         samples_around), lower))
    return steps


def sharpen(xyz):
    """Control points whose degree-2 B-spline passes (nearly) through points ``xyz``.

    ``xyz`` is planar, ``(..., m)``.

    A uniform quadratic B-spline runs at ``(P_{i-1} + 6 P_i + P_{i+1}) / 8``
    near control point ``i``, a quarter of the polygon's second difference
    in from it; moving every interior point out by that amount (one step of
    the inverse) leaves the curve within ``O(h^4)`` of the points instead of
    ``O(h^2)``: a curl's radius and a cut's length are what was asked for.

    Parameters
    ----------
    xyz : (..., m) ndarray
        Points along strands, planar (a coordinate, then strands, then points).

    Returns
    -------
    (..., m) ndarray
        A new array of ``xyz``'s dtype; the two ends stay.
    """
    out = xyz.copy()
    inner = out[..., 1:-1]
    inner *= 1.25  # P_i - (P_{i-1} - 2 P_i + P_{i+1}) / 8
    sides = xyz[..., :-2] + xyz[..., 2:]
    sides *= 0.125
    inner -= sides
    return out


def _lengths(points, offsets):
    """Polyline length of every curve ``(n,)`` of a flat layout."""
    if len(offsets) < 2:
        return np.zeros(0)
    edges = np.linalg.norm(np.diff(points, axis=0), axis=1)
    inside = np.ones(len(edges), bool)
    inside[offsets[1:-1] - 1] = False  # the edges from one curve's tip to the next root
    ends = np.cumsum(np.r_[0.0, np.where(inside, edges, 0.0)])
    return ends[offsets[1:] - 1] - ends[offsets[:-1]]


#: Strands measured for the size warning.
WARN_SAMPLE = 1024


def _warn_size(strands, shape):
    if shape is None or strands.n_curves == 0:
        return
    # a warning, not a measurement: at most WARN_SAMPLE strands, evenly spread, are measured
    sample = strands.subset(np.arange(0, strands.n_curves, -(-strands.n_curves // WARN_SAMPLE)))
    _warn_longest(float(_lengths(sample.points, sample.offsets).max()), shape, stacklevel=4)


def _warn_longest(longest, shape, *, stacklevel):
    if longest > WARN_SIZE * shape.size:
        warnings.warn(f"hair up to {longest:.4g} long on a base of size {shape.size:.4g} "
                      f"(over {WARN_SIZE:g}x): the base may be buried; length_scale='base' makes "
                      f"lengths fractions of the base size", stacklevel=stacklevel)


def modify(groom, modifiers, *, seed: int = 0, length_scale: str = "absolute",
           output: str = "tubes", max_memory: float | None = None):
    """A new :class:`~hairvtk.Groom`: ``groom``'s strands through a modifier stack.

    For any groom, grown or loaded (:meth:`hairvtk.Groom.from_curves`);
    ``groom.params`` (when present) supplies the tessellation and the memory limit.

    Parameters
    ----------
    groom : hairvtk.Groom
    modifiers : sequence of dict or Modifier
        The stack, applied in order (checked with :func:`check_modifiers`).
    seed : int, default: 0
        Seeds the modifiers' generators (:func:`modifier_rng`).
    length_scale : {"absolute", "base"}, default: "absolute"
        ``"base"``: the modifiers' lengths are fractions of the base's size.
    output : str, default: "tubes"
        What the new groom is for, which the memory guard counts (as for
        :func:`apply_modifiers`).
    max_memory : float, optional
        The guard's limit in bytes (default: ``groom.params.max_memory`` when
        it has parameters, else half the available memory).

    Returns
    -------
    hairvtk.Groom
        The modified strands on the same base, tessellation and rings; ``metadata``
        gains ``modifiers`` (the checked stack).

    Examples
    --------
    >>> from hairvtk import HairParams, grow
    >>> from hairvtk.groom.modifiers import Cut, modify
    >>> groom = grow(HairParams(clusters=2, strands_per_cluster=2, parts=4))
    >>> short = modify(groom, [Cut(fraction=0.5)])
    >>> short.n_strands
    4
    """
    if max_memory is None and groom.params is not None:
        max_memory = groom.params.max_memory
    strands, along = apply_modifiers(groom.strands, modifiers=modifiers, shape=groom.shape,
                                     seed=seed, through_points=groom.through_points,
                                     samples_along=groom.samples_along, length_scale=length_scale,
                                     params=None, output=output, max_memory=max_memory,
                                     samples_around=groom.samples_around)
    changed = strands is not groom.strands
    return Groom(strands, through_points=groom.through_points and not changed, base=groom.shape,
                 samples_along=along, samples_around=groom.samples_around, rings=groom.rings,
                 metadata={**groom.metadata, "modifiers": list(check_modifiers(modifiers))})
