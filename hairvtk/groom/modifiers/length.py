"""Cut and gravity: the strand's length and how it hangs."""

from __future__ import annotations

import numpy as np

from .base import Modifier, Param, norm, per_strand, register, resample

#: Points per span of the paper's centreline when a modifier needs points on the curve.
POINTS_PER_SPAN = 4


@register
class Cut(Modifier):
    """Trims each strand to ``fraction`` of its length, ``random`` spreading it shorter.

    Strand ``i`` keeps ``fraction * (1 - random * U_i)`` of its arc length
    (``U_i`` uniform in ``[0, 1)``), resampled at as many even points as it
    had; the radius is the one the kept part had (a taper stays a taper of
    the uncut strand).
    """

    kind = "cut"
    PARAMS = {
        "fraction": Param("float", 0.5, minimum=0.0, maximum=1.0, strict_minimum=True,
                          doc="fraction of the length kept"),
        "random": Param("float", 0.0, minimum=0.0, maximum=1.0, strict_maximum=True,
                        doc="spread: fraction * (1 - random * U)"),
    }
    dense = True
    main = "fraction"

    def apply(self, state, rng):
        n = state.n
        fraction = per_strand(state.values(self, "fraction"), n)[:, 0]
        spread = per_strand(state.values(self, "random"), n)[:, 0]
        keep = fraction * (1.0 - spread * rng.random(n))
        points, radius = resample(state.points, state.m, stop=keep, extra=state.radius[..., None])
        return state.replace(points=points, radius=radius[..., 0])


@register
class Gravity(Modifier):
    """Bends strands towards a world ``direction`` with a ``strength``, preserving length.

    Every edge of the strand turns towards ``g`` (the unit ``direction``):
    its direction becomes ``normalize(e + strength * w(s) g)`` with
    ``w(s) = clip((s - stiffness) / (1 - stiffness), 0, 1)``: the root
    section below ``stiffness`` stands, the rest bends more towards the
    tip. Each edge keeps its length, so the strand keeps its length exactly,
    and every edge's component along ``g`` grows with ``strength``: the tips
    sink monotonically as it rises.
    """

    kind = "gravity"
    PARAMS = {
        "strength": Param("float", 1.0, minimum=0.0, doc="pull along direction"),
        "stiffness": Param("float", 0.2, minimum=0.0, maximum=1.0, strict_maximum=True,
                           doc="fraction of the length from the root that stands"),
        "direction": Param("vector", [0.0, -1.0, 0.0], doc="the world direction (x, y, z)"),
    }
    dense = True
    main = "strength"

    def apply(self, state, rng):
        n = state.n
        strength = per_strand(state.values(self, "strength"), n)
        stiffness = per_strand(state.values(self, "stiffness"), n)
        g = np.asarray(self.values["direction"], dtype=float)
        g = g / np.linalg.norm(g)
        edges = np.diff(state.points, axis=1)
        length = norm(edges)  # (n, m - 1), kept
        t = np.cumsum(length, axis=1)
        total = np.maximum(t[:, -1:], 1e-300)
        mid = (t - 0.5 * length) / total  # s at the edges' middles
        w = np.clip((mid - stiffness) / (1.0 - stiffness), 0.0, 1.0)
        unit = np.divide(edges, length[..., None], out=np.zeros_like(edges),
                         where=length[..., None] > 0)
        unit += (strength * w)[..., None] * g
        bent = norm(unit)[..., None]
        np.divide(unit, bent, out=unit, where=bent > 0)
        unit *= length[..., None]
        points = np.empty_like(state.points)
        points[:, 0] = state.points[:, 0]
        np.cumsum(unit, axis=1, out=points[:, 1:])
        points[:, 1:] += state.points[:, :1]
        return state.replace(points=points)
