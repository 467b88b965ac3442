"""The memory guard: what a groom will take, refused before it is made.

Every step of making a groom states the bytes it will hold at its peak, from
the sizes it is handed and its parameters: the paper's growth
(:func:`growth_bytes`), each modifier of the stack
(:meth:`hairvtk.groom.modifiers.Modifier.memory`, added up by
:func:`hairvtk.groom.modifiers.stack_memory`), and what is made in the end:
the strands' curves for a curve file, their tubes for a mesh or a picture
(:data:`OUTPUTS`). The guard refuses a groom whose largest step is over the
limit (:func:`memory_limit`), before that step's work: the growth from the
parameters alone (:func:`check_memory`), the stack as soon as the guides
exist, before any modifier runs (:func:`check_steps`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._checks import check_choice
from ..nurbs.sweep import GENERAL_POINTS, SPAN
from .errors import MemoryLimitError
from .params import HairParams
from .tubes import BLOCK

#: What a groom is made for, which the guard counts: ``"tubes"`` (a mesh, a picture: the
#: tessellated tubes), ``"curves"`` (the strands' curves only), or a curve file's suffix (a key of
#: :data:`WRITERS`: the curves and what its writer takes beside them).
OUTPUTS = ("tubes", "curves")
#: Bytes a strand and a point of the curves that a curve file's writer takes beside them, by the
#: file's suffix (the Bezier conversion, usd-core's and Imath's arrays, the text of ``.usda``):
#: measured by ``scripts/bench_guard.py`` (``.usdc`` and ``.abc`` alike: 76 bytes a point and
#: some 200 a strand, and a fixed share that a small groom's strands carry), with a margin.
WRITERS = {".hair": (1536, 24), ".usd": (768, 84), ".usdc": (768, 84), ".usda": (512, 576),
           ".abc": (768, 84),
           # not measured: taken as the crate file's before (the same conversion and arrays)
           ".blend": (512, 224)}
#: Bytes a point and a strand of the paper's growth take at its peak (the draws, offsets,
#: ring centres and radius; roots, normals, texture coordinates and cluster ids), float64.
GROWTH_POINT_BYTES = 96
GROWTH_STRAND_BYTES = 96
#: Bytes any groom takes however small: the bases' samplers, the small arrays of a plan, the
#: Python objects around them.
FLOOR = 1 << 20


def tube_bytes(n_strands: int, n_points: int, samples_along: int, samples_around: int, *,
               working: bool = True) -> int:
    """Bytes of ``n_strands`` tubes of ``n_points`` control points in all.

    The mesh and its arrays, and (``working``) the tessellation's working space.

    Parameters
    ----------
    n_strands : int
    n_points : int
        Control points of all strands.
    samples_along, samples_around : int
        The tubes' samples.
    working : bool, default: True
        Count the tessellation's working space too.

    Returns
    -------
    int
    """
    m = samples_along * samples_around
    strips = (samples_along - 1) * 2 * samples_around
    # float32 points, normals, (s, around) tcoords, s; int32 strand and cluster ids; int32 strips
    mesh = m * (12 + 12 + 8 + 4 + 4 + 4) + strips * 4
    # float64 spines and per-strand roots, directions, uv; per point: curves, control points,
    # radius, float32 ring frames
    per_strand = mesh + samples_along * 3 * 8 + 8 * 8
    per_point = 3 * 8 * 2 + 8 + 9 * 4
    arrays = n_strands * per_strand + n_points * per_point
    if not working:
        return arrays
    k = -(-n_points // max(n_strands, 1))  # control points a strand
    # one span's evaluation (F, G, C, their derivatives and the cross terms, float32, and its
    # frames), one block's ring frames in float64, one call of the general path
    span = min(n_strands, SPAN) * (46 * samples_along + 9 * k) * 4
    frames = min(n_strands, BLOCK) * k * 10 * 8
    general = min(n_strands * m, GENERAL_POINTS) * 256
    return arrays + span + frames + general


def curve_bytes(n_strands: int, n_points: int, *, width: int = 0, strand_bytes: int = 68) -> int:
    """Bytes of strands' curves (:class:`~hairvtk.groom.Curves`).

    Float64 points, radius and ``width`` carried values (colour, opacity) a point; offsets
    and ``strand_bytes`` of curve attributes a strand (root, direction, texture coordinates,
    cluster id).

    Parameters
    ----------
    n_strands : int
    n_points : int
        Points of all strands.
    width : int, default: 0
        Carried values a point.
    strand_bytes : int, default: 68
        Bytes of curve attributes a strand.

    Returns
    -------
    int
    """
    return n_points * 8 * (3 + 1 + width) + n_strands * (8 + strand_bytes)


def check_output(output: str) -> str:
    """``output`` if it is one of :data:`OUTPUTS` or a key of :data:`WRITERS`.

    Parameters
    ----------
    output : str

    Returns
    -------
    str
        ``output``; a ValueError naming it otherwise.
    """
    return check_choice(output, "output", OUTPUTS + tuple(WRITERS))


def output_bytes(output: str, n_strands: int, n_points: int, samples_along: int,
                 samples_around: int) -> int:
    """Bytes of what is made of the strands' curves beside them.

    Their tubes (:func:`tube_bytes`), a curve file's writer (:data:`WRITERS`), or nothing
    (``"curves"``).

    Parameters
    ----------
    output : str
        ``"tubes"``, ``"curves"`` or a curve file's suffix.
    n_strands : int
    n_points : int
        Points of all strands.
    samples_along, samples_around : int
        The tubes' samples.

    Returns
    -------
    int
    """
    if output == "tubes":
        return tube_bytes(n_strands, n_points, samples_along, samples_around)
    per_strand, per_point = WRITERS.get(output, (0, 0))
    return n_strands * per_strand + n_points * per_point


def growth_bytes(params: HairParams) -> int:
    """Bytes of the paper's growth at its peak: the guides' curves and the arrays that make them.

    Parameters
    ----------
    params : HairParams
        Its strands (``clusters * strands_per_cluster``) and ``parts``.

    Returns
    -------
    int
        :data:`GROWTH_POINT_BYTES` a point, :data:`GROWTH_STRAND_BYTES` a strand,
        one block's working space and the :data:`FLOOR`.
    """
    n, k = params.n_strands, params.parts + 1
    return (n * k * GROWTH_POINT_BYTES + n * GROWTH_STRAND_BYTES + min(n, BLOCK) * k * 3 * 8 * 12
            + FLOOR)


def bytes_per_strand(params: HairParams) -> int:
    """Bytes one strand of ``params`` takes in the final mesh and its arrays.

    Parameters
    ----------
    params : HairParams

    Returns
    -------
    int
    """
    return tube_bytes(1, params.parts + 1, params.samples_along, params.samples_around,
                      working=False)


def params_bytes(params: HairParams, output: str) -> int:
    """What the parameters alone say: the growth, and without a stack what is made of it.

    Parameters
    ----------
    params : HairParams
    output : str
        What is made (:data:`OUTPUTS`, or a key of :data:`WRITERS`).

    Returns
    -------
    int
    """
    if params.modifiers:  # a stack's part is counted once the guides exist
        return growth_bytes(params)
    n = params.n_strands
    if output != "tubes":  # the curves, and a file writer's bytes beside them
        return max(growth_bytes(params), curve_bytes(n, n * (params.parts + 1)) + output_bytes(
            output, n, n * (params.parts + 1), params.samples_along, params.samples_around))
    k = params.parts + 1
    draws = n * params.parts * 3 * 8 * 2  # the random draws and the offsets
    block = min(n, BLOCK) * k * 3 * 8 * 12  # one block's frames and offsets
    return (tube_bytes(n, n * k, params.samples_along, params.samples_around) + draws + block
            + FLOOR)


#: The fields whose product makes a groom large, in the order they are named.
SIZE_FIELDS = ("clusters", "strands_per_cluster", "parts", "samples_along", "samples_around")


def largest_field(params: HairParams, *, output: str = "tubes") -> str:
    """The field that makes ``params``' groom large: the one whose default value saves the most.

    Parameters
    ----------
    params : HairParams
    output : str, default: "tubes"
        What is made.

    Returns
    -------
    str
        One of :data:`SIZE_FIELDS`.
    """
    defaults = HairParams()

    def saved(name):
        """Bytes saved with a field at its default.

        Parameters
        ----------
        name : str
            The field.

        Returns
        -------
        int
        """
        small = min(getattr(params, name), getattr(defaults, name))
        return (params_bytes(params, output)
                - params_bytes(dataclasses.replace(params, **{name: small}), output))

    return max(SIZE_FIELDS, key=saved)


def available_memory() -> int:
    """Bytes of memory available now (``MemAvailable``), or 8 GiB if unknown.

    Returns
    -------
    int
    """
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 8 * 2**30


def memory_limit(params: HairParams) -> float:
    """Bytes a groom may take: ``params.max_memory``, else half the available memory.

    Parameters
    ----------
    params : HairParams

    Returns
    -------
    float
    """
    return params.max_memory if params.max_memory is not None else available_memory() / 2


def check_memory(params: HairParams, *, output: str = "tubes") -> int:
    """Refuse a groom whose parameters alone are over :func:`memory_limit`; returns the estimate.

    The growth is counted, and without a modifier stack what is made of it
    (``output``, as for :func:`estimate_bytes`); a stack is checked once the
    guides are grown, before it runs (:func:`hairvtk.groom.modifiers.stack_memory`).
    The message names the field that makes the groom large (:func:`largest_field`).

    Parameters
    ----------
    params : HairParams
    output : str, default: "tubes"
        What is made.

    Returns
    -------
    int
        The estimate in bytes.
    """
    check_output(output)
    need = params_bytes(params, output)
    limit = memory_limit(params)
    if need > limit:
        field = largest_field(params, output=output)
        made = (f" x {params.samples_along}x{params.samples_around} samples"
                if output == "tubes" and not params.modifiers else ", as curves")
        raise MemoryLimitError(
            f"the groom needs about {need / 2**30:.3g} GiB ({params.n_strands} strands of "
            f"{params.parts} parts{made}), over "
            f"the limit of {limit / 2**30:.3g} GiB: lower {field} (now {getattr(params, field)}), "
            f"or raise max_memory (--max-memory BYTES)", need=need, limit=limit)
    return need


@dataclasses.dataclass(frozen=True)
class Step:
    """One step of making a groom and the bytes held at its peak (all that is alive then).

    Parameters
    ----------
    what : str
        The step, in the words of the error: ``"modifiers[0] (interpolate: 2500000
        strands of 1000 points)"``.
    n_bytes : int
        The bytes alive at the step's peak.
    lower : tuple of str
        The parameters that make it large (``"modifiers[0].count"``), the first first.
    """

    what: str
    n_bytes: int
    lower: tuple = ()


def check_steps(steps, *, limit: float | None = None) -> int:
    """Refuse a groom whose largest step is over ``limit``; returns that step's bytes.

    Parameters
    ----------
    steps : sequence of Step
        Every step of making the groom (:func:`hairvtk.groom.modifiers.stack_memory`).
    limit : float, optional
        Bytes allowed (default: half the available memory).

    Returns
    -------
    int

    Raises
    ------
    MemoryLimitError
        One line naming the step, its bytes, the limit, what to lower and how
        to raise the limit.
    """
    default = limit is None
    limit = available_memory() / 2 if default else limit
    peak = max(steps, key=lambda step: step.n_bytes)
    if peak.n_bytes > limit:
        need = peak.n_bytes
        lower = " or ".join(peak.lower) if peak.lower else "the number of strands"
        unit, letter = (2**30, "G") if need >= 2**30 else (2**20, "M")
        at_least = int(need / unit) + 1
        raise MemoryLimitError(
            f"the groom needs about {_size(need)} at {peak.what}, over the memory limit of "
            f"{_size(limit)}{' (half the available memory)' if default else ''}: lower {lower}, "
            f"or raise max_memory to at least {at_least} {letter}iB (--max-memory "
            f"{at_least}{letter})", need=need, limit=limit)
    return peak.n_bytes


def _size(n_bytes: float) -> str:
    """``597 GiB``, ``3.2 MiB``: three significant digits, in GiB from 1 GiB up, else MiB."""
    return f"{n_bytes / 2**30:.3g} GiB" if n_bytes >= 2**30 else f"{n_bytes / 2**20:.3g} MiB"


def check_writer_memory(strands, output: str, *, limit: float | None = None,
                        source: str = "the curves") -> int:
    """Refuse writing ``strands`` (a Curves) to a curve file that would not fit in ``limit``.

    The curves and the writer's arrays (:func:`output_bytes`) are compared with ``limit``;
    returns the estimate.

    ``limit`` defaults to half the available memory; the message names ``source``.

    Parameters
    ----------
    strands : Curves
    output : str
        The curve file's suffix (a key of :data:`WRITERS`).
    limit : float, optional
        Bytes allowed.
    source : str, default: "the curves"
        What the message calls the strands.

    Returns
    -------
    int
    """
    check_output(output)
    n, n_points = strands.n_curves, len(strands.points)
    need = (sum(np.asarray(v).nbytes for v in (strands.points, strands.offsets,
                                                *strands.point_data.values(),
                                                *strands.curve_data.values()))
            + output_bytes(output, n, n_points, 0, 0) + FLOOR)
    return check_steps([Step(f"writing {source} as {output} ({n} strands, {n_points} points)",
                             need)], limit=limit)


def check_tube_memory(n_strands: int, n_points: int, samples_along: int, samples_around: int, *,
                      limit: float | None = None, source: str = "the curves") -> int:
    """Refuse tubes for curves whose estimate (:func:`tube_bytes`) is over ``limit``.

    ``limit`` defaults to half the available memory; returns the estimate.

    Parameters
    ----------
    n_strands : int
    n_points : int
        Control points of all strands.
    samples_along, samples_around : int
        The tubes' samples.
    limit : float, optional
        Bytes allowed.
    source : str, default: "the curves"
        What the message calls the strands.

    Returns
    -------
    int
    """
    need = tube_bytes(n_strands, n_points, samples_along, samples_around)
    limit = available_memory() / 2 if limit is None else limit
    if need > limit:
        raise MemoryLimitError(
            f"{source} need about {need / 2**30:.3g} GiB as tubes ({n_strands} strands, "
            f"{n_points} points, {samples_along}x{samples_around} samples), over the limit of "
            f"{limit / 2**30:.3g} GiB", need=need, limit=limit)
    return need
