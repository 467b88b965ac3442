"""Curl and frizz: offsets across the strand, in its rotation-minimizing frame."""

from __future__ import annotations

import numpy as np

from ..growth import tangent_frames
from .pool import each_block
from .schema import PER_STRAND, Modifier, Param, register, value_max
from .state import arc_lengths, dot, edge_lengths, smoothstep, strand_random, tangents

#: Points per curl turn: the centreline through 16 points a turn (sharpened, see
#: :func:`hairvtk.groom.modifiers.stack.sharpen`) keeps the helix's radius to 0.1 %.
POINTS_PER_TURN = 16
#: With ``start > 0``, a curl's radius grows from 0 over this many turns after it.
RAMP_TURNS = 0.25
#: Points per frizz kink.
POINTS_PER_KINK = 6


def reference_frame(tangent):
    """A normal field to planar unit tangents ``(3, c, m)`` and its binormals, both of length ``l``.

    ``normal = t x a`` and ``binormal = t x normal = (t . a) t - a`` for the
    axis ``a`` = x where ``|t_x| < 0.6``, else y, so ``l^2 = 1 - (t . a)^2``
    is never below 0.36. Returns ``(normal, binormal, 1 / l)``: the two at
    every point span the plane normal to the tangent (any such field does for
    :func:`frame_angles`; this one may jump where the axis changes).

    Parameters
    ----------
    tangent : (3, c, m) ndarray
        Unit tangents, planar.

    Returns
    -------
    normal, binormal : (3, c, m) ndarray
    inverse : (c, m) ndarray
        ``1 / l``.
    """
    tx, ty, tz = tangent
    use_x = (np.abs(tx) < 0.6).astype(tangent.dtype)  # 1 or 0: arithmetic, no masked writes
    use_y = 1.0 - use_x
    along = tx * use_x  # t . a
    along += ty * use_y
    normal = np.empty_like(tangent)  # t x (1, 0, 0) = (0, tz, -ty); t x (0, 1, 0) = (-tz, 0, tx)
    np.multiply(tz, use_y, out=normal[0])
    np.negative(normal[0], out=normal[0])
    np.multiply(tz, use_x, out=normal[1])
    np.multiply(tx, use_y, out=normal[2])
    normal[2] -= ty * use_x
    binormal = tangent * along
    binormal[0] -= use_x
    binormal[1] -= use_y
    inverse = np.square(along, out=along)
    np.subtract(1.0, inverse, out=inverse)
    np.sqrt(inverse, out=inverse)
    np.divide(1.0, inverse, out=inverse)
    return normal, binormal, inverse


def frame_angles(tangent, normal, binormal, first, plus=None):
    """The rotation-minimizing frame along planar polylines, as angles ``(c, m)`` from ``normal``.

    The frame at point ``j`` is ``cos a_j normal_j + sin a_j binormal_j``
    (``binormal = tangent x normal``, both of one length at each point, not
    necessarily 1: the angles do not depend on it). It starts as ``first`` ``(3, c)``
    made normal to the first tangent, and each point's is the previous one
    carried by the minimal rotation between their tangents (the rotation
    method of discrete parallel transport; Wang et al. 2008 compare it with
    the double reflection, which agrees to ``O(h^2)``). Carried by that
    rotation, ``normal_j`` arrives at angle ``d_j`` from ``normal_{j+1}``,
    a local quantity: so ``a = a_0 + cumsum(d)``, for all points at once.
    ``plus`` ``(c, m - 1)`` adds to every ``d`` (one cumulative sum for both).

    Parameters
    ----------
    tangent : (3, c, m) ndarray
        Unit tangents, planar.
    normal, binormal : (3, c, m) ndarray
        A normal field and its binormals (:func:`reference_frame`).
    first : (3, c) ndarray
        The frame's start at the root.
    plus : (c, m - 1) ndarray, optional
        Added to every step's angle.

    Returns
    -------
    (c, m) ndarray
        The angles.
    """
    ahead, here = tangent[..., 1:], tangent[..., :-1]
    # the minimal rotation from t to t', for v normal to t:
    # v -> v - (v . t') / (1 + t . t') (t + t')
    scale = dot(normal[..., :-1], ahead)
    bend = dot(here, ahead)
    bend += 1.0
    np.maximum(bend, np.finfo(bend.dtype).eps, out=bend)
    scale /= bend
    carried = here + ahead
    carried *= scale
    np.subtract(normal[..., :-1], carried, out=carried)
    step = np.arctan2(dot(carried, binormal[..., 1:]), dot(carried, normal[..., 1:]))
    if plus is not None:
        step += plus
    root_tangent, root_normal = tangent[..., 0].copy(), normal[..., 0].copy()  # (3, c)
    start = first - (first * root_tangent).sum(axis=0) * root_tangent
    angles = np.empty(tangent.shape[1:], tangent.dtype)
    angles[:, 0] = np.arctan2((start * binormal[..., 0]).sum(axis=0),
                              (start * root_normal).sum(axis=0))
    np.cumsum(step, axis=1, out=angles[:, 1:])
    angles[:, 1:] += angles[:, :1]
    return angles


@register
class Curl(Modifier):
    """A helix around the strand: ``radius``, ``frequency`` turns per unit length, from ``start``.

    Every point at arc length ``t`` (of the strand before curling) moves by
    ``a(t) (u(t) - u(t0))``, ``u = cos phi e1 + sin phi e2``,
    ``phi = 2 pi frequency (t - t0) + phi0``, in the strand's
    rotation-minimizing frame ``(e1, e2)`` (the rotation method of discrete
    parallel transport along the strand's points, :func:`frame_angles`),
    ``t0 = start * L``, a random phase ``phi0`` per strand, and ``a``
    ``radius`` around an axis moved by ``-radius u(t0)``, so the curl begins
    on the strand. With ``start > 0``, ``a`` rises smoothly from 0 over the
    first :data:`RAMP_TURNS` turns after ``t0`` (no kink where the straight
    part ends); with ``start = 0`` the strand is the helix from its root,
    leaving it along the helix's tangent. On a straight strand it is the helix of radius
    ``r`` and pitch ``1 / frequency``: curvature ``r / (r^2 + c^2)``, torsion
    ``c / (r^2 + c^2)``, ``c = 1 / (2 pi frequency)``.

    Parameters
    ----------
    **values
        Its parameters, by name (the others keep their defaults):

        - ``radius`` (float, default ``2.0``): Helix radius.
        - ``frequency`` (float, default ``0.1``): Turns per unit length of the strand.
        - ``start`` (float, default ``0.0``): Fraction of the length where the curl begins.
    """

    kind = "curl"
    PARAMS = {
        "radius": Param("float", 2.0, minimum=0.0, length=1, doc="helix radius"),
        "frequency": Param("float", 0.1, minimum=0.0, strict_minimum=True, length=-1,
                           doc="turns per unit length of the strand"),
        "start": Param("float", 0.0, minimum=0.0, maximum=1.0, strict_maximum=True,
                       doc="fraction of the length where the curl begins"),
    }
    dense = True
    main = "radius"

    def points_needed(self, lengths):
        """Points along every strand this modifier needs: 16 a turn.

        Parameters
        ----------
        lengths : (n,) ndarray
            Strand lengths.

        Returns
        -------
        int
            ``ceil(POINTS_PER_TURN * frequency * max(lengths)) + 1`` (:data:`POINTS_PER_TURN`),
            with the largest ``frequency`` (a map's larger end).
        """
        turns = value_max(self.values["frequency"]) * float(np.max(lengths, initial=0.0))
        return int(np.ceil(POINTS_PER_TURN * turns)) + 1

    def memory(self, sizes):
        """What curling allocates, stated before it runs: it works in place, block by block.

        Parameters
        ----------
        sizes : Sizes

        Returns
        -------
        sizes : Sizes
            The same strands, the longest as long as its helix: ``sqrt(1 + (2 pi
            frequency radius)^2)`` times, and up to ``4 radius`` more where the
            curl begins (the largest ``radius`` and ``frequency``, a map's larger end).
        n_bytes : int
            :data:`~hairvtk.groom.modifiers.schema.PER_STRAND` bytes a strand (the
            phases and the first frames) and one a parameter given as a map.
        """
        radius, frequency = value_max(self.values["radius"]), value_max(self.values["frequency"])
        helix = float(np.hypot(1.0, 2 * np.pi * frequency * radius))
        return (sizes.replace(longest=sizes.longest * helix + 4 * radius),
                sizes.n * PER_STRAND * (1 + self.n_maps))

    def apply(self, state, rng):
        """Curl the strands (points on the curve).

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
        radius = state.per_strand(self, "radius")
        frequency = state.per_strand(self, "frequency")
        start = state.per_strand(self, "start")
        phase0 = (strand_random(rng, state) * 2 * np.pi).astype(dtype)
        directions = state.directions
        angular = (2 * np.pi * frequency).astype(dtype)

        def work(block):  # one block of strands
            """Work on one block of strands.

            Parameters
            ----------
            block : slice
                The block's strands.
            """
            xyz = state.xyz[:, block]
            # the frames start from the root's t1, so neighbouring strands start their curls alike
            first = tangent_frames(directions[block])[0].T.astype(dtype)  # (3, c)
            edges = xyz[..., 1:] - xyz[..., :-1]
            lengths = edge_lengths(edges)
            t0 = start[block] * lengths.sum(axis=1, keepdims=True)  # where the curl begins
            tangent = tangents(xyz, edges)
            normal, binormal, inverse = reference_frame(tangent)
            # the phase phi0 + 2 pi f (t - t0) in the rotation-minimizing frame, as an angle from
            # the reference normal: one cumulative sum of the frame's steps and 2 pi f |e|
            lengths *= angular[block]
            phi = frame_angles(tangent, normal, binormal, first, plus=lengths)
            phi += phase0[block] - angular[block] * t0
            inverse *= radius[block]  # normal and binormal scaled to the radius
            normal *= np.cos(phi) * inverse
            radial = binormal
            radial *= np.sin(phi) * inverse
            radial += normal  # r u(t)
            # the radial direction where the curl begins: the helix's axis is the strand moved
            # by -r u(t0), so the curl starts on the strand, without a kink
            if np.any(start[block] > 0):
                t = arc_lengths(xyz)
                t -= t0
                begin = np.argmax(t >= 0, axis=1) + m * np.arange(len(t))
                radial -= radial.reshape(3, -1).take(begin, axis=1)[..., None]
                later = (t0 > 0).astype(dtype)  # (c, 1): ramp up after t0, else a step at t0
                ramp = later * smoothstep(t * frequency[block] / RAMP_TURNS)
                ramp += (1.0 - later) * (t >= 0)
                radial *= ramp
            else:  # the curl begins at the root
                radial -= radial[..., :1]
            xyz += radial
        each_block(work, n, m)
        return state


@register
class Frizz(Modifier):
    """Seeded noise across the strand that grows along it: ``amplitude * s^shape``.

    Gaussian 3-D offsets of standard deviation ``amplitude`` at kinks every
    ``1 / frequency`` along the strand, linear between kinks, less their
    component along the strand, scaled by ``s^shape`` (``s`` 0 at the root,
    1 at the tip: the root stays, the tip frizzes most).

    Parameters
    ----------
    **values
        Its parameters, by name (the others keep their defaults):

        - ``amplitude`` (float, default ``1.0``): Offset at the tip (std).
        - ``shape`` (float, default ``1.0``): Exponent of s of the growth along the strand.
        - ``frequency`` (float, default ``0.2``): Kinks per unit length.
    """

    kind = "frizz"
    PARAMS = {
        "amplitude": Param("float", 1.0, minimum=0.0, length=1, doc="offset at the tip (std)"),
        "shape": Param("float", 1.0, minimum=0.0,
                       doc="exponent of s of the growth along the strand"),
        "frequency": Param("float", 0.2, minimum=0.0, strict_minimum=True, length=-1,
                           doc="kinks per unit length"),
    }
    dense = True
    main = "amplitude"

    def points_needed(self, lengths):
        """Points along every strand this modifier needs: 6 a kink.

        Parameters
        ----------
        lengths : (n,) ndarray
            Strand lengths.

        Returns
        -------
        int
            ``ceil(POINTS_PER_KINK * frequency * max(lengths)) + 1`` (:data:`POINTS_PER_KINK`),
            with the largest ``frequency`` (a map's larger end).
        """
        kinks = value_max(self.values["frequency"]) * float(np.max(lengths, initial=0.0))
        return int(np.ceil(POINTS_PER_KINK * kinks)) + 1

    def memory(self, sizes):
        """What the kinks allocate, stated before they are drawn.

        Parameters
        ----------
        sizes : Sizes

        Returns
        -------
        sizes : Sizes
            The same strands, the longest stretched by the kinks' offsets:
            ``sqrt(1 + (4 amplitude frequency)^2)`` times and ``6 amplitude``
            more (a bound of four standard deviations between kinks).
        n_bytes : int
            The arc length and kink position of every point, and the kinks and
            their steps (float32, ``3 x n x kinks`` each, the kinks over the
            longest strand).
        """
        amplitude, frequency = (value_max(self.values["amplitude"]),
                                value_max(self.values["frequency"]))
        kinks = int(np.ceil(frequency * sizes.longest)) + 2
        n_bytes = (2 * sizes.n * sizes.m * sizes.itemsize + 2 * 3 * sizes.n * kinks * 4
                   + sizes.n * PER_STRAND * (1 + self.n_maps))
        stretch = float(np.hypot(1.0, 4 * amplitude * frequency))
        return sizes.replace(longest=sizes.longest * stretch + 6 * amplitude), n_bytes

    def apply(self, state, rng):
        """Kink the strands (points on the curve).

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
        if state.span is not None and state.span[1] != n:  # its kinks are drawn for all at once
            raise ValueError("frizz: cannot be grown in chunks (its kinks are drawn for the "
                             "whole groom); export the groom whole, without --chunk")
        amplitude = state.per_strand(self, "amplitude")
        shape = state.per_strand(self, "shape")
        frequency = state.per_strand(self, "frequency")
        t = np.empty((n, m), dtype)

        def work(block):  # one block of strands
            """Work on one block of strands.

            Parameters
            ----------
            block : slice
                The block's strands.
            """
            t[block] = arc_lengths(state.xyz[:, block])
        each_block(work, n, m)
        x = t * frequency  # position in kinks
        n_kinks = int(np.ceil(float(np.max(x, initial=0.0)))) + 2
        kinks = rng.standard_normal((3, n, n_kinks), dtype=np.float32).astype(dtype, copy=False)
        ahead = np.zeros_like(kinks)  # from each kink to the next (0 after the last)
        np.subtract(kinks[..., 1:], kinks[..., :-1], out=ahead[..., :-1])
        power = shape[0, 0] if np.all(shape == shape[0, 0]) else None

        def work(block):  # one block of strands
            """Work on one block of strands.

            Parameters
            ----------
            block : slice
                The block's strands.
            """
            xyz = state.xyz[:, block]
            c = xyz.shape[1]
            xb = x[block]
            low = np.floor(xb)
            xb -= low  # the weight of the next kink
            index = low.astype(np.intp)  # <= n_kinks - 2: n_kinks covers the longest strand
            index += n_kinks * np.arange(c)[:, None]  # into the block's flat (c * n_kinks) kinks
            noise = kinks[:, block].reshape(3, c * n_kinks).take(index, axis=-1)
            step = ahead[:, block].reshape(3, c * n_kinks).take(index, axis=-1)
            step *= xb
            noise += step
            tangent = tangents(xyz)
            noise -= dot(noise, tangent) * tangent
            tb = t[block]
            s = tb * (1.0 / np.maximum(tb[:, -1:], np.finfo(dtype).tiny))
            if power is None:
                s **= shape[block]
            elif power != 1:
                s **= power
            s *= amplitude[block]
            noise *= s
            xyz += noise
        each_block(work, n, m)
        return state
