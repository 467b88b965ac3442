"""
What the web page shows
=======================

``hairvtk serve`` (``pip install hairvtk[web]``) serves the window's controls as a web page,
rendered on the server off-screen. Its state is a :class:`hairvtk.view.web.HairApp` around
the same :class:`~hairvtk.view.Scene`; every value the page sends is checked as the command
line checks it, and a bad one is one line in the page, the hair left as it was.
"""

import matplotlib.pyplot as plt

from hairvtk import load_preset
from hairvtk.view.web import HairApp

app = HairApp(load_preset("fig12"), window_size=(640, 480))
print(app.apply("parts", "2.5"), repr(app.message))   # refused, as --parts 2.5 is
print(app.apply("parts", "4"), repr(app.message))     # regrown
app.finish()                                          # the still level of detail
image = app.image()
app.close()

fig, ax = plt.subplots(figsize=(8, 6))
ax.imshow(image)
ax.set_title("the page's picture after parts = 4")
ax.axis("off")
plt.show()
