"""The groom layer's errors, in a module of their own that imports nothing.

:class:`ParamError` is raised by the parameters (:mod:`hairvtk.groom.params`),
the modifiers' schema, density maps, presets and everything that checks a
value; :class:`MemoryLimitError` by the memory guard
(:mod:`hairvtk.groom.memory`). Any module may import them without importing
the modules that raise them.
"""

from __future__ import annotations

__all__ = ["MemoryLimitError", "ParamError"]


class ParamError(ValueError):
    """A parameter has a bad value; the message names the parameter and the value."""


class MemoryLimitError(ParamError):
    """The groom would take more memory than allowed (``need`` and ``limit`` in bytes).

    Parameters
    ----------
    message : str
        The one line: what would take the memory, and how to raise the limit.
    need : int, default: 0
        Bytes the groom, file or step would take.
    limit : float, default: 0.0
        Bytes allowed.
    """

    def __init__(self, message, *, need: int = 0, limit: float = 0.0):
        super().__init__(message)
        self.need, self.limit = need, limit
