"""Frames and chunks on Dask: path-traced frames on 2 workers against 1, killed worker, composite.

    python scripts/bench_farm.py [--frames 24] [--spp 16] [--size 320 240] [--rounds 1]
        [--parts composite frames killed] [--json FILE]

- **Frames.** ``--frames`` frames of a simulated Figure 13 (5,000 strands on
  the sphere, wind), path-traced by Mitsuba at ``--size`` and ``--spp``
  through :func:`hairvtk.sweep.farm.render_animation`, on a LocalCluster of 2
  single-threaded workers and of 1, in turn for ``--rounds`` rounds, in this
  script (the machine's load cancels in the ratio); the best of each. Both
  clusters are warm (a two-frame job first).
- **Killed worker.** The same frames into a fresh folder on 2 workers; once
  half the frames are written one worker process is killed (SIGKILL). Every
  frame must be there at the end, each equal to the clean run's.
- **Composite.** Figure 13 at 640 x 480 (VTK, ``--lod auto``) in 2 chunks
  composited by depth against the same groom in one chunk (the single-process
  drawing of the same path); the pixels differing by more than 2/255, with
  and without anti-aliasing, and the bytes each task receives against the
  bytes of its chunk's strands.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import tempfile
import threading
import time
from pathlib import Path

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")


def simulated(frames):
    from hairvtk import HairParams
    from hairvtk.groom.dynamics import simulate
    from hairvtk.groom.presets import load_preset

    params = load_preset("fig13")
    assert isinstance(params, HairParams)
    return simulate(params, seconds=(frames - 1) / 24.0, fps=24, wind=(300.0, 0.0, 0.0),
                    turbulence=0.5)


def frames_run(animation, job, client, folder):
    from hairvtk.sweep import farm

    start = time.perf_counter()
    report = farm.render_animation(animation, folder, job, client=client)
    return time.perf_counter() - start, report


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=24)
    parser.add_argument("--spp", type=int, default=16)
    parser.add_argument("--size", type=int, nargs=2, default=(320, 240))
    parser.add_argument("--json", default=None)
    parser.add_argument("--parts", nargs="+", default=["composite", "frames", "killed"],
                        choices=["composite", "frames", "killed"], help="what to measure")
    parser.add_argument("--rounds", type=int, default=1,
                        help="rounds of the frames (2 workers and 1 in turn; the best of each)")
    args = parser.parse_args()


    from hairvtk.sweep import farm

    out = {}
    if "composite" in args.parts:
        out["composite"] = composite_part()
    animation = simulated(args.frames)
    job = farm.make_job(animation.rest, engine="mitsuba", spp=args.spp,
                        window_size=tuple(args.size))
    work = Path(tempfile.mkdtemp(prefix="bench-farm-"))
    warm = simulated(2)
    if "frames" in args.parts or "killed" in args.parts:
        out["frames"] = frames_part(args, animation, job, warm, work)
    if "killed" in args.parts:
        out["killed"] = killed_part(args, animation, job, warm, work)
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2) + "\n")


def composite_part():
    import numpy as np

    from hairvtk.groom.presets import load_preset
    from hairvtk.sweep import local_client
    from hairvtk.sweep.composite import GroomRecipe, render_groom

    recipe = GroomRecipe(params=load_preset("fig13").to_dict())
    client = local_client(2)
    try:
        rows = {}
        for aa in (False, True):
            options = dict(client=client, window_size=(640, 480), lod="auto", anti_aliasing=aa)
            one = render_groom(recipe, n_chunks=1, **options)
            start = time.perf_counter()
            two = render_groom(recipe, n_chunks=2, **options)
            seconds = time.perf_counter() - start
            differ = np.abs(two.image.astype(int) - one.image.astype(int)).max(axis=2)
            rows["anti_aliasing" if aa else "plain"] = {
                "fraction_over_2": float((differ > 2).mean()), "max": int(differ.max()),
                "seconds_2_chunks": seconds}
            print(f"composite of 2 chunks, anti-aliasing {aa}: {(differ > 2).mean() * 100:.4f} % "
                  f"of pixels differ by more than 2/255 (max {differ.max()}) from one chunk",
                  flush=True)
        ratio = max(b / s for b, s in zip(two.task_bytes, two.chunk_strand_bytes))
        rows["task_bytes"] = two.task_bytes
        rows["chunk_strand_bytes"] = two.chunk_strand_bytes
        rows["task_to_strand_bytes"] = ratio
        rows["density_bytes_once_per_worker"] = two.shared_bytes
        print(f"bytes a task receives: {max(two.task_bytes)} against {min(two.chunk_strand_bytes)} "
              f"bytes of its chunk's strands ({ratio * 100:.3f} %, target 1 %); the density grid, "
              f"{two.shared_bytes} bytes, once per worker", flush=True)
    finally:
        client.close()
        client.cluster.close()
    return rows


def frames_part(args, animation, job, warm, work):
    from hairvtk.sweep import farm, local_client

    times = {2: [], 1: []}
    for round_ in range(args.rounds):
        for workers in (2, 1):
            client = local_client(workers)
            try:
                frames_run(warm, farm.make_job(warm.rest, engine="mitsuba", spp=1,
                                               window_size=(32, 24)), client,
                           work / f"warm{workers}-{round_}")
                seconds, report = frames_run(animation, job, client,
                                             work / f"clean{workers}-{round_}")
                assert report.rendered == animation.n_frames and not report.failed, report.failed
            finally:
                client.close()
                client.cluster.close()
            times[workers].append(seconds)
            print(f"{animation.n_frames} frames, {workers} worker(s): {seconds:.1f} s "
                  f"({seconds / animation.n_frames:.2f} s a frame), load "
                  f"{os.getloadavg()[0]:.1f}", flush=True)
    best = {k: min(v) for k, v in times.items()}
    print(f"2 workers against 1: {best[1] / best[2]:.2f}x (target 1.7x)", flush=True)
    return {"n": animation.n_frames, "spp": args.spp, "size": list(args.size),
            "seconds_2": times[2], "seconds_1": times[1], "speedup": best[1] / best[2]}


def killed_part(args, animation, job, warm, work):
    import imageio.v3 as iio
    import numpy as np

    from hairvtk.sweep import farm, local_client

    # a worker killed halfway
    client = local_client(2)
    folder = work / "killed"
    killed = {}

    def killer():
        while len(list(folder.glob("frame_*.png"))) < args.frames // 2:
            time.sleep(0.2)
        pids = client.run(os.getpid)
        address, pid = sorted(pids.items())[0]
        os.kill(pid, signal.SIGKILL)
        killed.update(address=address, pid=pid, at=len(list(folder.glob("frame_*.png"))))

    folder.mkdir()
    thread = threading.Thread(target=killer, daemon=True)
    thread.start()
    try:
        frames_run(warm, farm.make_job(warm.rest, engine="mitsuba", spp=1, window_size=(32, 24)),
                   client, work / "warm-k")
        seconds, report = frames_run(animation, job, client, folder)
    finally:
        client.close()
        client.cluster.close()
    thread.join(timeout=5)
    equal = sum(np.array_equal(iio.imread(folder / farm.FRAME_NAME.format(i)),
                               iio.imread(work / "clean2-0" / farm.FRAME_NAME.format(i)))
                for i in range(args.frames) if (folder / farm.FRAME_NAME.format(i)).is_file())
    result = {"killed_after_frames": killed.get("at"), "frames_present":
              len(list(folder.glob("frame_*.png"))), "equal_to_clean": int(equal),
              "failed": len(report.failed), "seconds": seconds}
    print(f"killed a worker after {killed.get('at')} frames: {result['frames_present']} "
          f"of {animation.n_frames} frames there, {equal} equal to the clean run's, "
          f"{len(report.failed)} failed", flush=True)
    return result


if __name__ == "__main__":
    main()
