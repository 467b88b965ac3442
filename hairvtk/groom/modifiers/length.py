"""Cut and gravity: the strand's length and how it hangs."""

from __future__ import annotations

import numpy as np

from .pool import each_block
from .schema import Modifier, Param, register
from .state import dot, per_strand, resample, strand_random

#: Points per span of the paper's centreline when a modifier needs points on the curve.
POINTS_PER_SPAN = 4


@register
class Cut(Modifier):
    """Trims each strand to ``fraction`` of its length, ``random`` spreading it shorter.

    Strand ``i`` keeps ``fraction * (1 - random * U_i)`` of its arc length
    (``U_i`` uniform in ``[0, 1)``), resampled at as many even points as it
    had; the radius is the one the kept part had (a taper stays a taper of
    the uncut strand), and so are the strands' own colour and opacity. It works
    in place, block by block (what it allocates: :meth:`Modifier.memory`).

    Parameters
    ----------
    **values
        Its parameters, by name (the others keep their defaults):

        - ``fraction`` (float, default ``0.5``): Fraction of the length kept.
        - ``random`` (float, default ``0.0``): Spread: fraction * (1 - random * U).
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
        """Cut every strand, resampled at its ``m`` points.

        Parameters
        ----------
        state : State
            The strands, every strand ``m`` points; changed in place.
        rng : numpy.random.Generator
            This modifier's generator (:func:`~hairvtk.groom.modifiers.modifier_rng`).

        Returns
        -------
        State
            ``state``, changed.
        """
        n, m = state.n, state.m
        fraction = per_strand(state.values(self, "fraction"), n)[:, 0]
        spread = per_strand(state.values(self, "random"), n)[:, 0]
        keep = fraction * (1.0 - spread * strand_random(rng, state)[:, 0])

        carried = list(state.point_data.values())  # colour, opacity: cut as the radius is

        def work(block):  # one block of strands
            """Work on one block of strands.

            Parameters
            ----------
            block : slice
                The block's strands.
            """
            xyz = state.xyz[:, block]
            if not carried:
                state.radius[block] = resample(xyz, m, stop=keep[block], extra=state.radius[block],
                                               out=xyz)[1]
                return
            extra = np.concatenate([state.radius[None, block]] + [v[:, block] for v in carried])
            extra = resample(xyz, m, stop=keep[block], extra=extra, out=xyz)[1]
            state.radius[block] = extra[0]
            row = 1
            for values in carried:
                values[:, block] = extra[row:row + len(values)]
                row += len(values)
        each_block(work, n, m)
        return state


@register
class Gravity(Modifier):
    """Bends strands towards a world ``direction`` with a ``strength``, preserving length.

    Every edge of the strand turns towards ``g`` (the unit ``direction``):
    its direction becomes ``normalize(e + strength * w(s) g)`` with
    ``w(s) = clip((s - stiffness) / (1 - stiffness), 0, 1)``: the root
    section below ``stiffness`` stands, the rest bends more towards the
    tip. Each edge keeps its length, so the strand keeps its length exactly,
    and every edge's component along ``g`` grows with ``strength``: the tips
    sink monotonically as it rises. It works in place, block by block (what it
    allocates: :meth:`Modifier.memory`).

    Parameters
    ----------
    **values
        Its parameters, by name (the others keep their defaults):

        - ``strength`` (float, default ``1.0``): Pull along direction.
        - ``stiffness`` (float, default ``0.2``): Fraction of the length from the root that stands.
        - ``direction`` ((x, y, z), default ``(0.0, -1.0, 0.0)``): The world direction (x, y, z).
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
        """Bend the strands towards ``direction``.

        Parameters
        ----------
        state : State
            The strands, every strand ``m`` points; changed in place.
        rng : numpy.random.Generator
            This modifier's generator (:func:`~hairvtk.groom.modifiers.modifier_rng`).

        Returns
        -------
        State
            ``state``, changed.
        """
        n, m, dtype = state.n, state.m, state.dtype
        strength = state.per_strand(self, "strength")
        stiffness = state.per_strand(self, "stiffness")
        g = np.asarray(self.values["direction"], dtype=float)
        g = (g / np.linalg.norm(g)).astype(dtype)

        def work(block):  # one block of strands
            """Work on one block of strands.

            Parameters
            ----------
            block : slice
                The block's strands.
            """
            xyz = state.xyz[:, block]
            edges = xyz[..., 1:] - xyz[..., :-1]
            length = np.sqrt(dot(edges, edges))  # (c, m - 1), kept
            t = np.cumsum(length, axis=1)
            total = np.maximum(t[:, -1:], np.finfo(dtype).tiny)
            t -= 0.5 * length  # s at the edges' middles
            t /= total
            t -= stiffness[block]
            t /= 1.0 - stiffness[block]
            np.clip(t, 0.0, 1.0, out=t)
            # e / |e| + strength w g, scaled back to |e|: e + strength w |e| g, times |e| / |that|
            t *= strength[block]
            t *= length
            for i in np.flatnonzero(g):  # over the (3) coordinates
                edges[i] += g[i] * t
            bent = np.sqrt(dot(edges, edges))
            np.maximum(bent, np.finfo(dtype).tiny, out=bent)
            np.divide(length, bent, out=length)
            edges *= length
            np.cumsum(edges, axis=-1, out=xyz[..., 1:])  # the root stays at 0
        each_block(work, n, m)
        return state
