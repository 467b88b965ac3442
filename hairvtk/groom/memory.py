"""The memory guard: what a groom will take, refused before it is grown."""

from __future__ import annotations

import dataclasses

from .params import HairParams, ParamError
from ..nurbs.sweep import SPAN
from .tubes import BLOCK


class MemoryLimitError(ParamError):
    """The groom would take more memory than allowed (``need`` and ``limit`` in bytes)."""

    def __init__(self, message, *, need: int = 0, limit: float = 0.0):
        super().__init__(message)
        self.need, self.limit = need, limit


def tube_bytes(n_strands: int, n_points: int, samples_along: int, samples_around: int) -> int:
    """Bytes of ``n_strands`` tubes of ``n_points`` control points in all: the mesh and its arrays."""
    m = samples_along * samples_around
    strips = (samples_along - 1) * 2 * samples_around
    # float32 points, normals, (s, around) tcoords, s; int32 strand and cluster ids; int32 strips
    mesh = m * (12 + 12 + 8 + 4 + 4 + 4) + strips * 4
    # float64 spines and per-strand roots, directions, uv; per point: curves, control points,
    # radius, float32 ring frames
    per_strand = mesh + samples_along * 3 * 8 + 8 * 8
    per_point = 3 * 8 * 2 + 8 + 9 * 4
    span = min(n_strands, SPAN) * 36 * samples_along * 4  # one span's evaluation
    return n_strands * per_strand + n_points * per_point + span


def bytes_per_strand(params: HairParams) -> int:
    """Bytes one strand of ``params`` takes in the final mesh and its arrays."""
    return tube_bytes(1, params.parts + 1, params.samples_along, params.samples_around)


def estimate_bytes(params: HairParams) -> int:
    """Estimated bytes of the groom before it is grown (mesh, arrays, working space).

    Parameters
    ----------
    params : HairParams
        Its strands (``clusters * strands_per_cluster``), ``parts`` and
        tessellation (``samples_along``, ``samples_around``) count.

    Returns
    -------
    int
        Bytes: :func:`tube_bytes` of the tubes, plus the random draws and one
        block's working space.
    """
    n = params.n_strands
    k = params.parts + 1
    draws = n * params.parts * 3 * 8 * 2  # the random draws and the offsets
    block = min(n, BLOCK) * k * 3 * 8 * 12  # one block's frames and offsets
    return tube_bytes(n, n * k, params.samples_along, params.samples_around) + draws + block


#: The fields whose product makes a groom large, in the order they are named.
SIZE_FIELDS = ("clusters", "strands_per_cluster", "parts", "samples_along", "samples_around")


def largest_field(params: HairParams) -> str:
    """The field that makes ``params``' groom large: the one whose default value saves the most."""
    defaults = HairParams()

    def saved(name):
        small = min(getattr(params, name), getattr(defaults, name))
        return estimate_bytes(params) - estimate_bytes(dataclasses.replace(params, **{name: small}))

    return max(SIZE_FIELDS, key=saved)


def available_memory() -> int:
    """Bytes of memory available now (``MemAvailable``), or 8 GiB if unknown."""
    try:
        with open("/proc/meminfo") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 8 * 2**30


def memory_limit(params: HairParams) -> float:
    """Bytes a groom may take: ``params.max_memory``, else half the available memory."""
    return params.max_memory if params.max_memory is not None else available_memory() / 2


def check_memory(params: HairParams) -> int:
    """Refuse a groom whose estimate is over :func:`memory_limit`; returns the estimate.

    The message names the field that makes the groom large (:func:`largest_field`).
    """
    need = estimate_bytes(params)
    limit = memory_limit(params)
    if need > limit:
        field = largest_field(params)
        raise MemoryLimitError(
            f"the groom needs about {need / 2**30:.3g} GiB ({params.n_strands} strands of "
            f"{params.parts} parts x {params.samples_along}x{params.samples_around} samples), over "
            f"the limit of {limit / 2**30:.3g} GiB: lower {field} (now {getattr(params, field)}), "
            f"or raise max_memory (--max-memory BYTES)", need=need, limit=limit)
    return need


def check_tube_memory(n_strands: int, n_points: int, samples_along: int, samples_around: int, *,
                      limit: float | None = None, source: str = "the curves") -> int:
    """Refuse tubes for curves whose estimate (:func:`tube_bytes`) is over ``limit``.

    ``limit`` defaults to half the available memory; returns the estimate.
    """
    need = tube_bytes(n_strands, n_points, samples_along, samples_around)
    limit = available_memory() / 2 if limit is None else limit
    if need > limit:
        raise MemoryLimitError(
            f"{source} need about {need / 2**30:.3g} GiB as tubes ({n_strands} strands, "
            f"{n_points} points, {samples_along}x{samples_around} samples), over the limit of "
            f"{limit / 2**30:.3g} GiB", need=need, limit=limit)
    return need
