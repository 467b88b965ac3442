"""The web page's view and its picture stream: each picture drawn, made a JPEG and sent at once.

Both pages, the groom's (:mod:`hairvtk.view.web`) and the moving hair's
(:mod:`hairvtk.view.web_player`), show their hair through :func:`remote_view`: trame-vtk's
remote view of the server's render window, with ``orbit.js`` (next to this module) taking
the drags to the render window's interactor. While the camera moves the page gets pictures
at :data:`MOVING_RATIO` of the view's size and :data:`MOVING_QUALITY`, and full size at
:data:`STILL_QUALITY` when the mouse is released. :class:`_Pictures` draws each picture,
makes it a JPEG (:func:`jpeg`) and sends it in one step (trame-vtk's own delivery sent the
picture drawn before).
"""

from __future__ import annotations

import asyncio
import contextlib
import io
import time
from pathlib import Path

#: Longest wait, in seconds, for a change's first picture to be written out before the
#: still level of detail is made (:meth:`_Pictures.after_sent`).
SEND_WAIT = 0.5
#: The view's JPEG quality while the camera turns, and still.
MOVING_QUALITY, STILL_QUALITY = 70, 95
#: The picture's scale while the camera turns (the still picture is full size). Every pixel
#: costs here: the render, its read-back, the JPEG and the browser's decoding of it
#: (``scripts/bench_web.py`` measures pictures a second at each scale).
MOVING_RATIO = 0.5


def remote_view(server, render_window, window_size):
    """The page's view: trame-vtk's remote view of ``render_window``, drags through orbit.js.

    Made inside the page's layout (as ``#hair-view``, ``window_size`` pixels), with
    ``orbit.js``'s element (``#hair-orbit``) over it (and ``page.css``: no transitions or
    animations), and its picture stream, a
    :class:`_Pictures` configured on trame-vtk's image delivery. Both pages, the groom's
    and the moving hair's, show their hair through this.

    Parameters
    ----------
    server : trame server
    render_window : vtkRenderWindow
    window_size : (int, int)

    Returns
    -------
    _Pictures
        The view's picture stream (:meth:`_Pictures.send` sends the view's picture).
    """
    from trame.widgets import html
    from trame.widgets import vtk as vtk_widgets

    server.enable_module({"serve": {"hairvtk": str(Path(__file__).parent)},
                          "scripts": ["hairvtk/orbit.js"], "styles": ["hairvtk/page.css"]})
    with html.Div(style=f"width: {window_size[0]}px; height: {window_size[1]}px; "
                        "position: relative;", id="hair-view"):
        vtk_widgets.VtkRemoteView(render_window, ref="hair_view", interactive_ratio=MOVING_RATIO,
                                  interactive_quality=MOVING_QUALITY,
                                  still_quality=STILL_QUALITY)
        # drags go to the server's interactor through orbit.js, not vtk.js's throttle
        html.Div(id="hair-orbit", data_view_key="hair_viewId",
                 data_moving_quality=MOVING_QUALITY, data_still_quality=STILL_QUALITY,
                 data_moving_ratio=MOVING_RATIO,
                 __properties=[("data_view_key", "data-view-key"),
                               ("data_moving_quality", "data-moving-quality"),
                               ("data_still_quality", "data-still-quality"),
                               ("data_moving_ratio", "data-moving-ratio")],
                 style="position: absolute; inset: 0; z-index: 1; touch-action: none;")
    pictures = _Pictures(render_window)
    # after the remote view's own (trame-vtk registers its image delivery with the view)
    server.add_protocol_to_configure(pictures.configure)
    return pictures


def _no_animation(*_):
    """trame-vtk's animation loop, not started: each drag call pushes its own picture."""


class _Pictures:
    """The page's picture stream: trame-vtk's image delivery, each picture drawn and sent at once.

    trame-vtk draws through VTK's ``vtkWebApplication``, whose encoder thread
    (VTK's libjpeg: 9 ms for an 800 x 600 picture at quality 95) answers each
    draw with the last picture it had finished, the one before, and the new one
    only when asked again. Here trame-vtk's ``still_render`` is
    :meth:`_still_render`: the view is drawn, read back and made a JPEG by
    Pillow (libjpeg-turbo, 1.5 ms) in the same call, and sent with the answer.
    Each ask is drawn on the event loop's next turn, after the call that made
    it has been answered; asks made before then make one picture. While the
    camera turns each of ``orbit.js``'s calls pushes its picture (trame-vtk's own
    animation loop is not started).

    Parameters
    ----------
    render_window : vtkRenderWindow
        The view's, drawn off-screen.
    """

    def __init__(self, render_window):
        self.render_window = render_window
        self.link = self.monitor = self._render = None
        self._waiting = {}  # views to render on the loop's next turn, with push_render's options

    def configure(self, protocol):
        """Take over trame-vtk's image delivery of ``protocol`` (at the server's configure step).

        Parameters
        ----------
        protocol : wslink protocol
            The server's root protocol, holding trame-vtk's link protocols.
        """
        # wslink's count of messages being handled or written out (the pictures among them)
        self.monitor = getattr(protocol, "network_monitor", None)
        for link in protocol.linkProtocols:
            if hasattr(link, "tracking_views") and hasattr(link, "still_render"):
                # While the mouse is down trame-vtk would send pictures from a loop of its
                # own (at most 30 a second, each leaving 5 ms to spare). orbit.js's calls
                # each end in a push (the mouse handler's UpdateEvent), one call in flight,
                # which keeps up with the server (``scripts/bench_web.py``).
                link.start_view_animation = _no_animation
                # Each picture is rendered after the call that asked for it has been answered:
                # orbit.js sends its next move while the server draws (54.6 -> 58.0 pictures a
                # second in bench_web's pairs), and asks made before it is drawn make one picture.
                self._render, link.push_render = link.push_render, self._render_soon
                link.still_render = self._still_render
                link.decode = False  # the reply holds the JPEG's bytes, not base64
                self.link = link

    def _render_soon(self, view, ignore_animation=False, stale_count=0):
        """trame-vtk's ``push_render``, on the event loop's next turn."""
        if view not in self._waiting:
            asyncio.get_event_loop().call_soon(self._render_waiting, view)
        self._waiting[view] = (ignore_animation, stale_count)

    def _render_waiting(self, view):
        ignore_animation, stale_count = self._waiting.pop(view)
        self._render(view, ignore_animation, stale_count)

    def _still_render(self, options: dict) -> dict:
        """trame-vtk's ``still_render``: the view drawn now (never stale), JPEG per ``options``."""
        began = time.perf_counter()
        window = self.link.get_view(options["view"])
        if not window:  # the view is gone: nothing to send
            return {"stale": False, "image": None}
        size = [int(n) for n in options.get("size") or window.GetSize()[:2]]
        if size != list(window.GetSize()[:2]) and min(size) > 10:
            window.SetSize(size)
        window.Render()
        image = jpeg(window, int(options.get("quality", STILL_QUALITY)))
        return {"stale": False, "image": image, "mtime": window.GetMTime(),
                "size": list(window.GetSize()[:2]), "memsize": len(image), "format": "jpeg",
                "global_id": str(self.link.get_global_id(window)),
                "localTime": options.get("localTime", 0),
                "workTime": round((time.perf_counter() - began) * 1000)}

    def _tracked(self):
        """trame-vtk's id of the view, once a page follows it (else None)."""
        link = self.link
        view = str(link.get_global_id(self.render_window)) if link is not None else None
        return view if view in getattr(link, "tracking_views", ()) else None

    def send(self):
        """Draw the view and send its picture now (once a page follows it)."""
        view = self._tracked()
        if view is not None:
            self._render(view)

    def moving(self, moving: bool):
        """Set the size and quality of the next pictures, moving or (``False``) still.

        Moving: :data:`MOVING_RATIO` and :data:`MOVING_QUALITY`, as while the camera turns;
        still: full size at :data:`STILL_QUALITY`.

        Parameters
        ----------
        moving : bool
        """
        view = self._tracked()
        if view is not None:
            quality, ratio = (MOVING_QUALITY, MOVING_RATIO) if moving else (STILL_QUALITY, 1)
            self.link.set_view_quality(view, quality, ratio)

    def after_sent(self, then):
        """Call ``then`` on the event loop once the pictures asked for have been written out.

        The still level of detail holds the event loop, and a picture still
        queued would wait for it. wslink counts what it has in hand; ``then``
        runs when that count is back to zero, or after :data:`SEND_WAIT` seconds.

        Parameters
        ----------
        then : callable
            Called with no arguments.
        """
        async def wait():  # numpydoc ignore=GL08
            if self.monitor is not None:
                with contextlib.suppress(asyncio.TimeoutError):
                    await asyncio.wait_for(self.monitor.completion(), SEND_WAIT)
            then()

        # (a picture :meth:`send` drew is handed to wslink already; one asked for through
        # push_render is drawn first: its turn was taken before this task's first step)
        asyncio.ensure_future(wait())


def jpeg(render_window, quality: int) -> bytes:
    """What ``render_window`` last drew, as JPEG bytes of ``quality`` (1-100).

    Read back without drawing again (``vtkWindowToImageFilter``) and encoded
    by Pillow, whose libjpeg-turbo takes 1.5 ms for 800 x 600 at quality 95
    where VTK's own JPEG writer takes 9 ms. VTK's rows run bottom to top, and
    Pillow reads them so (a negative stride), with no copy made for it.

    Parameters
    ----------
    render_window : vtkRenderWindow
        Drawn already (nothing is drawn here).
    quality : int
        Pillow's JPEG quality.

    Returns
    -------
    bytes
        The JPEG file's bytes, the window's size.
    """
    from PIL import Image

    from ..mesh._vtk import vtk_to_numpy, vtkWindowToImageFilter

    grab = vtkWindowToImageFilter()
    grab.SetInput(render_window)
    grab.ShouldRerenderOff()
    grab.ReadFrontBufferOff()
    grab.SetInputBufferTypeToRGB()
    grab.Update()
    picture = grab.GetOutput()
    width, height = picture.GetDimensions()[:2]
    pixels = vtk_to_numpy(picture.GetPointData().GetScalars())
    out = io.BytesIO()
    Image.frombuffer("RGB", (width, height), pixels, "raw", "RGB", 0, -1).save(
        out, "JPEG", quality=quality)
    return out.getvalue()
