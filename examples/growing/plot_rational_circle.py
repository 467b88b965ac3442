"""
The rational circle
===================

Every ring of a strand is the paper's Figure 1: a NURBS circle of degree 2 with 9 control
points, the corner points weighted :math:`\\sqrt{2}/2`. :func:`hairvtk.nurbs.circle` makes it;
its points lie exactly on the circle.
"""

import matplotlib.pyplot as plt
import numpy as np

from hairvtk.nurbs import circle

ring = circle(radius=1.0)
u = np.linspace(0.0, 1.0, 200)
points = ring.evaluate(u)
print("radius from", np.hypot(points[:, 0], points[:, 2]).min(), "to",
      np.hypot(points[:, 0], points[:, 2]).max())
print("weights", np.round(ring.weights, 4))

control = ring.control_points
fig, ax = plt.subplots(figsize=(5, 5))
ax.plot(points[:, 0], points[:, 2], color="saddlebrown", lw=2, label="the curve")
ax.plot(control[:, 0], control[:, 2], "o--", color="grey", label="9 control points")
ax.set_aspect("equal")
ax.legend(loc="center")
ax.set_title("circle(radius=1.0), in the x-z plane")
plt.show()
