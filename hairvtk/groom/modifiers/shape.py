"""Curl and frizz: offsets across the strand, in its rotation-minimizing frame."""

from __future__ import annotations

import numpy as np

from .. import tubes
from ..growth import tangent_frames
from .base import Modifier, Param, State, per_strand, register, smoothstep, value_max

#: Points per curl turn: the centreline through 16 points a turn (sharpened, see
#: :func:`hairvtk.groom.modifiers.sharpen`) keeps the helix's radius to 0.1 %.
POINTS_PER_TURN = 16
#: With ``start > 0``, a curl's radius grows from 0 over this many turns after it.
RAMP_TURNS = 0.25
#: Points per frizz kink.
POINTS_PER_KINK = 6


def _cross(a, b):
    """Cross products along the last axis (faster than ``np.cross`` on large arrays)."""
    out = np.empty_like(a)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def strand_frames(state: State):
    """Unit tangents and rotation-minimizing normals ``(n, m, 3)`` along the strands.

    The frames start from the root's ``t1`` (:func:`hairvtk.groom.growth.tangent_frames`),
    so neighbouring strands start their curls in the same direction.
    """
    tangents = tubes.centerline_tangents(state.points)
    first, _ = tangent_frames(state.directions)
    normals = tubes.rotation_minimizing_frames(state.points, tangents, first)
    return tangents, normals


@register
class Curl(Modifier):
    """A helix around the strand: ``radius``, ``frequency`` turns per unit length, from ``start``.

    Every point at arc length ``t`` (of the strand before curling) moves by
    ``a(t) (u(t) - u(t0))``, ``u = cos phi e1 + sin phi e2``,
    ``phi = 2 pi frequency (t - t0) + phi0``, in the strand's
    rotation-minimizing frame ``(e1, e2)`` (Wang et al. 2008),
    ``t0 = start * L``, a random phase ``phi0`` per strand, and ``a``
    ``radius`` around an axis moved by ``-radius u(t0)``, so the curl begins
    on the strand. With ``start > 0``, ``a`` rises smoothly from 0 over the
    first :data:`RAMP_TURNS` turns after ``t0`` (no kink where the straight
    part ends); with ``start = 0`` the strand is the helix from its root,
    leaving it along the helix's tangent. On a straight strand it is the helix of radius
    ``r`` and pitch ``1 / frequency``: curvature ``r / (r^2 + c^2)``, torsion
    ``c / (r^2 + c^2)``, ``c = 1 / (2 pi frequency)``.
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
        turns = value_max(self.values["frequency"]) * float(np.max(lengths, initial=0.0))
        return int(np.ceil(POINTS_PER_TURN * turns)) + 1

    def apply(self, state, rng):
        n = state.n
        radius = per_strand(state.values(self, "radius"), n)
        frequency = per_strand(state.values(self, "frequency"), n)
        start = per_strand(state.values(self, "start"), n)
        phase0 = rng.random((n, 1)) * 2 * np.pi
        t = state.arc_lengths()
        length = t[:, -1:]
        t0 = start * length
        phi = 2 * np.pi * frequency * (t - t0) + phase0
        ramp = np.where(t0 > 0, smoothstep((t - t0) * frequency / RAMP_TURNS),
                        (t >= t0).astype(float))
        tangents, e1 = strand_frames(state)
        e2 = _cross(tangents, e1)
        radial = np.cos(phi)[..., None] * e1 + np.sin(phi)[..., None] * e2
        # the radial direction where the curl begins: the helix's axis is the strand moved
        # by -r u(t0), so the curl starts on the strand, without a kink
        begin = np.argmax(t >= t0, axis=1)
        radial_0 = np.take_along_axis(radial, begin[:, None, None], axis=1)
        offset = (radius * ramp)[..., None] * (radial - radial_0)
        return state.replace(points=state.points + offset)


@register
class Frizz(Modifier):
    """Seeded noise across the strand that grows along it: ``amplitude * s^shape``.

    Gaussian 3-D offsets of standard deviation ``amplitude`` at kinks every
    ``1 / frequency`` along the strand, linear between kinks, less their
    component along the strand, scaled by ``s^shape`` (``s`` 0 at the root,
    1 at the tip: the root stays, the tip frizzes most).
    """

    kind = "frizz"
    PARAMS = {
        "amplitude": Param("float", 1.0, minimum=0.0, length=1, doc="offset at the tip (std)"),
        "shape": Param("float", 1.0, minimum=0.0, doc="exponent of s of the growth along the strand"),
        "frequency": Param("float", 0.2, minimum=0.0, strict_minimum=True, length=-1,
                           doc="kinks per unit length"),
    }
    dense = True
    main = "amplitude"

    def points_needed(self, lengths):
        kinks = value_max(self.values["frequency"]) * float(np.max(lengths, initial=0.0))
        return int(np.ceil(POINTS_PER_KINK * kinks)) + 1

    def apply(self, state, rng):
        n = state.n
        amplitude = per_strand(state.values(self, "amplitude"), n)
        shape = per_strand(state.values(self, "shape"), n)
        frequency = per_strand(state.values(self, "frequency"), n)
        t = state.arc_lengths()
        length = t[:, -1:]
        x = t * frequency  # position in kinks
        n_kinks = int(np.ceil(float(np.max(x, initial=0.0)))) + 2
        kinks = rng.standard_normal((n, n_kinks, 3))
        low = np.minimum(np.floor(x).astype(np.int64), n_kinks - 2)
        w = (x - low)[..., None]
        a = np.take_along_axis(kinks, low[..., None], axis=1)
        b = np.take_along_axis(kinks, low[..., None] + 1, axis=1)
        noise = a + w * (b - a)
        tangents = tubes.centerline_tangents(state.points)
        noise -= np.sum(noise * tangents, axis=-1, keepdims=True) * tangents
        s = np.divide(t, length, out=np.zeros_like(t), where=length > 0)
        offset = (amplitude * s**shape)[..., None] * noise
        return state.replace(points=state.points + offset)
