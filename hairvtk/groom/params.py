"""HairParams: every choice the user makes, validated when made."""

from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass, fields
from pathlib import Path

from .._checks import check_choice, check_float, check_int
from .errors import ParamError

BASES = ("plane", "sphere", "torus")
STYLES = ("messy", "combed")
TWISTS = ("frame", "paper")
RINGS = ("aligned", "translate")
ROOTS = ("area", "vertex")
LENGTH_SCALES = ("absolute", "base")

#: Largest count accepted for any one integer field (the memory guard judges the product).
MAX_COUNT = 10**9


@dataclass(frozen=True)
class HairParams:
    """Parameters of a groom, in the paper's words.

    Parameters
    ----------
    base : str, default: "plane"
        ``"plane"``, ``"sphere"``, ``"torus"``, or the path of a mesh file
        pyvista reads (``.vtp``, ``.stl``, ``.obj``, ``.ply``, ...).
    style : {"messy", "combed"}, default: "messy"
        Messy draws the random twist for every strand; combed draws it once
        per cluster and shares it among the cluster's strands.
    clusters : int, default: 100
        Number of clusters.
    strands_per_cluster : int, default: 50
        Strands in each cluster.
    parts : int, default: 10
        Parts per strand; a strand has ``parts + 1`` rings.
    length_range : float, default: 40.0
        Each part grows by a uniform draw in ``[0, length_range]``.
    rest_angle_range : float, default: 40.0
        Each ring centre wanders from the root by a uniform draw in
        ``[-rest_angle_range / 2, rest_angle_range / 2]`` (a length, as in the
        paper's Figure 9).
    seed : int, default: 0
        Seed of the random generator.
    thickness : float, default: 1.0
        Strand radius at the root.
    taper : float, default: 0.0
        Fraction by which the radius shrinks to the tip, in ``[0, 1)``.
    twist : {"frame", "paper"}, default: "frame"
        Twist rule: Figure 9 in the root's local frame, or literally in x, y, z.
    rings : {"aligned", "translate"}, default: "aligned"
        Rings perpendicular to the centreline, or the paper's translated circle.
    roots : {"area", "vertex"}, default: "area"
        Cluster centres area-uniform on the exact surface, or at random
        vertices of the tessellated base (the paper's way). Ignored on the plane.
    density_map : str or None, default: None
        Grayscale image mapped through the base's texture coordinates: the
        grey level is the fraction of strands kept; black keeps none.
    base_size : float or None, default: None
        Plane side, sphere radius or torus major radius (defaults 400, 100, 100).
    minor_radius : float or None, default: None
        Torus tube radius (default ``0.4 * base_size``).
    base_resolution : int, default: 20
        Tessellation of the sphere and torus (n x n), and vertex count
        per side of the plane minus one.
    samples_along, samples_around : int, default: 20
        Tessellation of each strand (the paper's 20 x 20).
    max_memory : float or None, default: None
        Largest groom to build, in bytes (default: half the available memory).
    modifiers : tuple of dict, default: ()
        The modifier stack, applied in order to the strand curves after the
        paper's growth and before the tubes (:mod:`hairvtk.groom.modifiers`):
        dicts ``{"type": "curl", "radius": 2.0, ...}`` or the modifier
        classes (``Curl(radius=2)``), stored as plain dicts.
    length_scale : {"absolute", "base"}, default: "absolute"
        ``"base"``: lengths (``length_range``, ``rest_angle_range``,
        ``thickness`` and the modifiers' lengths) are fractions of the base
        size (plane side, sphere radius, torus major radius, mesh diagonal).
    """

    base: str = "plane"
    style: str = "messy"
    clusters: int = 100
    strands_per_cluster: int = 50
    parts: int = 10
    length_range: float = 40.0
    rest_angle_range: float = 40.0
    seed: int = 0
    thickness: float = 1.0
    taper: float = 0.0
    twist: str = "frame"
    rings: str = "aligned"
    roots: str = "area"
    density_map: str | None = None
    base_size: float | None = None
    minor_radius: float | None = None
    base_resolution: int = 20
    samples_along: int = 20
    samples_around: int = 20
    max_memory: float | None = None
    modifiers: tuple = ()
    length_scale: str = "absolute"

    def __post_init__(self):
        try:
            self._validate()
        except (TypeError, ValueError) as error:
            raise ParamError(str(error)) from None

    def _validate(self):
        put = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731
        if not isinstance(self.base, (str, os.PathLike)) or not str(self.base):
            raise ValueError(f"base must be one of {', '.join(BASES)} or a mesh file, "
                             f"got {self.base!r}")
        put("base", str(self.base))
        if self.base not in BASES and not Path(self.base).is_file():
            raise ValueError(
                f"base must be one of {', '.join(BASES)} or an existing mesh file, "
                f"got {self.base!r}"
            )
        check_choice(self.style, "style", STYLES)
        check_choice(self.twist, "twist", TWISTS)
        check_choice(self.rings, "rings", RINGS)
        check_choice(self.roots, "roots", ROOTS)
        check_choice(self.length_scale, "length_scale", LENGTH_SCALES)
        from .modifiers.schema import check_modifiers

        put("modifiers", check_modifiers(self.modifiers))
        for name in ("clusters", "strands_per_cluster", "parts"):
            put(name, check_int(getattr(self, name), name, minimum=1, maximum=MAX_COUNT))
        put("seed", check_int(self.seed, "seed", minimum=0, maximum=2**63 - 1))
        put("base_resolution", check_int(self.base_resolution, "base_resolution", minimum=3,
                                         maximum=4096))
        for name in ("samples_along", "samples_around"):
            put(name, check_int(getattr(self, name), name, minimum=3, maximum=4096))
        put("length_range", check_float(self.length_range, "length_range", minimum=0.0,
                                        strict_minimum=True))
        put("rest_angle_range", check_float(self.rest_angle_range, "rest_angle_range", minimum=0.0))
        put("thickness", check_float(self.thickness, "thickness", minimum=0.0, strict_minimum=True))
        put("taper", check_float(self.taper, "taper", minimum=0.0, maximum=1.0,
                                 strict_maximum=True))
        for name in ("base_size", "minor_radius", "max_memory"):
            value = getattr(self, name)
            if value is not None:
                put(name, check_float(value, name, minimum=0.0, strict_minimum=True))
        if self.minor_radius is not None and self.base == "torus":
            major = self.base_size if self.base_size is not None else 100.0
            if self.minor_radius >= major:
                raise ValueError(f"minor_radius must be < base_size = {major}, "
                                 f"got {self.minor_radius}")
        if self.density_map is not None:
            if not isinstance(self.density_map, (str, os.PathLike)):
                raise TypeError(f"density_map must be an image path, got {self.density_map!r}")
            put("density_map", str(self.density_map))
            if not Path(self.density_map).is_file():
                raise ValueError(f"density_map must be an existing image file, "
                                 f"got {self.density_map!r}")

    @property
    def n_strands(self) -> int:
        """Strands asked for: ``clusters * strands_per_cluster`` (before any density map)."""
        return self.clusters * self.strands_per_cluster

    def __hash__(self):
        return hash(self.to_json())

    def replace(self, **changes) -> "HairParams":
        """A copy with some fields changed (validated again).

        Parameters
        ----------
        **changes
            Fields and their new values (e.g. ``parts=10, seed=3``).

        Returns
        -------
        HairParams

        Raises
        ------
        ParamError
            For a value that does not validate.
        """
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain dictionary of every field (``modifiers`` a list of dicts, as JSON reads it back).

        Returns
        -------
        dict
            Field name -> value, every field; :meth:`from_dict` takes it back.
        """
        data = dataclasses.asdict(self)
        data["modifiers"] = [dict(m) for m in data["modifiers"]]
        return data

    @classmethod
    def from_dict(cls, data: dict) -> "HairParams":
        """Build from a dictionary; unknown keys are an error naming them.

        Parameters
        ----------
        data : dict
            Field name -> value (as :meth:`to_dict` gives); fields left out take
            their defaults.

        Returns
        -------
        HairParams

        Raises
        ------
        ParamError
            For a value that is not a dict, an unknown key, or a value that does not
            validate.
        """
        if not isinstance(data, dict):
            raise ParamError(f"parameters must be a JSON object, got {type(data).__name__}")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ParamError(f"unknown parameter {unknown[0]!r} "
                             f"(known: {', '.join(sorted(known))})")
        return cls(**data)

    def to_json(self) -> str:
        """JSON text of :meth:`to_dict`.

        Returns
        -------
        str
            Keys sorted (equal parameters give equal text); :meth:`from_json` reads it.
        """
        return json.dumps(self.to_dict(), sort_keys=True)

    @classmethod
    def from_json(cls, text: str) -> "HairParams":
        """Inverse of :meth:`to_json`.

        Parameters
        ----------
        text : str
            A JSON object of fields.

        Returns
        -------
        HairParams

        Raises
        ------
        ParamError
            For text that is not valid JSON, or as :meth:`from_dict`.
        """
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise ParamError(f"parameters are not valid JSON: {error.msg} "
                             f"at line {error.lineno}") from None
        return cls.from_dict(data)
