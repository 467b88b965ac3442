"""The hair files' errors, in a module of their own that imports nothing.

Every reader (:mod:`hairvtk.io.hair`, ``salon``, ``tressfx``, ``ct2hair``,
``usd``, the VTK lines, ``.npz``) raises :class:`HairFormatError`, one line
naming the file and the fault, and warns :class:`HairFormatWarning`.
"""

from __future__ import annotations

__all__ = ["HairFormatError", "HairFormatWarning"]


class HairFormatError(ValueError):
    """A hair file is malformed; the message names the file and what is wrong."""


class HairFormatWarning(UserWarning):
    """A hair file has something the reference reader ignores (trailing bytes, unknown flags)."""
