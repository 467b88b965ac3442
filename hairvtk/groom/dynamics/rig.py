"""The rig: what a simulation steps (the guides, as chains) and how a frame's groom is made.

:func:`~hairvtk.groom.dynamics.simulate` and :class:`~hairvtk.groom.dynamics.Simulation`
step a :class:`Rig`'s chains; the rig makes the whole groom of every frame from them (the
guides' own points following the chains, the children of an ``interpolate`` modifier
following their guides, the modifiers after it run again).
"""

from __future__ import annotations

import numpy as np

from ..growing import grow
from ..model import Groom
from ..modifiers import Modifier, apply_modifiers, check_modifiers, modify
from ..params import HairParams
from .follow import Follower, chains


def _interpolate_index(modifiers):
    for i, modifier in enumerate(modifiers):
        kind = (modifier.get("type") if isinstance(modifier, dict)
                else getattr(modifier, "kind", None))
        if kind == "interpolate":
            return i
    return None


class Rig:
    """What is simulated (the guides) and how the groom is made from them on every frame.

    A groom whose stack has ``interpolate`` is simulated by its guides (the
    strands the stack has made before ``interpolate``); the children follow
    them through weights computed once, and the modifiers after
    ``interpolate`` run on every frame. Any other groom is its own guides.

    The solver steps ``chains``: the guides' centrelines at even arc length
    (:func:`~hairvtk.groom.dynamics.follow.chains`), rounded to float32 as the
    frames are kept. The guides' own points follow them by arc length
    (:class:`~hairvtk.groom.dynamics.follow.Follower`), so frame 0 is the groom.

    Parameters
    ----------
    source : Groom or HairParams
        The groom, or the parameters to grow its guides from.
    modifiers : sequence of dict, optional
        A stack to run on a groom's strands (as for :func:`simulate`).
    shape : Shape, optional
        The base of ``HairParams`` whose base is a mesh file, read above the
        groom layer (as for :func:`simulate`).

    Attributes
    ----------
    guides : Curves
        The simulated strands at rest, the groom's own points.
    chains : Curves
        The solver's chains at rest, one a guide, of its point count up to 32.
    """

    def __init__(self, source, *, modifiers=None, shape=None):

        params = source if isinstance(source, HairParams) else getattr(source, "params", None)
        if not isinstance(source, (HairParams, Groom)):
            raise TypeError("groom must be a hairvtk.Groom or HairParams, "
                            f"got {type(source).__name__}")
        self.memo = {}
        if modifiers is not None:
            if not isinstance(source, Groom):
                raise TypeError("modifiers= is for a Groom (a HairParams has its own stack)")
            self._loaded(source, modifiers)
            return
        split = None if params is None else _interpolate_index(params.modifiers)
        if isinstance(source, Groom) and split is None:
            self.template, self.params, self.suffix = source, source.params, None
            self._chains(source.strands)
            self.shape = source.shape
            self.metadata = dict(source.metadata)
            return
        self.params = params
        prefix = params.replace(modifiers=params.modifiers[:split] if split is not None
                                else params.modifiers)
        guide_groom = grow(prefix, tessellate=False, shape=shape)
        self.template, self.shape = guide_groom, guide_groom.shape
        self._chains(guide_groom.strands)
        self.metadata = dict(getattr(source, "metadata", {}) or {})
        self.split = split
        if split is None:
            self.suffix = None
            return
        suffix = [Modifier.from_dict(m, name=f"modifiers[{split + i}]")
                  for i, m in enumerate(params.modifiers[split:])]
        if params.length_scale == "base" and self.shape is not None:
            suffix = [m.scaled(float(self.shape.size)) for m in suffix]
        self.suffix = suffix
        self.rest = self.groom(self.chains.points)  # the plan computed once, here

    def _chains(self, guides):
        """The guides, their chains (float32 as the frames are kept) and how the guides follow."""
        self.guides = guides
        rest, arcs = chains(guides, through_points=self.template.through_points)
        self.chains = rest.replace(points=rest.points.astype(np.float32).astype(float))
        self.follower = Follower(guides, self.chains, arcs)

    def _loaded(self, groom, modifiers):
        """A groom with a stack of its own to run (a loaded file's ``--modifier``).

        The strands before ``interpolate`` are the guides, its children follow them.
        """
        stack = list(check_modifiers(modifiers))
        split = _interpolate_index(stack)
        before = stack if split is None else stack[:split]
        guide_groom = modify(groom, before) if before else groom
        self.params, self.shape = groom.params, groom.shape
        self.template = guide_groom
        self._chains(guide_groom.strands)
        self.metadata = dict(groom.metadata)
        self.split = split
        self.suffix = None if split is None else [m for m in stack[split:]]
        if self.suffix is not None:
            self.rest = self.groom(self.chains.points)

    def groom(self, chain_points):
        """The whole groom with the chains at ``chain_points`` ``(n_chain_points, 3)``.

        Parameters
        ----------
        chain_points : (n_chain_points, 3) array_like
            The chains' points, laid out as ``chains`` (a frame of :class:`Animation`'s
            ``guides``, or :meth:`Simulation.advance`).

        Returns
        -------
        hairvtk.Groom
            The guides, their own points following the chains, or the children made
            from them by the modifiers after ``interpolate`` (the plan computed once,
            kept in ``memo``). With the chains at rest, the groom itself, bit for bit.
        """
        strands = self.guides.replace(points=self.follower.points(chain_points))
        t = self.template
        if self.suffix is None:
            return Groom(strands, through_points=t.through_points, base=t.shape, params=t.params,
                         samples_along=t.samples_along, samples_around=t.samples_around,
                         rings=t.rings, metadata=t.metadata)
        params = self.params
        out, along = apply_modifiers(strands, params, modifiers=self.suffix, shape=self.shape,
                                     length_scale="absolute", first_index=self.split,
                                     memo=self.memo, through_points=t.through_points,
                                     samples_along=t.samples_along)
        return Groom(out, through_points=False, base=self.shape, params=params, samples_along=along,
                     samples_around=t.samples_around, rings=t.rings,
                     metadata=t.metadata if params is None else None)
