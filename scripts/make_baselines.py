"""Render the image-regression baselines of the paper's Figures 11-16 into tests/baseline/.

Run after a change that is meant to alter how hair looks, look at the new
images, and commit them with the change:

    python scripts/make_baselines.py
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_image_regression import BASELINE, FIGURES, render_figure  # noqa: E402

from hairvtk.io import save_png  # noqa: E402


def main():
    BASELINE.mkdir(exist_ok=True)
    for name in FIGURES:
        save_png(BASELINE / f"{name}.png", render_figure(name))
        print(f"wrote {BASELINE / name}.png")


if __name__ == "__main__":
    main()
