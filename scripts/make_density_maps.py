"""Regenerate the density-map images in data/density/ (grayscale PNGs, 64 x 64).

Grey level is the fraction of strands kept (HairParams(density_map=...)); black
keeps none. Row 0 is the top of the image (texture v = 1), column 0 the left (u = 0).

    python scripts/make_density_maps.py [output_dir]
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from skimage import io

SIZE = 64


def maps(size: int = SIZE) -> dict[str, np.ndarray]:
    """Every map as a ``(size, size)`` uint8 array."""
    # Pixel centres in [0, 1]: x to the right, y downwards.
    y, x = np.mgrid[0:size, 0:size] / (size - 1)
    half = np.where(x < 0.5, 0.0, 1.0)                      # left half bald
    gradient = x                                            # from bald (left) to full (right)
    r = np.hypot(x - 0.5, y - 0.5)
    bald_patch = np.where(r < 0.2, 0.0, 1.0)                # a bald disk in the middle
    crown = np.clip((y - 0.2) / 0.2, 0.0, 1.0)              # top fifth bald, thinning below it
    return {name: np.rint(255 * image).astype(np.uint8) for name, image in
            (("half", half), ("gradient", gradient), ("bald_patch", bald_patch), ("crown", crown))}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    out = Path(argv[0]) if argv else Path(__file__).resolve().parent.parent / "data" / "density"
    out.mkdir(parents=True, exist_ok=True)
    for name, image in maps().items():
        io.imsave(out / f"{name}.png", image, check_contrast=False)
        print(out / f"{name}.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
