"""Who may drive a page of ``hairvtk serve``: its token, and the Origin and Host checks.

Jupyter's model. :func:`hairvtk.view.web.run` makes a random token
(:func:`make_token`) when it starts and prints it in the page's URL
(``http://127.0.0.1:8080/?token=...``). Every request to the server (the page,
its files, the websocket) goes through :func:`guard`, an aiohttp middleware on
the application wslink serves with, which refuses with 403 and one line:

- a request whose ``Origin`` header is not the server's own (``http://`` and the
  ``Host`` the request was sent to): a page of another site, or of another port
  of this machine, cannot open the websocket (cross-site websocket hijacking),
  even where the browser sends the page's cookie along. Requests without an
  ``Origin`` (a typed address, a client that is not a browser) pass this check;
- on a server bound to a loopback address, a request whose ``Host`` is not a
  loopback name (``localhost``, ``127.x.x.x``, ``::1``): a foreign name made to
  resolve to 127.0.0.1 (DNS rebinding) would otherwise pass the Origin check;
- a request without the token: neither in the URL (``?token=``) nor in the
  page's cookie, or with a token that is not this run's.

The right token in the URL of a page (not a websocket) is answered with a
redirect to the same address without it, which sets the cookie
(``hairvtk-token-PORT``: HttpOnly, SameSite=Strict, for the browser's session),
so the token leaves the address bar and a reload, or the bare address, opens
the page. ``--no-token`` serves without a token, on a loopback address only
(:func:`check_token`); the Origin and Host checks stay.
"""

from __future__ import annotations

import hmac
import ipaddress
import secrets
from urllib.parse import urlsplit

#: The URL's query parameter that carries the token.
PARAMETER = "token"


def make_token() -> str:
    """A new random token: 48 hex digits (192 bits, from :mod:`secrets`).

    Returns
    -------
    str
    """
    return secrets.token_hex(24)


def cookie_name(port: int) -> str:
    """The name of the cookie holding the token of the server on ``port``.

    Cookies do not tell ports apart: two servers of one machine each keep their own.

    Parameters
    ----------
    port : int

    Returns
    -------
    str
        ``"hairvtk-token-PORT"``.
    """
    return f"hairvtk-token-{port}"


def is_loopback(host) -> bool:
    """Whether ``host`` is this machine's loopback: ``localhost``, 127.0.0.0/8 or ``::1``.

    Parameters
    ----------
    host : str
        An address or a name, IPv6 with or without brackets (anything else: False).

    Returns
    -------
    bool

    Examples
    --------
    >>> [is_loopback(h) for h in ("127.0.0.1", "[::1]", "localhost", "0.0.0.0", "evil.example")]
    [True, True, True, False, False]
    """
    if not isinstance(host, str):
        return False
    name = host.strip("[]").lower()
    if name == "localhost":
        return True
    try:
        return ipaddress.ip_address(name).is_loopback
    except ValueError:
        return False


def check_token(host: str, token: bool) -> None:
    """Raise ``ValueError`` for ``token=False`` (``--no-token``) off a loopback ``host``.

    Parameters
    ----------
    host : str
        The address the server binds to.
    token : bool
        Whether the server asks for a token.

    Raises
    ------
    ValueError
        Naming ``--host`` and its value, for no token on an address that is not a loopback one.
    """
    if not token and not is_loopback(host):
        raise ValueError(f"--no-token needs a loopback --host (127.0.0.1, ::1 or localhost), "
                         f"got {host!r}")


def guard(*, token: str | None, host: str, port: int):
    """The aiohttp middleware that lets only the page's own, tokened requests through.

    Parameters
    ----------
    token : str or None
        This run's token (:func:`make_token`); ``None`` asks for none (``--no-token``).
    host : str
        The address the server is bound to (a loopback one turns the Host check on).
    port : int
        The port it listens on (the cookie's name).

    Returns
    -------
    callable
        An ``aiohttp.web.middleware``, for the application's ``middlewares``.
    """
    from aiohttp import web

    cookie = cookie_name(port)
    loopback = is_loopback(host)
    expected = None if token is None else token.encode()

    def refuse(reason: str):  # numpydoc ignore=GL08
        return web.Response(status=403, text=f"hairvtk serve: refused: {reason}\n")

    def matches(given) -> bool:  # numpydoc ignore=GL08
        return hmac.compare_digest(given.encode("utf-8", "replace"), expected)

    @web.middleware
    async def middleware(request, handler):  # numpydoc ignore=GL08
        sent_to = request.headers.get("Host", "")
        if loopback and not _loopback_host(sent_to):
            return refuse(f"Host {sent_to!r} is not a loopback name of this machine (the "
                          f"server listens on {host}; open the URL hairvtk serve printed)")
        own = f"{request.scheme}://{sent_to}".lower()
        origin = request.headers.get("Origin")
        if origin is not None and origin.lower() != own:
            return refuse(f"Origin {origin!r} is not this server's ({own}): a page of another "
                          f"origin cannot use it")
        if expected is None:
            return await handler(request)
        given = request.query.get(PARAMETER)
        if given is not None:
            if not matches(given):
                return refuse("the token in the URL is not this server's (it changes at each "
                              "start): open the URL hairvtk serve printed")
            if request.headers.get("Upgrade", "").lower() == "websocket":
                return await handler(request)
            # the page: the token into the cookie, out of the address bar
            moved = web.Response(status=302, headers={
                "Location": str(request.rel_url.without_query_params(PARAMETER))})
            moved.set_cookie(cookie, token, httponly=True, samesite="Strict", path="/")
            return moved
        kept = request.cookies.get(cookie)
        if kept is None:
            return refuse("this page needs its token: open the URL hairvtk serve printed "
                          "(it ends in ?token=...)")
        if not matches(kept):
            return refuse("the token in this browser's cookie is not this server's (it changes "
                          "at each start): open the URL hairvtk serve printed")
        return await handler(request)

    return middleware


def _loopback_host(header: str) -> bool:
    """Whether a ``Host`` header (``name[:port]``, ``[v6]:port``) names the loopback."""
    try:
        return is_loopback(urlsplit(f"//{header}").hostname)
    except ValueError:  # not a host and port
        return False
