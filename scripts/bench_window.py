"""The interactive window at the paper's 5,000 strands: frames per second and regrow latency.

    python scripts/bench_window.py [--seconds 3] [--json out.json] [--file FILE] [--size W H]
    python scripts/bench_window.py --write-file hair.hair [--strands 10000] [--points 16]
    python scripts/bench_window.py --file FILE --against-samples-along 20

With ``--file``, the window is opened on that hair file instead (``interactive(path)``:
the same scene, moving mesh and refinement), and the releases are of its modifier
sliders (cut, clump). ``--write-file`` writes such a file (grown on the sphere, the
strands' ring centres as their points) and exits.

Drives the real window (``hairvtk.view.interactive``, Figure 13, 1280 x 900,
``lod="auto"``) under X (Xvfb: started with ``xvfb-run`` when DISPLAY is
unset). Camera orbits are real mouse drags sent by ``xdotool`` from a
separate process while the window runs its own event loop (a thread in this
process would be starved while VTK renders); the frames are the render
window's ``EndEvent``s between the interactor style's
``StartInteractionEvent`` and ``EndInteractionEvent``, and the full look's
return is the time from that end to the last frame after it (the refinement). Still frames are the
same scene rendered with the camera at rest. Slider changes go through the
widgets' callbacks (``SetValue`` + ``EndInteractionEvent``), and the latency is
the time from the release to the end of the first frame that shows the new
hair, then to the frame at the window's full level of detail.

Baseline, in the same process: the same window with
``window.coarse_while_moving = False`` (the window before issue 14: the
still mesh drawn while moving, the regrow built in full before its frame).
With ``--against-samples-along N`` (and ``--file``), the baseline is instead
the same window on the file read at ``N`` samples along (``load(FILE,
samples_along=N)``: with 20, every file before issue 30, which draws a file
at its own detail).
Software rendering here shares two cores with whatever else runs: the load
average is printed with the numbers.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SIZE = (1280, 900)
#: Slider releases measured: (slider, value), in turn.
CHANGES = [("strands_per_cluster", 45), ("length_range", 30.0), ("rest_angle_range", 60.0),
           ("strands_per_cluster", 50), ("length_range", 40.0), ("rest_angle_range", 40.0)]
#: Slider releases measured on a file: (slider title, value), in turn.
FILE_CHANGES = [("3. cut fraction", 0.8), ("1. clump tightness", 0.5), ("3. cut fraction", 0.6),
                ("1. clump tightness", 0.2), ("3. cut fraction", 0.9), ("1. clump tightness", 0.0)]


def _pump(pl, until, seconds):
    """Run the window's event loop (timers included) until ``until()`` or ``seconds``."""
    deadline = time.monotonic() + seconds
    while not until() and time.monotonic() < deadline:
        pl.iren.interactor.ProcessEvents()
        time.sleep(0.002)


def _window_id(render_window):
    """The X window's id, from VTK (``'_0000000000400002_p_void'`` is window 0x400002)."""
    pointer = render_window.GetGenericWindowId()
    return str(int(pointer.strip("_").split("_")[0], 16))


def _drag_command(window_id, seconds, *, step_ms=15):
    """One xdotool invocation: press in the view, move right for ``seconds``, release."""
    x, y = int(SIZE[0] * 0.65), int(SIZE[1] * 0.5)
    command = ["xdotool", "sleep", "0.3", "mousemove", "--window", window_id, str(x), str(y),
               "mousedown", "1"]
    for _ in range(int(seconds * 1000 / step_ms)):
        command += ["sleep", f"{step_ms / 1000:.3f}", "mousemove_relative", "--", "3", "0"]
    return command + ["mouseup", "1", "sleep", "0.6"]


def orbit(window, seconds):
    """Drag the camera with xdotool; frames per second while moving, and the release."""
    state, pl = window, window.pl
    events = []
    iren = pl.iren.interactor
    style = iren.GetInteractorStyle()
    cpu = {}

    def mark(kind):
        def observer(*_):
            events.append((kind, time.perf_counter()))
            cpu.setdefault(kind, time.process_time())  # this process: VTK and llvmpipe's threads
        return observer

    tags = [style.AddObserver("StartInteractionEvent", mark("start"), 10.0),
            style.AddObserver("EndInteractionEvent", mark("end"), 10.0),
            pl.render_window.AddObserver(
                "EndEvent", lambda *_: events.append(("frame", time.perf_counter())))]
    before = pl.camera.GetPosition()
    drag = subprocess.Popen(_drag_command(_window_id(pl.render_window), seconds))
    try:
        deadline = time.monotonic() + seconds + 20
        while drag.poll() is None and time.monotonic() < deadline:
            iren.ProcessEvents()
            time.sleep(0.001)
        _pump(pl, lambda: not state.refining, 10)
    finally:
        if drag.poll() is None:
            drag.kill()
        drag.wait(5)
        for tag in tags[:2]:
            style.RemoveObserver(tag)
        pl.render_window.RemoveObserver(tags[2])
    starts = [t for kind, t in events if kind == "start"]
    ends = [t for kind, t in events if kind == "end"]
    if not starts or not ends or pl.camera.GetPosition() == before:
        raise RuntimeError("the drag did not reach the window (no interaction events)")
    start, end = starts[0], ends[-1]
    frames = [t for kind, t in events if kind == "frame" and start < t <= end]
    after = [t for kind, t in events if kind == "frame" and t > end]
    return {"moving_fps": len(frames) / (end - start), "moving_frames": len(frames),
            "moving_cpu_per_frame_s": (cpu["end"] - cpu["start"]) / max(1, len(frames)),
            "moving_seconds": end - start,
            "release_to_still_s": (after[-1] - end) if after else None}


def still_fps(window, n=5):
    """The scene at rest, rendered ``n`` times (the camera nudged by 0.2 degrees)."""
    pl = window.pl
    times, cpu = [], []
    for _ in range(n):
        pl.camera.Azimuth(0.2)
        t0, c0 = time.perf_counter(), time.process_time()
        pl.render_window.Render()
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return 1.0 / sorted(times)[n // 2], sorted(cpu)[n // 2]


def regrow_latency(window):
    """Release each slider of :data:`CHANGES` (a file: :data:`FILE_CHANGES`); seconds to the
    first new frame and to full detail."""
    state, pl = window, window.pl
    titles = [w.GetRepresentation().GetTitleText() for w in state.slider_widgets]
    changes = CHANGES if state.scene.params is not None else FILE_CHANGES
    frames = []
    tag = pl.render_window.AddObserver("EndEvent", lambda *_: frames.append(time.perf_counter()))
    shown, detailed = [], []
    try:
        for name, value in changes:
            widget = state.slider_widgets[titles.index(name)]
            _pump(pl, lambda: not state.refining, 10)
            frames.clear()
            before = state.view.groom
            t0 = time.perf_counter()
            widget.GetRepresentation().SetValue(value)
            widget.InvokeEvent("EndInteractionEvent")
            if not frames:  # the window renders once the callback returns
                pl.render()
            if state.view.groom is before:
                raise RuntimeError(f"the {name} slider did not change the groom")
            shown.append(frames[0] - t0)
            _pump(pl, lambda: not state.refining, 10)
            detailed.append(frames[-1] - t0)
    finally:
        pl.render_window.RemoveObserver(tag)
    return {"shown_s": sorted(shown)[len(shown) // 2], "shown_max_s": max(shown),
            "detail_s": sorted(detailed)[len(detailed) // 2], "runs": len(shown)}


def where_the_time_goes(window):
    """One regrow of Figure 13 split: grow (no tessellation), the moving mesh, the auto mesh."""
    from hairvtk.groom import grow
    from hairvtk.mesh.camera import as_view
    from hairvtk.mesh.lod import level_of_detail

    params = window.scene.params
    t0 = time.perf_counter()
    groom = grow(params, tessellate=False) if params is not None else window.scene.loaded
    t1 = time.perf_counter()
    level_of_detail(groom, "moving", SIZE, None)
    t2 = time.perf_counter()
    level_of_detail(groom, "auto", SIZE, as_view(window.pl.camera))
    t3 = time.perf_counter()
    groom.surface
    t4 = time.perf_counter()
    return {"grow_s": t1 - t0, "moving_mesh_s": t2 - t1, "auto_mesh_s": t3 - t2,
            "full_tessellation_s": t4 - t3}


def write_file(path, n_strands, n_points):
    """A hair file of ``n_strands`` strands of ``n_points`` points (grown on the sphere)."""
    from hairvtk.groom import grow
    from hairvtk.groom.presets import load_preset
    from hairvtk.io import export

    clusters = max(1, int(round(n_strands ** 0.5)))
    params = load_preset("fig13", clusters=clusters, strands_per_cluster=n_strands // clusters,
                         parts=n_points - 1, samples_along=n_points)
    export(grow(params, tessellate=False), path)
    return path


def measure(seconds, file=None, against_along=None):
    from hairvtk import load
    from hairvtk.groom.presets import load_preset
    from hairvtk.view import interactive
    from hairvtk.view.scene import as_source

    source = load_preset("fig13") if file is None else file
    n_strands = source.n_strands if file is None else as_source(file)[1].n_strands
    results = {"n_strands": n_strands, "window_size": list(SIZE), "lod": "auto",
               "file": None if file is None else str(file),
               "load_average_before": os.getloadavg()[0]}
    if against_along is not None:
        results["against_samples_along"] = against_along
        results["samples_along"] = load(file).samples_along
        sources = {"baseline": load(file, samples_along=against_along), "window": source}
    else:
        sources = {"baseline": source, "window": source}
    for mode, coarse in (("baseline", against_along is not None), ("window", True)):
        with tempfile.TemporaryDirectory() as folder:
            window = interactive(sources[mode], window_size=SIZE, lod="auto",
                                 screenshot_path=Path(folder) / "w.png")
            try:
                window.coarse_while_moving = coarse
                window.show(title=f"hairvtk-bench-{mode}", interactive=False, auto_close=False)
                row = orbit(window, seconds)
                row["still_fps"], row["still_cpu_per_frame_s"] = still_fps(window)
                row.update(regrow_latency(window))
                if coarse:
                    row["split"] = where_the_time_goes(window)
                results[mode] = row
            finally:
                window.close()
        print(f"  {mode}: {row['moving_fps']:.1f} frames/s moving ({row['moving_frames']} in "
              f"{row['moving_seconds']:.1f} s), {row['still_fps']:.1f} still, full look "
              f"{_seconds(row['release_to_still_s'])} after the mouse stops; regrow shown in "
              f"{row['shown_s']:.2f} s (worst {row['shown_max_s']:.2f}), full detail "
              f"{row['detail_s']:.2f} s", flush=True)
    base, new = results["baseline"], results["window"]
    results["moving_speedup"] = new["moving_fps"] / base["moving_fps"]
    results["regrow_speedup"] = base["shown_s"] / new["shown_s"]
    results["load_average_after"] = os.getloadavg()[0]
    return results


def _seconds(value) -> str:
    return "-" if value is None else f"{value:.2f} s"


def markdown_along(r) -> list:
    """The table of ``--against-samples-along``: the file at its own detail against N along."""
    base, new = r["baseline"], r["window"]
    rows = [(f"{r['samples_along']} along (its own detail)", new),
            (f"{r['against_samples_along']} along (`load(FILE, samples_along="
             f"{r['against_samples_along']})`)", base)]
    lines = [f"The file {Path(r['file']).name} ({r['n_strands']:,} strands) in the real window, "
             f"{r['window_size'][0]} x {r['window_size'][1]} under Xvfb, `lod=\"auto\"`, at its "
             f"own detail and at {r['against_samples_along']} samples along, one after the other "
             f"in one process. Load average {r['load_average_before']:.1f} before, "
             f"{r['load_average_after']:.1f} after (2 cores, shared).",
             "",
             "| samples along | frames/s moving | CPU s per moving frame | frames/s still | CPU s "
             "per still frame | full look after the mouse stops | a release shown after | its "
             "full detail after |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for name, row in rows:
        lines.append(f"| {name} | {row['moving_fps']:.1f} | {row['moving_cpu_per_frame_s']:.3f} | "
                     f"{row['still_fps']:.1f} | {row['still_cpu_per_frame_s']:.3f} | "
                     f"{_seconds(row['release_to_still_s'])} | {row['shown_s']:.2f} s | "
                     f"{row['detail_s']:.2f} s |")
    lines.append(f"| **own / {r['against_samples_along']}** | "
                 f"**{new['moving_fps'] / base['moving_fps']:.2f}x** | | "
                 f"**{new['still_fps'] / base['still_fps']:.2f}x** | | "
                 f"{_ratio(new['release_to_still_s'], base['release_to_still_s'])} | "
                 f"{new['shown_s'] / base['shown_s']:.2f}x | "
                 f"{new['detail_s'] / base['detail_s']:.2f}x |")
    split = new["split"]
    lines += ["", f"At its own detail, a release's split: the moving mesh "
                  f"{split['moving_mesh_s']:.3f} s, the `auto` mesh {split['auto_mesh_s']:.3f} s."]
    return lines


def _ratio(a, b) -> str:
    return "-" if a is None or b is None else f"{a / b:.2f}x"


def markdown(r) -> list:
    if "against_samples_along" in r:
        return markdown_along(r)
    base, new, split = r["baseline"], r["window"], r["window"]["split"]
    what = (f"Figure 13 ({r['n_strands']:,} strands)" if not r.get("file") else
            f"The file {Path(r['file']).name} ({r['n_strands']:,} strands; releases of its "
            f"modifier sliders, not regrows)")
    lines = [f"{what} in the real window, {r['window_size'][0]} x "
             f"{r['window_size'][1]} under Xvfb (llvmpipe), `lod=\"auto\"` when still; camera "
             f"dragged with xdotool, sliders released through their callbacks. Load average "
             f"{r['load_average_before']:.1f} before, {r['load_average_after']:.1f} after "
             f"(2 cores, shared).",
             "",
             "| window | frames/s moving | CPU s per moving frame | frames/s still | CPU s per "
             "still frame | full look after the mouse stops | new hair shown after a release | "
             "full detail after a release |",
             "|---|---|---|---|---|---|---|---|",
             f"| before (still mesh while moving, regrow built in full) "
             f"| {base['moving_fps']:.1f} | "
             f"{base['moving_cpu_per_frame_s']:.3f} | {base['still_fps']:.1f} | "
             f"{base['still_cpu_per_frame_s']:.3f} | {_seconds(base['release_to_still_s'])} | "
             f"{base['shown_s']:.2f} s | "
             f"{base['detail_s']:.2f} s |",
             f"| now (centrelines while moving and until the full mesh is ready) | "
             f"{new['moving_fps']:.1f} | {new['moving_cpu_per_frame_s']:.3f} | "
             f"{new['still_fps']:.1f} | {new['still_cpu_per_frame_s']:.3f} | "
             f"{_seconds(new['release_to_still_s'])} | {new['shown_s']:.2f} s "
             f"(worst {new['shown_max_s']:.2f} s) | {new['detail_s']:.2f} s |",
             f"| **ratio** | **{r['moving_speedup']:.1f}x** | | | | "
             f"| **{r['regrow_speedup']:.1f}x** | |",
             "",
             "CPU seconds are this process's (VTK and llvmpipe's threads, not Xvfb's copy of "
             "the image), which do not grow with the other work on the machine: on two idle "
             "cores a moving frame needs about that long or less, "
             f"{1 / new['moving_cpu_per_frame_s']:.0f} frames/s or more.",
             "",
             f"Where a regrow's time goes: grow without tessellation {split['grow_s']:.3f} s "
             f"(a file: nothing, it is read once), "
             f"the moving mesh {split['moving_mesh_s']:.3f} s, the `auto` mesh "
             f"{split['auto_mesh_s']:.3f} s (the full tessellation would be "
             f"{split['full_tessellation_s']:.3f} s); the rest is rendering."]
    return lines


def main(argv=None):
    global SIZE
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="length of each drag")
    parser.add_argument("--json", default=None, help="also write the results there")
    parser.add_argument("--file", default=None, help="open the window on this hair file")
    parser.add_argument("--write-file", default=None, metavar="FILE",
                        help="write a hair file of --strands strands of --points points and exit")
    parser.add_argument("--strands", type=int, default=10000)
    parser.add_argument("--points", type=int, default=16)
    parser.add_argument("--size", type=int, nargs=2, default=list(SIZE), metavar=("W", "H"),
                        help="window size in pixels (default: %(default)s)")
    parser.add_argument("--against-samples-along", type=int, default=None, metavar="N",
                        help="with --file: the baseline is the file read at N samples along")
    args = parser.parse_args(argv)
    if args.against_samples_along is not None and not args.file:
        parser.error("--against-samples-along needs --file")
    SIZE = tuple(args.size)
    if args.write_file:
        print(write_file(args.write_file, args.strands, args.points))
        return None
    if not os.environ.get("DISPLAY"):
        if not shutil.which("xvfb-run"):
            raise SystemExit("bench_window: no DISPLAY and no xvfb-run (Debian package 'xvfb')")
        with tempfile.TemporaryDirectory() as folder:
            out = Path(folder) / "window.json"
            subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", sys.executable,
                            __file__, "--seconds", str(args.seconds), "--json", str(out),
                            "--size", *map(str, SIZE)]
                           + (["--file", args.file] if args.file else [])
                           + (["--against-samples-along", str(args.against_samples_along)]
                              if args.against_samples_along is not None else []),
                           check=True, timeout=600)
            results = json.loads(out.read_text())  # the child printed the table
        if args.json:
            Path(args.json).write_text(json.dumps(results, indent=2))
        return results
    else:
        if not shutil.which("xdotool"):
            raise SystemExit("bench_window: xdotool is missing (Debian package 'xdotool')")
        results = measure(args.seconds, args.file, args.against_samples_along)
        results["markdown"] = markdown(results)
        if args.json:
            Path(args.json).write_text(json.dumps(results, indent=2))
    print("\n".join(results["markdown"]))
    return results


if __name__ == "__main__":
    main()
