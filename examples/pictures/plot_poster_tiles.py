"""
Posters in tiles, and no black picture
======================================

An OpenGL context draws frames up to a size of its own (16384 pixels a side under Mesa's
llvmpipe), and super-sampling draws a frame sqrt(5) times as wide and tall as the picture, so
one frame holds a picture up to 7327 pixels a side. A larger picture, up to 16384 x 16384 (an A0
poster at 300 dpi is 9933 x 14043), is drawn in tiles, each a window onto the same projection
(:func:`hairvtk.view.pictures.tile_layout`), and stitched: ``hairvtk render --window-size 9933
14043 -o poster.png``. Here the poster's layout is drawn over a small picture of the same
groom at the poster's shape. And a picture that comes back of one colour where the hair lies in
view is refused (:func:`hairvtk.view.pictures.check_picture`), never written.
"""

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Rectangle

from hairvtk import grow, load_preset
from hairvtk.view import render
from hairvtk.view.camera import resolve_camera
from hairvtk.view.options import BlankPictureError
from hairvtk.view.pictures import check_picture, tile_layout

poster, frame_limit, scale = (9933, 14043), (7327, 7327), 30
frame, tiles = tile_layout(poster, frame_limit)
print(f"{len(tiles)} tiles of {frame[0]} x {frame[1]} for a {poster[0]} x {poster[1]} poster")

groom = grow(load_preset("fig13", clusters=40, strands_per_cluster=25))
small = (poster[0] // scale, poster[1] // scale)
picture = render(groom, window_size=small, lod="auto")

black = np.zeros_like(picture)                       # what a failed framebuffer gave back
try:
    check_picture(black, groom, resolve_camera(groom, None, small), small, engine="VTK")
except BlankPictureError as error:
    print(error)

fig, ax = plt.subplots(figsize=(4.5, 6))
ax.imshow(picture)
for (left, top, right, bottom), (x, y) in tiles:
    ax.add_patch(Rectangle((left / scale, top / scale), (right - left) / scale,
                           (bottom - top) / scale, fill=False, color="tab:blue", lw=1.5))
    ax.add_patch(Rectangle((x / scale, y / scale), frame[0] / scale, frame[1] / scale,
                           fill=False, color="tab:orange", lw=0.8, ls="--"))
ax.set_title(f"A0 at 300 dpi: {len(tiles)} tiles (blue), their frames (orange)", fontsize=9)
ax.axis("off")
plt.show()
