"""
A multi-view dataset for strand reconstruction
==============================================

:func:`hairvtk.view.dataset.write_dataset` (``hairvtk dataset GROOM -o DIR --views N``)
renders N views of a groom from seeded cameras on a sphere around it, with the ground truth
reconstruction methods train on: per view the colour image, the hair mask, a depth map and an
orientation map (NeuralHaircut's encoding: each hair pixel's 2D strand direction as an angle in
[0, pi)), the cameras in COLMAP's text format, and the strands themselves. Here four small views
of a groom, one view's four images, and its camera read back from ``images.txt``.
"""

import json
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from PIL import Image

from hairvtk import HairParams, grow
from hairvtk.view.dataset import write_dataset

groom = grow(HairParams(base="sphere", clusters=10, strands_per_cluster=20, parts=8,
                        length_range=25.0, rest_angle_range=20.0, thickness=1.5))
folder = Path(tempfile.mkdtemp()) / "views"
manifest = write_dataset(groom, folder, n_views=4, window_size=(320, 240), progress=False)
print(json.dumps({key: manifest[key] for key in ("views", "window_size", "seed")}))
print(sorted(p.name for p in folder.iterdir()))
poses = [line for line in (folder / "sparse" / "0" / "images.txt").read_text().splitlines()
         if line and not line.startswith("#")]
print("view 0's pose, QW QX QY QZ TX TY TZ:", poses[0].split()[1:8])

image = np.asarray(Image.open(folder / "images" / "000.png"))
mask = np.asarray(Image.open(folder / "masks" / "000.png"))
orientation = np.asarray(Image.open(folder / "orientation" / "000.png")).astype(float)
depth = np.load(folder / "depth" / "000.npy")
theta = np.where(mask > 0, orientation / 180.0 * np.pi, np.nan)

fig, axes = plt.subplots(1, 4, figsize=(13, 2.8))
shown = [(image, "colour", None), (mask, "hair mask", "gray"),
         (theta, "orientation (0 to pi)", "twilight"),
         (np.where(depth > 0, depth, np.nan), "depth", "viridis")]
for ax, (data, title, cmap) in zip(axes, shown):
    ax.imshow(data, cmap=cmap)
    ax.set_title(title)
    ax.axis("off")
fig.tight_layout()
plt.show()
