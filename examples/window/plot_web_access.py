"""
Who may drive the web page
==========================

``hairvtk serve`` makes a random token at each start and prints it in the page's URL; every
request to the server (the page, its files, its websocket) passes one guard,
:func:`hairvtk.view.web_access.guard`, which refuses with 403 and one line a request without
this run's token (in the URL or the page's cookie), one whose ``Origin`` is not the page's own,
and, on a loopback address, one whose ``Host`` is not a loopback name. Here the same guard sits
in front of a one-line aiohttp page on a real local port, and requests are sent to it as a
browser, another web site and a DNS-rebinding page would send them.
"""

import asyncio

import matplotlib.pyplot as plt
from aiohttp import ClientSession, web

from hairvtk.view.web_access import cookie_name, guard, make_token

token = make_token()


async def ask():
    async def page(request):
        return web.Response(text="the hair page")

    app = web.Application(middlewares=[guard(token=token, host="127.0.0.1", port=0)])
    app.router.add_get("/", page)
    runner = web.AppRunner(app)
    await runner.setup()
    site = web.TCPSite(runner, "127.0.0.1", 0)
    await site.start()
    port = runner.addresses[0][1]
    url = f"http://127.0.0.1:{port}/"
    own = {"Origin": f"http://127.0.0.1:{port}"}
    asks = [("the bare address, no token", url, {}, {}),
            ("another run's token", url + "?token=" + make_token(), {}, {}),
            ("the printed URL (token)", url + "?token=" + token, {}, {}),
            ("the cookie it sets, a reload", url, {}, {cookie_name(0): token}),
            ("the token, from another site", url + "?token=" + token,
             {"Origin": "http://evil.example"}, {}),
            ("the token, a foreign Host name", url + "?token=" + token,
             {"Host": f"evil.example:{port}"}, {}),
            ("the token, the page's own Origin", url + "?token=" + token, own, {})]
    answers = []
    for label, address, headers, cookies in asks:
        async with ClientSession(cookies=cookies) as session:
            async with session.get(address, headers=headers, allow_redirects=False) as reply:
                answers.append((label, reply.status, (await reply.text()).strip()))
    await runner.cleanup()
    return answers


answers = asyncio.run(ask())
for label, status, text in answers:
    print(f"{status}  {label}: {text[:90]}")

fig, ax = plt.subplots(figsize=(8, 2.8))
ax.axis("off")
colours = {200: "tab:green", 302: "tab:blue", 403: "tab:red"}
for row, (label, status, text) in enumerate(answers):
    y = 1 - row / len(answers)
    ax.text(0.0, y, str(status), color=colours.get(status, "black"), family="monospace",
            fontsize=10, va="top", weight="bold")
    ax.text(0.07, y, label, fontsize=9, va="top")
ax.set_title("what the page's guard answers (302: the token into a cookie, out of the URL)",
             fontsize=9)
plt.show()
