"""
Frames and chunks on Dask
=========================

An animation's frames as Dask tasks (:func:`hairvtk.sweep.render_animation`): each frame one
task, written to ``frame_00000.png``, ... atomically, a rerun skipping the frames already
there. Then one groom drawn in chunks on the workers and composited by depth
(:func:`hairvtk.sweep.render_groom`), against the same groom in one chunk. On the command
line: ``hairvtk simulate ... --engine mitsuba --workers 2 -o shot.mp4`` and
``hairvtk render GROOM --workers 2 -o big.png``.
"""

import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from hairvtk import HairParams
from hairvtk.groom.dynamics import simulate
from hairvtk.sweep import GroomRecipe, local_client, make_job, render_animation, render_groom

# sphinx_gallery_parallel = False
# Dask starts its workers as new processes, which import this script again: run only as the
# main program.
if __name__ == "__main__":
    params = HairParams(clusters=30, strands_per_cluster=10, parts=6)
    animation = simulate(params, seconds=0.2, fps=20, wind=(400.0, 0.0, 0.0))
    folder = Path(tempfile.mkdtemp()) / "frames"
    job = make_job(animation.rest, window_size=(240, 180))
    with local_client(2) as client:
        first = render_animation(animation, folder, job, client=client)
        again = render_animation(animation, folder, job, client=client)
        print(f"{first.rendered} frames drawn; the rerun skipped {again.skipped}")
        recipe = GroomRecipe(params=params.to_dict())
        one = render_groom(recipe, client=client, n_chunks=1, window_size=(240, 180))
        two = render_groom(recipe, client=client, n_chunks=2, window_size=(240, 180))
    differ = np.abs(two.image.astype(int) - one.image.astype(int)).max(axis=2) > 2
    print(f"composite of 2 chunks: {differ.mean() * 100:.3f} % of pixels off by more than 2/255")

    frames = sorted(folder.glob("frame_*.png"))
    fig, axes = plt.subplots(1, 3, figsize=(10, 2.8))
    for ax, image, title in zip(axes, (plt.imread(frames[0]), plt.imread(frames[-1]), two.image),
                                ("frame 0", f"frame {len(frames) - 1}", "2 chunks composited")):
        ax.imshow(image)
        ax.set_title(title)
        ax.axis("off")
    plt.show()
