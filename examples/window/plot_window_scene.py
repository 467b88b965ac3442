"""
What the window shows
=====================

``hairvtk show`` (:func:`hairvtk.view.show`) opens the paper's Figure 17: a window on a
:class:`hairvtk.view.Scene`, whose controls are the paper's sliders for a grown groom and a
slider for the main parameter of each modifier for every groom. While the camera moves the
window draws each strand's centreline as a one-pixel line; when it stops, the still level of
detail. Here the same scene, off-screen: its controls, a change through
:meth:`~hairvtk.view.scene.Scene.set` (the one door every front end uses), and both meshes,
drawn by a :class:`hairvtk.view.SceneView` (the presenter: the scene itself holds no VTK).
"""

import matplotlib.pyplot as plt

from hairvtk import load_preset
from hairvtk.view import Scene, SceneView

scene = Scene(load_preset("fig13"), window_size=(480, 360))
for control in scene.controls():
    if control.group != "view" and control.main:
        print(f"{control.group:9s} {control.name:28s} {control.label!r}")

scene.set("modifier_0_tightness", 0.8)        # the window's "1. clump tightness" slider
view = SceneView.open(scene)
view.show_moving()                             # what the window draws while the camera moves
moving = view.plotter.screenshot(return_img=True)
view.refine()                                  # and when it stops
still = view.plotter.screenshot(return_img=True)
view.close()

fig, axes = plt.subplots(1, 2, figsize=(10, 3.9))
for ax, image, title in [(axes[0], moving, "while the camera moves"),
                         (axes[1], still, "when it stops (lod='auto')")]:
    ax.imshow(image)
    ax.set_title(title)
    ax.axis("off")
fig.tight_layout()
plt.show()
