"""Grooming speed: against Blender's node groups, against the paper's strands and the tubes.

    python scripts/bench_groom.py [--rounds 3] [--strands 100000] [--blender-python PYTHON]
                                  [--blender-rounds 5] [--first-rounds 3]
                                  [--thread-rounds 7]
                                  [--sections blender threads interpolate stack]

0. Against Blender (issue 36): 1,000 guides of 16 points on a sphere of radius
   10 (grown by hairvtk, :data:`GUIDES`), then 100,000 children, stage by
   stage: hairvtk's ``interpolate`` (count 100000, neighbors 4), ``+ clump``
   (tightness 0.8), ``+ curl`` (radius 0.5, frequency 0.18), against Blender's
   Essentials node groups from the ``bpy`` wheel
   (``procedural_hair_node_assets.blend``: Interpolate, Clump and Curl Hair
   Curves, :data:`BLENDER_STAGES`) on the same guides, handed to Blender as
   poly curves through the same points (the USD import would make Bezier
   curves), Density calibrated to the same 100,000 children, Guide Distance
   3.25 for about 100 clumps, Curl Frequency 0.06 (Blender's is 3F turns a
   unit length) at Subdivision 2, so both sides make 61 points a strand.
   Each side is timed on the evaluation only (hairvtk's ``apply_modifiers``;
   Blender's depsgraph update of the modified object), the two taking turns
   in one run: the median of ``--blender-rounds`` repeated calls, and the
   median of ``--first-rounds`` first calls, each in a fresh process (imports,
   guides and scene made before the clock starts), with CPU/wall of each side
   (its process's CPU time over the wall time) and both sides' curves and
   points. Targets: every stage >= 2x Blender, the first call >= 1.5x, CPU/wall
   >= 1.6 on the full stack. The machine's default thread settings. Blender
   runs from the Python ``--blender-python``, ``$HAIRVTK_BPY_PYTHON`` or
   ``./.venv-blender/bin/python`` names (``pip install bpy==5.0.1`` in a
   virtual environment of its own: its numpy pin would downgrade the
   project's); without one this part says so and is skipped.

   Threads: the full stack of hairvtk alone on one thread (``HAIRVTK_THREADS=1``)
   and with the default threads, taking turns, medians of ``--thread-rounds``:
   the second core's gain, which other work on the shared machine depresses
   far less than CPU/wall; and the CPU time of all threads over the calling
   thread's (its own is the critical path on an idle machine, the others' work
   runs beside it), the most CPU/wall an idle machine allows, whatever the
   load. The first calls also print their kernel (system)
   CPU seconds, where a fresh process's page faults show.

1. Interpolating ``strands`` children from 1,000 guides and tessellating
   them, against growing ``strands`` paper strands directly (both tessellated
   20 x 20, the paper's sphere of Figure 13), the two taking turns in this
   process, best of ``rounds``. Target: at most 1.5x.
2. A stack of five modifiers (clump, curl, frizz, cut, gravity) on 5,000
   strands, against the tessellation of the strands it makes. Target: under 25 %.

BLAS pinned to one thread in 1 and 2.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def _best(fn, rounds):
    times = []
    for _ in range(rounds):
        gc.collect()
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times), times


def interpolate_vs_grow(n_strands, rounds):
    from hairvtk import grow
    from hairvtk.groom.modifiers import Interpolate
    from hairvtk.groom.presets import load_preset

    direct = load_preset("fig13", clusters=n_strands // 50)
    children = load_preset("fig13", clusters=20, modifiers=[Interpolate(count=n_strands)])
    grow(load_preset("fig13", clusters=2, strands_per_cluster=5))  # warm
    direct_times, child_times = [], []
    for _ in range(rounds):  # taking turns: drift hits both alike
        for params, times in ((direct, direct_times), (children, child_times)):
            gc.collect()
            start = time.perf_counter()
            groom = grow(params)  # tessellated
            times.append(time.perf_counter() - start)
            assert groom.n_strands == n_strands
            del groom
    ratio = min(child_times) / min(direct_times)
    print(f"  {n_strands:,} children from 1,000 guides, tessellated: {min(child_times):.3f} s; "
          f"{n_strands:,} paper strands grown directly: {min(direct_times):.3f} s; "
          f"{ratio:.2f}x (target <= 1.5x)")
    return {"n_strands": n_strands, "children_s": min(child_times),
            "direct_s": min(direct_times), "ratio": ratio,
            "children_rounds_s": child_times, "direct_rounds_s": direct_times}


STACK = [
    {"type": "clump", "tightness": 0.6},
    {"type": "curl", "radius": 2.0, "frequency": 0.05},
    {"type": "frizz", "amplitude": 0.5},
    {"type": "cut", "fraction": 0.8, "random": 0.3},
    {"type": "gravity", "strength": 0.5},
]


def stack_vs_tessellation(n_strands, rounds):
    from hairvtk import Groom, grow
    from hairvtk.groom.modifiers import apply_modifiers
    from hairvtk.groom.presets import load_preset

    params = load_preset("fig13", clusters=n_strands // 50, modifiers=STACK)
    grown = grow(params.replace(modifiers=()), tessellate=False)
    stack_times, tube_times = [], []
    out = None
    for _ in range(rounds):
        gc.collect()
        start = time.perf_counter()
        out, along = apply_modifiers(grown.strands, params, shape=grown.shape)
        stack_times.append(time.perf_counter() - start)
        groom = Groom(out, through_points=False, base=grown.shape, samples_along=along,
                      samples_around=params.samples_around)
        gc.collect()
        start = time.perf_counter()
        groom.tessellate()
        tube_times.append(time.perf_counter() - start)
        del groom
    ratio = min(stack_times) / min(tube_times)
    m = out.uniform_count()
    print(f"  five modifiers on {n_strands:,} strands ({m} points each): {min(stack_times):.3f} s; "
          f"tessellating them ({m} x 20): {min(tube_times):.3f} s; {100 * ratio:.0f} % "
          f"(target < 25 %)")
    return {"n_strands": n_strands, "points_per_strand": m, "stack_s": min(stack_times),
            "tessellate_s": min(tube_times), "ratio": ratio}


def markdown(result) -> list:
    a, b = result["interpolate"], result["stack"]
    return [
        "Measured by `scripts/bench_groom.py` (the paper's sphere of Figure 13, strands 20 x 20, "
        "best of the rounds, the two taking turns in one process, BLAS pinned to one thread).",
        "",
        "| what | time | baseline | ratio | target |",
        "|---|---:|---:|---:|---|",
        f"| {a['n_strands']:,} children interpolated from 1,000 guides, tessellated, vs "
        f"{a['n_strands']:,} paper strands grown | {a['children_s']:.3f} s | {a['direct_s']:.3f} s "
        f"| {a['ratio']:.2f}x | <= 1.5x |",
        f"| five modifiers (clump, curl, frizz, cut, gravity) on {b['n_strands']:,} strands vs "
        f"tessellating what they make ({b['points_per_strand']} x 20) | {b['stack_s']:.3f} s | "
        f"{b['tessellate_s']:.3f} s | {100 * b['ratio']:.0f} % | < 25 % |",
    ]


# ------------------------------------------------------------------ against Blender (issue 36)

#: The guides both sides start from: 1,000 strands of 16 points on a sphere of radius 10.
GUIDES = dict(base="sphere", base_size=10.0, clusters=100, strands_per_cluster=10, parts=15,
              length_range=1.0, rest_angle_range=0.5, seed=0)
#: hairvtk's stack, stage by stage: interpolate, + clump, + curl.
HAIRVTK_STAGES = [{"type": "interpolate", "count": 100_000, "neighbors": 4},
                  {"type": "clump", "tightness": 0.8},
                  {"type": "curl", "radius": 0.5, "frequency": 0.18}]
STAGE_NAMES = ["interpolate", "+ clump", "+ curl"]
#: Blender's Essentials node groups, in the same order, and the inputs set on each (by the
#: names the groups give them): Interpolation Guides 4 and Density calibrated to the children;
#: Guide Distance 3.25 (about 100 clumps, as hairvtk's 100 clusters); Curl's frequency is 3F turns
#: a unit length, so 0.06 is hairvtk's 0.18, and Subdivision 2 makes 61 points of 16, as hairvtk's
#: curl (4 a span of 15).
BLENDER_STAGES = [("Interpolate Hair Curves", {"Interpolation Guides": 4}),
                  ("Clump Hair Curves", {"Factor": 0.8, "Existing Guide Map": False,
                                         "Guide Distance": 3.25}),
                  ("Curl Hair Curves", {"Subdivision": 2, "Frequency": 0.06, "Radius": 0.5,
                                        "Curl Start": 0.0})]

#: Both children's peak memory: VmHWM, this process's own peak RSS (``ru_maxrss`` would also
#: count the parent's RSS at the fork).
PEAK = r"""
def peak_mb():
    with open("/proc/self/status") as f:
        return next(int(line.split()[1]) for line in f if line.startswith("VmHWM")) / 1024
"""

BLENDER_CHILD = PEAK + r"""
import json, os, sys, time
import numpy as np
import bpy

job = json.loads(open(sys.argv[-1]).read())
arrays = np.load(job["arrays"])
bpy.ops.wm.read_factory_settings(use_empty=True)
library = os.path.join(bpy.utils.system_resource("DATAFILES"), "assets", "nodes",
                       "procedural_hair_node_assets.blend")
names = [name for name, _ in job["stages"]]
with bpy.data.libraries.load(library) as (source, target):
    target.node_groups = names
scene = bpy.context.scene
# the base: hairvtk's tessellated sphere, its quads and texture coordinates
points, faces, uv = arrays["base_points"], arrays["base_faces"], arrays["base_uv"]
mesh = bpy.data.meshes.new("base")
mesh.vertices.add(len(points))
mesh.vertices.foreach_set("co", points.astype(np.float32).ravel())
corners = faces.shape[1]
mesh.loops.add(faces.size)
mesh.loops.foreach_set("vertex_index", faces.astype(np.int32).ravel())
mesh.polygons.add(len(faces))
mesh.polygons.foreach_set("loop_start", (np.arange(len(faces)) * corners).astype(np.int32))
mesh.polygons.foreach_set("loop_total", np.full(len(faces), corners, np.int32))
mesh.update()
layer = mesh.uv_layers.new(name="UVMap")
layer.data.foreach_set("uv", uv[faces.ravel()].astype(np.float32).ravel())
base = bpy.data.objects.new("base", mesh)
scene.collection.objects.link(base)
area = float(sum(p.area for p in mesh.polygons))
# the guides: hairvtk's points as poly curves (the USD import would make Bezier curves)
hair = bpy.data.hair_curves.new("guides")
hair.add_curves([int(c) for c in arrays["counts"]])
hair.set_types(type="POLY")
hair.position_data.foreach_set("vector", arrays["points"].astype(np.float32).ravel())
hair.surface, hair.surface_uv_map = base, "UVMap"
obj = bpy.data.objects.new("guides", hair)
scene.collection.objects.link(obj)
modifiers = []
for name, inputs in job["stages"]:
    group = bpy.data.node_groups[name]
    modifier = obj.modifiers.new(name, "NODES")
    modifier.node_group = group
    ids = {item.name: item.identifier for item in group.interface.items_tree
           if item.item_type == "SOCKET" and item.in_out == "INPUT"}
    for key, value in inputs.items():
        modifier[ids[key]] = value
    if name == "Interpolate Hair Curves":
        modifier[ids["Surface"]] = base
        density = ids["Density"]
        modifier[density] = job["density"] or job["count"] / area
    modifier.show_viewport = False
    modifiers.append(modifier)
interpolate = modifiers[0]
depsgraph = bpy.context.evaluated_depsgraph_get()
depsgraph.update()  # the guides alone: what the stack is then timed on


def evaluate(stage):
    for i, modifier in enumerate(modifiers):
        modifier.show_viewport = i < stage
    obj.update_tag()
    cpu, start = time.process_time(), time.perf_counter()
    depsgraph.update()
    curves = obj.evaluated_get(depsgraph).data
    wall = time.perf_counter() - start
    return {"wall_s": wall, "cpu_s": time.process_time() - cpu, "curves": len(curves.curves),
            "points": len(curves.points), "density": interpolate[density],
            "peak_rss_mb": peak_mb()}


def answer(value):
    sys.stdout.write("@@" + json.dumps(value) + "\n")
    sys.stdout.flush()


if job["first"]:  # one call in this fresh process
    answer(evaluate(job["first"]))
    sys.exit(0)
answer({"ready": True, "area": area})
for line in sys.stdin:  # the bench's requests, one a line
    request = json.loads(line)
    if request["what"] == "calibrate":  # Density until the children are the count
        for _ in range(4):
            got = evaluate(1)
            interpolate[density] = interpolate[density] * job["count"] / got["curves"]
        answer(evaluate(1))
    elif request["what"] == "evaluate":
        answer(evaluate(request["stage"]))
    else:
        break
"""


def _median(values):
    return float(np.median(values))


def blender_python(given=None):
    """The Python with bpy: ``given``, ``$HAIRVTK_BPY_PYTHON``, or ``./.venv-blender``; or None."""
    for candidate in (given, os.environ.get("HAIRVTK_BPY_PYTHON"),
                      str(ROOT / ".venv-blender" / "bin" / "python")):
        if candidate and shutil.which(candidate):
            return shutil.which(candidate)
    return None


class BlenderChild:
    """A Blender (bpy) process holding the scene, evaluating the stack when asked."""

    def __init__(self, python, work: Path, *, density=None, first=0):
        job = {"arrays": str(work / "guides.npz"), "stages": BLENDER_STAGES,
               "count": HAIRVTK_STAGES[0]["count"], "density": density, "first": first}
        name = f"job{first}.json"
        (work / name).write_text(json.dumps(job))
        script = work / "blender_child.py"
        script.write_text(BLENDER_CHILD)
        self.process = subprocess.Popen([python, str(script), "--", str(work / name)],
                                        stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, text=True)

    def read(self):
        for line in self.process.stdout:  # Blender's own prints pass by
            if line.startswith("@@"):
                return json.loads(line[2:])
        raise RuntimeError("Blender stopped: " + " / ".join(
            self.process.stderr.read().strip().splitlines()[-3:]))

    def ask(self, **request):
        self.process.stdin.write(json.dumps(request) + "\n")
        self.process.stdin.flush()
        return self.read()

    def close(self):
        if self.process.poll() is None:
            self.process.stdin.write(json.dumps({"what": "quit"}) + "\n")
            self.process.stdin.close()
            self.process.wait(timeout=60)


HAIRVTK_FIRST = PEAK + r"""
import json, resource, sys, time
job = json.loads(sys.argv[1])
from hairvtk import HairParams
from hairvtk.groom.growing import grow_guides
from hairvtk.groom.modifiers import apply_modifiers
guides, shape = grow_guides(HairParams(**job["guides"]))
kernel = resource.getrusage(resource.RUSAGE_SELF).ru_stime
cpu, start = time.process_time(), time.perf_counter()
out, _ = apply_modifiers(guides, modifiers=job["stack"], shape=shape, output="curves")
wall = time.perf_counter() - start
kernel = resource.getrusage(resource.RUSAGE_SELF).ru_stime - kernel
print("@@" + json.dumps({"wall_s": wall, "cpu_s": time.process_time() - cpu, "sys_s": kernel,
                         "curves": int(out.n_curves), "points": int(len(out.points)),
                         "peak_rss_mb": peak_mb()}))
"""


def hairvtk_first(stage):
    """One call of the first ``stage`` modifiers in a fresh Python (imports and guides before)."""
    job = {"guides": GUIDES, "stack": HAIRVTK_STAGES[:stage]}
    done = subprocess.run([sys.executable, "-c", HAIRVTK_FIRST, json.dumps(job)],
                          capture_output=True, text=True, check=False)
    lines = [line for line in done.stdout.splitlines() if line.startswith("@@")]
    if done.returncode or not lines:
        raise RuntimeError("hairvtk's first call failed: " + done.stderr.strip()[-500:])
    return json.loads(lines[-1][2:])


def _load():
    with open("/proc/loadavg") as f:
        return float(f.read().split()[0])


def against_blender(python, rounds, first_rounds):
    """Each stage on both sides, taking turns: medians of repeated calls, first calls apart."""
    from hairvtk import HairParams
    from hairvtk.groom.growing import grow_guides
    from hairvtk.groom.modifiers import apply_modifiers

    guides, shape = grow_guides(HairParams(**GUIDES))
    work = Path(tempfile.mkdtemp(prefix="bench-groom-"))
    np.savez(work / "guides.npz", points=guides.points, counts=guides.counts,
             base_points=shape.points, base_faces=shape.faces, base_uv=shape.uv)
    loads = [_load()]
    child = BlenderChild(python, work)
    try:
        child.read()
        calibrated = child.ask(what="calibrate")
        density = calibrated["density"]
        print(f"  Blender's Density calibrated to {density:.3f} a unit area: "
              f"{calibrated['curves']:,} children")
        sides = {"hairvtk": [[] for _ in HAIRVTK_STAGES], "blender": [[] for _ in HAIRVTK_STAGES]}
        for stage in range(1, len(HAIRVTK_STAGES) + 1):  # one call each first: not counted
            apply_modifiers(guides, modifiers=HAIRVTK_STAGES[:stage], shape=shape, output="curves")
            child.ask(what="evaluate", stage=stage)
        for _ in range(rounds):  # taking turns: drift hits both alike
            for stage in range(1, len(HAIRVTK_STAGES) + 1):
                gc.collect()
                cpu, start = time.process_time(), time.perf_counter()
                out, _ = apply_modifiers(guides, modifiers=HAIRVTK_STAGES[:stage], shape=shape,
                                         output="curves")
                wall = time.perf_counter() - start
                sides["hairvtk"][stage - 1].append({
                    "wall_s": wall, "cpu_s": time.process_time() - cpu,
                    "curves": int(out.n_curves), "points": int(len(out.points))})
                del out
                sides["blender"][stage - 1].append(child.ask(what="evaluate", stage=stage))
            loads.append(_load())
    finally:
        child.close()
    firsts = {"hairvtk": [[] for _ in HAIRVTK_STAGES], "blender": [[] for _ in HAIRVTK_STAGES]}
    for _ in range(first_rounds):  # a fresh process each, taking turns
        for stage in range(1, len(HAIRVTK_STAGES) + 1):
            firsts["hairvtk"][stage - 1].append(hairvtk_first(stage))
            fresh = BlenderChild(python, work, density=density, first=stage)
            firsts["blender"][stage - 1].append(fresh.read())
            fresh.process.wait(timeout=600)
        loads.append(_load())
    rows = []
    for i, name in enumerate(STAGE_NAMES):
        row = {"stage": name}
        for side in ("hairvtk", "blender"):
            calls, first = sides[side][i], firsts[side][i]
            row[side] = {
                "wall_s": _median([c["wall_s"] for c in calls]),
                "cpu_s": _median([c["cpu_s"] for c in calls]),
                "cpu_per_wall": _median([c["cpu_s"] / c["wall_s"] for c in calls]),
                "first_s": _median([c["wall_s"] for c in first]),
                "first_cpu_per_wall": _median([c["cpu_s"] / c["wall_s"] for c in first]),
                "first_sys_s": _median([c.get("sys_s", float("nan")) for c in first]),
                "curves": calls[-1]["curves"], "points": calls[-1]["points"],
                "first_peak_rss_mb": max(c["peak_rss_mb"] for c in first),
                "rounds_s": [c["wall_s"] for c in calls]}
        row["ratio"] = row["blender"]["wall_s"] / row["hairvtk"]["wall_s"]
        row["first_ratio"] = row["blender"]["first_s"] / row["hairvtk"]["first_s"]
        row["cpu_ratio"] = row["blender"]["cpu_s"] / row["hairvtk"]["cpu_s"]
        rows.append(row)
        h, b = row["hairvtk"], row["blender"]
        print(f"  {name:12s} hairvtk {h['wall_s']:.3f} s (CPU/wall {h['cpu_per_wall']:.2f}; "
              f"{h['curves']:,} curves, {h['points']:,} points), Blender {b['wall_s']:.3f} s "
              f"(CPU/wall {b['cpu_per_wall']:.2f}; {b['curves']:,} curves, {b['points']:,} "
              f"points): {row['ratio']:.2f}x (target >= 2x); CPU {h['cpu_s']:.3f} s against "
              f"{b['cpu_s']:.3f} s ({row['cpu_ratio']:.2f}x)")
        print(f"  {'':12s} first call in a fresh process: hairvtk {h['first_s']:.3f} s, "
              f"Blender {b['first_s']:.3f} s: {row['first_ratio']:.2f}x (target >= 1.5x; "
              f"hairvtk's kernel time {h['first_sys_s']:.3f} s); "
              f"peak RSS {h['first_peak_rss_mb']:.0f} MB against {b['first_peak_rss_mb']:.0f} MB")
    print(f"  load average over the run: {min(loads):.1f}-{max(loads):.1f} "
          f"(/proc/loadavg, {os.cpu_count()} CPUs)")
    return {"rows": rows, "density": density, "load": [min(loads), max(loads)],
            "rounds": rounds, "first_rounds": first_rounds}


def threads_ratio(rounds):
    """hairvtk alone, the full stack on one thread and on two, taking turns (load-robust).

    ``HAIRVTK_THREADS=1`` against the default, alternately in this process:
    the ratio of the medians of the walls is the gain of the second core,
    which other work on the machine depresses far less than CPU/wall.
    """
    from hairvtk import HairParams
    from hairvtk.groom.growing import grow_guides
    from hairvtk.groom.modifiers import apply_modifiers

    guides, shape = grow_guides(HairParams(**GUIDES))
    saved = os.environ.get("HAIRVTK_THREADS")
    runs = {"1": [], "default": []}
    loads = [_load()]
    try:
        for _ in range(rounds + 1):  # the first round warms both up, not counted
            for threads, calls in runs.items():
                if threads == "default":
                    os.environ.pop("HAIRVTK_THREADS", None)
                    if saved is not None:
                        os.environ["HAIRVTK_THREADS"] = saved
                else:
                    os.environ["HAIRVTK_THREADS"] = threads
                gc.collect()
                own, cpu, start = time.thread_time(), time.process_time(), time.perf_counter()
                out, _ = apply_modifiers(guides, modifiers=HAIRVTK_STAGES, shape=shape,
                                         output="curves")
                wall = time.perf_counter() - start
                calls.append({"wall_s": wall, "cpu_s": time.process_time() - cpu,
                              "own_s": time.thread_time() - own})
                del out
            loads.append(_load())
    finally:
        os.environ.pop("HAIRVTK_THREADS", None)
        if saved is not None:
            os.environ["HAIRVTK_THREADS"] = saved
    from hairvtk.groom.modifiers.pool import modifier_threads

    row = {"threads": modifier_threads(), "load": [min(loads), max(loads)], "rounds": rounds}
    for threads, calls in runs.items():
        calls = calls[1:]
        row[threads] = {"wall_s": _median([c["wall_s"] for c in calls]),
                        "cpu_per_wall": _median([c["cpu_s"] / c["wall_s"] for c in calls]),
                        "cpu_s": _median([c["cpu_s"] for c in calls]),
                        "own_s": _median([c["own_s"] for c in calls]),
                        "rounds_s": [c["wall_s"] for c in calls]}
    row["ratio"] = row["1"]["wall_s"] / row["default"]["wall_s"]
    # the calling thread's CPU time is the critical path on an idle machine (the other
    # threads' work runs beside it): all threads' CPU over it bounds CPU/wall, whatever the load
    row["cpu_per_own"] = row["default"]["cpu_s"] / row["default"]["own_s"]
    print(f"  the full stack, hairvtk alone: one thread {row['1']['wall_s']:.3f} s (CPU/wall "
          f"{row['1']['cpu_per_wall']:.2f}), {row['threads']} threads "
          f"{row['default']['wall_s']:.3f} s (CPU/wall {row['default']['cpu_per_wall']:.2f}): "
          f"{row['ratio']:.2f}x, medians of {rounds}, taking turns, load average "
          f"{min(loads):.1f}-{max(loads):.1f}")
    print(f"  CPU of all threads over the calling thread's: {row['cpu_per_own']:.2f} "
          f"({row['default']['cpu_s']:.3f} s over {row['default']['own_s']:.3f} s): the "
          f"CPU/wall an idle machine allows at most (target >= 1.6)")
    return row


def threads_markdown(row) -> list:
    return [f"The full stack, hairvtk alone, one thread against {row['threads']} "
            f"(`HAIRVTK_THREADS=1` and the default taking turns, medians of {row['rounds']}, "
            f"load average {row['load'][0]:.1f}-{row['load'][1]:.1f}): "
            f"{row['1']['wall_s']:.3f} s against {row['default']['wall_s']:.3f} s, "
            f"{row['ratio']:.2f}x (CPU/wall {row['1']['cpu_per_wall']:.2f} and "
            f"{row['default']['cpu_per_wall']:.2f}). CPU of all threads over the calling "
            f"thread's, the most CPU/wall an idle machine allows: {row['cpu_per_own']:.2f} "
            f"({row['default']['cpu_s']:.3f} s over {row['default']['own_s']:.3f} s)."]


def blender_markdown(result) -> list:
    lines = [
        "Measured by `scripts/bench_groom.py` against Blender's Essentials node groups "
        "(bpy 5.0.1) on the same 1,000 guides of 16 points on a sphere of radius 10, "
        "100,000 children, both sides taking turns in one run, medians of "
        f"{result['rounds']} calls and of {result['first_rounds']} fresh processes, "
        f"load average {result['load'][0]:.1f}-{result['load'][1]:.1f}.",
        "",
        "| stage | hairvtk | Blender | hairvtk / Blender | CPU/wall hairvtk / Blender | "
        "CPU s hairvtk / Blender | first call hairvtk / Blender | first call ratio | "
        "curves, points (both) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    for row in result["rows"]:
        h, b = row["hairvtk"], row["blender"]
        lines.append(
            f"| {row['stage']} | {h['wall_s']:.3f} s | {b['wall_s']:.3f} s | "
            f"{row['ratio']:.2f}x | {h['cpu_per_wall']:.2f} / {b['cpu_per_wall']:.2f} | "
            f"{h['cpu_s']:.3f} / {b['cpu_s']:.3f} ({row['cpu_ratio']:.2f}x) | "
            f"{h['first_s']:.3f} s / {b['first_s']:.3f} s | {row['first_ratio']:.2f}x | "
            f"{h['curves']:,}, {h['points']:,} / {b['curves']:,}, {b['points']:,} |")
    full = result["rows"][-1]
    lines += ["", f"Peak RSS of a fresh process running the full stack once: hairvtk "
              f"{full['hairvtk']['first_peak_rss_mb']:.0f} MB, Blender "
              f"{full['blender']['first_peak_rss_mb']:.0f} MB."]
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--strands", type=int, default=100_000)
    parser.add_argument("--stack-strands", type=int, default=5_000)
    parser.add_argument("--blender-python", default=None,
                        help="a Python with Blender's bpy module (pip install bpy==5.0.1)")
    parser.add_argument("--blender-rounds", type=int, default=5,
                        help="repeated calls of each stage on each side")
    parser.add_argument("--first-rounds", type=int, default=3,
                        help="fresh processes for each stage's first call on each side")
    parser.add_argument("--sections", nargs="+",
                        default=["blender", "threads", "interpolate", "stack"],
                        choices=["blender", "threads", "interpolate", "stack"])
    parser.add_argument("--thread-rounds", type=int, default=7,
                        help="calls of the full stack on one thread and on two, taking turns")
    parser.add_argument("--json", default=None, help="write the results here")
    args = parser.parse_args(argv)
    from threadpoolctl import threadpool_limits

    result, lines = {}, []
    if "blender" in args.sections:
        python = blender_python(args.blender_python)
        if python is None:
            print("  Blender: not measured (no Python with bpy: give --blender-python or "
                  "HAIRVTK_BPY_PYTHON, or pip install bpy==5.0.1 into ./.venv-blender)")
        else:
            result["blender"] = against_blender(python, args.blender_rounds, args.first_rounds)
            lines += blender_markdown(result["blender"]) + [""]
    if "threads" in args.sections:
        result["threads"] = threads_ratio(args.thread_rounds)
        lines += threads_markdown(result["threads"]) + [""]
    with threadpool_limits(1):
        if "interpolate" in args.sections:
            result["interpolate"] = interpolate_vs_grow(args.strands, args.rounds)
        if "stack" in args.sections:
            result["stack"] = stack_vs_tessellation(args.stack_strands, args.rounds)
    if "interpolate" in result and "stack" in result:
        lines += markdown(result)
    result["markdown"] = lines
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1))
    print("\n".join(lines))
    return result


if __name__ == "__main__":
    main()
