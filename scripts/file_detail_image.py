"""The README's picture of a hair file drawn at its own detail: docs/images/file_detail.png.

    python scripts/file_detail_image.py [--out docs/images/file_detail.png] [--lod full]

The ``curly`` preset is exported to a ``.hair`` file (199 points a strand),
then ``hairvtk render`` draws, with the same camera, colour and tessellation
around: the preset; the file as it is read now (its own 199 samples along);
the file at ``--samples-along 20`` (what every file got before). The three are
put side by side, labelled, with the mean pixel difference of each file
picture from the preset's printed.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

#: The same picture for all three: a close view of the ringlets on the sphere's side.
PICTURE = ["--window-size", "640", "480", "--camera", "25", "5", "2.2", "--color", "blonde",
           "--samples-around", "10"]


def render(source, out, *options, lod="full"):
    from hairvtk.cli import main

    status = main(["render", str(source), "--lod", lod, *PICTURE, *options, "-o", str(out)])
    if status != 0:
        raise SystemExit(f"hairvtk render {source} exited with {status}")
    import imageio.v3 as iio

    return np.asarray(iio.imread(out))[..., :3]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/images/file_detail.png")
    parser.add_argument("--lod", default="full", choices=("full", "auto"))
    args = parser.parse_args(argv)
    from hairvtk.cli import main as hairvtk
    from hairvtk.io import save_png
    from hairvtk.view.paper import _label

    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        path = folder / "curly.hair"
        if hairvtk(["export", "curly", "-o", str(path)]) != 0:
            raise SystemExit("hairvtk export curly failed")
        preset = render("curly", folder / "preset.png", lod=args.lod)
        own = render(path, folder / "own.png", "--base", "sphere", lod=args.lod)
        coarse = render(path, folder / "coarse.png", "--base", "sphere", "--samples-along", "20",
                        lod=args.lod)
    for name, image in (("own detail", own), ("20 samples along", coarse)):
        print(f"{name}: mean |difference| from the preset "
              f"{np.abs(image.astype(int) - preset).mean():.2f} "
              f"grey levels")
    def labelled(picture, text):  # the label on a white band above the picture
        band = np.full((picture.shape[0] // 12, picture.shape[1], 3), 255, dtype=np.uint8)
        return np.concatenate([_label(band, text), picture])

    image = np.concatenate([labelled(preset, "the curly preset"),
                            labelled(own, "curly.hair: its own 199 samples along"),
                            labelled(coarse, "curly.hair at 20 samples along (before)")], axis=1)
    save_png(args.out, image, metadata={"hairvtk:figure": "a hair file drawn at its own detail"})
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
