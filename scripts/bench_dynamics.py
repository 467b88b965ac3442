"""Hair that moves: hairvtk.groom.dynamics against PyElastica (Cosserat rods) on the same strands.

    python scripts/bench_dynamics.py [--rods 100] [--elastica-seconds 0.05] [--no-window]

1. A cantilever: a straight horizontal strand of 20 points, root clamped, under
   gravity: tip droop of hairvtk and of PyElastica against Euler-Bernoulli.
2. Speed on the same strands: ``--rods`` straight strands of 20 points
   (length 1 m, EI/mu = 25 m^4/s^2, gravity 9.81): wall time per simulated
   second, hairvtk (its default substeps, 120 a second) against PyElastica
   (position Verlet at the step its stability needs, run in this process
   after its numba compilation), and the ratio.
3. 1,000 guides of 20 points grown on a sphere (curved, colliding with it,
   wind with turbulence): wall time per frame at 30 frames/s with the
   default substeps, against real time (33.3 ms a frame).
4. The window: Figure 13's 5,000 strands as children of 100 simulated guides
   (interpolate), played live in the real window under Xvfb (the player's timer loop: the
   simulation, the children, the polyline update and VTK's render): frames
   drawn per second, and the split of a frame.

BLAS is pinned to one thread (our solver uses none; PyElastica's numba kernels do not either).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

RIGIDITY, LENGTH, GRAVITY, POINTS = 25.0, 1.0, 9.81, 20
DENSITY, RADIUS = 1000.0, 0.05  # PyElastica's rod: EI / mu = E r^2 / (4 rho) = RIGIDITY
YOUNG = 4 * DENSITY * RIGIDITY / RADIUS**2


def straight(n):
    rest = np.zeros((n, POINTS, 3))
    rest[:, :, 0] = np.linspace(0.0, LENGTH, POINTS)
    rest[:, :, 2] = np.arange(n)[:, None] * 0.2
    return rest


def ours(n, seconds, *, damping=0.0, fps=30.0):
    from hairvtk.groom.dynamics import Chains
    from hairvtk.groom.dynamics.animation import auto_substeps

    chains = Chains(straight(n), np.full(n, RIGIDITY))
    substeps = auto_substeps(fps)
    h = 1.0 / (fps * substeps)
    gravity = np.array([0.0, -GRAVITY, 0.0]).reshape(3, 1, 1)
    steps = int(round(seconds * fps)) * substeps
    start = time.perf_counter()
    for _ in range(steps):
        chains.step(h, gravity, damping=damping)
    wall = time.perf_counter() - start
    return chains, wall / seconds, substeps


def elastica_system(n, dt, damping):
    import elastica as ea

    class Rods(ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Damping):
        pass

    system = Rods()
    rods = []
    for i in range(n):  # setting up the peer's rods (not timed)
        rod = ea.CosseratRod.straight_rod(
            POINTS - 1, np.array([0.0, 0.0, 0.2 * i]), np.array([1.0, 0.0, 0.0]),
            np.array([0.0, 1.0, 0.0]), LENGTH, RADIUS, DENSITY, youngs_modulus=YOUNG,
            shear_modulus=YOUNG / 3.0)
        system.append(rod)
        system.constrain(rod).using(ea.OneEndFixedBC, constrained_position_idx=(0,),
                                    constrained_director_idx=(0,))
        system.add_forcing_to(rod).using(ea.GravityForces,
                                         acc_gravity=np.array([0.0, -GRAVITY, 0.0]))
        if damping:
            system.dampen(rod).using(ea.AnalyticalLinearDamper, damping_constant=damping,
                                     time_step=dt)
        rods.append(rod)
    system.finalize()
    return system, rods


def elastica(n, seconds, *, dt=1e-4, damping=0.0):
    import elastica as ea

    system, rods = elastica_system(n, dt, damping)
    stepper = ea.PositionVerlet()
    t = np.float64(0.0)
    t = stepper.step(system, t, np.float64(dt))  # numba compiles here (not timed)
    steps = int(round(seconds / dt))
    start = time.perf_counter()
    for _ in range(steps):
        t = stepper.step(system, t, np.float64(dt))
    wall = time.perf_counter() - start
    return rods, wall / seconds


def cantilever():
    expected = GRAVITY * LENGTH**4 / (8 * RIGIDITY)
    chains, _, _ = ours(1, 4.0, damping=6.0)
    mine = -chains.points(float)[0, -1, 1]
    rods, _ = elastica(1, 4.0, damping=2.0)
    theirs = -float(rods[0].position_collection[1, -1])
    return {"euler_bernoulli": expected, "hairvtk": mine, "pyelastica": theirs,
            "hairvtk_error": mine / expected - 1, "pyelastica_error": theirs / expected - 1}


def guides_1000():
    from hairvtk import HairParams, simulate

    params = HairParams(base="sphere", base_size=100.0, clusters=1000, strands_per_cluster=1,
                        parts=POINTS - 1, length_range=12.0, rest_angle_range=20.0, seed=1)
    simulate(params, seconds=0.1)  # warm
    seconds = 2.0
    start, cpu = time.perf_counter(), time.process_time()
    animation = simulate(params, seconds=seconds, wind=(600.0, 0.0, 0.0), turbulence=0.5)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    frame_ms = wall / (animation.n_frames - 1) * 1e3
    cpu_ms = cpu / (animation.n_frames - 1) * 1e3
    return {"guides": 1000, "points": POINTS, "substeps": animation.substeps, "frame_ms": frame_ms,
            "cpu_ms": cpu_ms, "real_time_factor": (1000.0 / 30.0) / frame_ms,
            "cpu_real_time_factor": (1000.0 / 30.0) / cpu_ms, "load": os.getloadavg()[0]}


WINDOW_CHILD = "--window-only"


def window(seconds=6.0):
    """The player live in a real window (run under Xvfb): frames a second and the split."""
    from hairvtk import load_preset
    from hairvtk.groom.dynamics import Simulation
    from hairvtk.view.player import Player

    # the paper's Figure 13 (5,000 strands on a sphere), its strands children of 100 guides
    params = load_preset("fig13").replace(clusters=100, strands_per_cluster=1, modifiers=(
        {"type": "interpolate", "count": 5000},))
    simulation = Simulation(params, wind=(800.0, 0.0, 0.0), turbulence=0.5)
    player = Player(simulation, window_size=(1024, 768), lod="auto")
    pl = player.pl
    pl.show(interactive_update=True, auto_close=False)
    renders = []
    pl.render_window.AddObserver("EndEvent", lambda *_: renders.append(time.perf_counter()))
    timing = []
    step = player.step

    def timed_step():  # the player's own step, timed in parts
        t0 = time.perf_counter()
        step()
        timing.append(time.perf_counter() - t0)
    player.step = timed_step
    player.play(True)  # the window's repeating timer steps and renders it, at most at 30 fps
    start, cpu = time.perf_counter(), time.process_time()
    while time.perf_counter() - start < seconds:  # the event loop, as the window runs it
        pl.iren.process_events()
        time.sleep(0.001)
    elapsed = time.perf_counter() - start
    cpu = time.process_time() - cpu
    frames = player.frames_drawn
    # the split of a frame, measured apart: simulation, children, polylines and render
    sim_s, child_s, draw_s = [], [], []
    player.play(False)
    for _ in range(10):
        t0 = time.perf_counter()
        guides = simulation.advance()
        t1 = time.perf_counter()
        groom = simulation.rig.groom(guides)
        t2 = time.perf_counter()
        player.show_frame(groom)
        pl.renderer.SetUseFXAA(False)
        pl.render()
        t3 = time.perf_counter()
        sim_s.append(t1 - t0), child_s.append(t2 - t1), draw_s.append(t3 - t2)
    elapsed = time.perf_counter() - start
    strands = player.groom.n_strands
    player.close()
    return {"strands": strands, "guides": 100, "frames_per_second": frames / elapsed,
            "cap": player.fps, "cpu_s_per_frame": cpu / max(frames, 1),
            "load": os.getloadavg()[0],
            "step_ms": 1e3 * float(np.median(timing)) if timing else None,
            "renders": len(renders), "simulate_ms": 1e3 * float(np.median(sim_s)),
            "children_ms": 1e3 * float(np.median(child_s)),
            "draw_ms": 1e3 * float(np.median(draw_s))}


def window_in_xvfb():
    if os.environ.get("DISPLAY"):
        return window()
    command = ["xvfb-run", "-a", "-s", "-screen 0 1280x960x24", sys.executable, __file__,
               WINDOW_CHILD]
    out = subprocess.run(command, capture_output=True, text=True, timeout=600)
    if out.returncode:
        return {"error": (out.stderr.strip().splitlines() or ["failed"])[-1]}
    return json.loads(out.stdout.strip().splitlines()[-1])


def markdown(result) -> list:
    c, s, g = result["cantilever"], result["speed"], result["guides"]
    lines = [
        "Measured by `scripts/bench_dynamics.py`: hairvtk's solver (implicit bending, fast "
        "projection, numpy) against PyElastica (Cosserat rods, numba) in the same process on "
        f"the same strands: straight, {POINTS} points, 1 m, EI/mu = {RIGIDITY:g} m^4/s^2, "
        "g = 9.81.",
        "",
        "| | hairvtk | PyElastica | Euler-Bernoulli |",
        "|---|---:|---:|---:|",
        f"| cantilever tip droop (m) | {c['hairvtk']:.4f} ({c['hairvtk_error']:+.1%}) | "
        f"{c['pyelastica']:.4f} ({c['pyelastica_error']:+.1%}) | {c['euler_bernoulli']:.4f} |",
        f"| {s['rods']} strands: wall s per simulated s | {s['hairvtk_s']:.3f} "
        f"({s['substeps']} substeps a frame at 30 fps) | {s['pyelastica_s']:.2f} (dt "
        f"{s['dt']:g}) | |",
        "",
        f"- speed on the same strands: hairvtk {s['ratio']:.0f}x faster than PyElastica;",
        f"- {g['guides']:,} guides of {g['points']} points on a sphere (collisions, wind and "
        f"turbulence), {g['substeps']} substeps a frame: {g['frame_ms']:.1f} ms a frame at 30 "
        f"frames/s, {g['real_time_factor']:.2f}x real time at load {g['load']:.1f} on 2 cores; "
        f"{g['cpu_ms']:.1f} CPU ms a frame (one thread: numpy), {g['cpu_real_time_factor']:.2f}x "
        f"real time on a core of its own (target: at least 1x).",
    ]
    w = result.get("window")
    if w and "error" not in w:
        lines.append(
            f"- the window, live: {w['strands']:,} strands driven by {w['guides']} guides, "
            f"{w['frames_per_second']:.1f} frames/s under Xvfb at load {w['load']:.1f} on 2 "
            f"cores ({w['cpu_s_per_frame']:.3f} CPU s a frame; target: 10); a frame: "
            f"simulation {w['simulate_ms']:.1f} ms, children {w['children_ms']:.1f} ms, "
            f"polylines and VTK's render {w['draw_ms']:.1f} ms.")
    elif w:
        lines.append(f"- the window: not measured ({w['error']}).")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rods", type=int, default=100)
    parser.add_argument("--elastica-seconds", type=float, default=0.05)
    parser.add_argument("--no-window", action="store_true")
    parser.add_argument(WINDOW_CHILD, action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):
        if args.window_only:
            print(json.dumps(window()))
            return None
        result = {"cantilever": cantilever()}
        print("cantilever:", result["cantilever"])
        _, ours_s, substeps = ours(args.rods, 2.0)
        dt = 1e-4
        _, theirs_s = elastica(args.rods, args.elastica_seconds, dt=dt)
        result["speed"] = {"rods": args.rods, "hairvtk_s": ours_s, "pyelastica_s": theirs_s,
                           "ratio": theirs_s / ours_s, "substeps": substeps, "dt": dt}
        print("speed:", result["speed"])
        result["guides"] = guides_1000()
        print("1,000 guides:", result["guides"])
        if not args.no_window:
            result["window"] = window_in_xvfb()
            print("window:", result["window"])
    result["markdown"] = markdown(result)
    print("\n".join(result["markdown"]))
    return result


if __name__ == "__main__":
    main()
