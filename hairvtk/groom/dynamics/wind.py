"""Wind: a steady push and seeded turbulence, smooth in time and over the groom."""

from __future__ import annotations

import numpy as np

#: Waves summed for the turbulence.
N_WAVES = 4
#: Range of the waves' frequencies (Hz).
FREQUENCIES = (0.3, 1.5)


class Wind:
    """Wind as an acceleration (length / s^2) per strand, pushing across the strands.

    ``wind * (1 + turbulence * g(t, root)) + turbulence * |wind| * n(t, root)``:
    ``g`` a gust factor and ``n`` a sideways vector, each a sum of
    :data:`N_WAVES` travelling waves of seeded frequencies, directions and
    phases, of unit amplitude in all; ``size`` sets their wavelength (the
    groom's size), so neighbouring strands move together.

    Parameters
    ----------
    wind : (3,) array_like
    turbulence : float
    roots : (n, 3) ndarray
    size : float
    seed : int
    """

    def __init__(self, wind, turbulence, roots, size, seed):
        self.wind = np.asarray(wind, float)
        self.turbulence = float(turbulence)
        self.strength = float(np.sqrt((self.wind * self.wind).sum()))  # element-wise, no BLAS
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(22,)))
        self.omega = 2 * np.pi * rng.uniform(*FREQUENCIES, size=(4, N_WAVES))
        directions = rng.normal(size=(4, N_WAVES, 3))
        directions /= np.linalg.norm(directions, axis=-1, keepdims=True)
        k = 2 * np.pi / max(float(size), 1e-300)
        roots = np.asarray(roots, float)
        # the phase of every wave at every root (n, 4, N_WAVES), computed once
        self.phase = (k * (roots[:, None, None, :] * directions).sum(axis=-1)
                      + rng.uniform(0, 2 * np.pi, size=(4, N_WAVES)))
        self.amplitude = 1.0 / np.sqrt(N_WAVES)
        self.n = len(roots)

    @property
    def active(self) -> bool:
        """Whether the wind blows at all (its strength is above zero)."""
        return self.strength > 0

    def at(self, t):
        """Acceleration ``(3, 1, n)`` at time ``t`` for every strand.

        Parameters
        ----------
        t : float
            Seconds.

        Returns
        -------
        (3, 1, n) float ndarray
            Length units / s^2 (a new array): the steady wind when there is no
            turbulence.
        """
        base = np.broadcast_to(self.wind.reshape(3, 1, 1), (3, 1, self.n)).copy()
        if self.turbulence == 0 or not self.active:
            return base
        waves = np.sin(self.omega * t + self.phase).sum(axis=-1) * self.amplitude  # (n, 4)
        base *= 1.0 + self.turbulence * waves[None, None, :, 0]
        base += (self.turbulence * self.strength) * waves[:, 1:].T[:, None, :]
        return base
