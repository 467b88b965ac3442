"""One benchmark of this checkout against another checkout's, run in turn, with paired ratios.

    python scripts/bench_side_by_side.py window|page|render --against DIR [--pairs 5]
                                         [--json out.json] [-- ARGS of the bench]

``window`` is ``scripts/bench_window.py``, ``page`` is ``scripts/bench_web.py --rounds 1``
and ``render`` is ``scripts/bench_lod.py``. Each side runs its own tree's script in a
fresh process, with ``PYTHONPATH`` at its own tree (so ``--against`` is any checkout of
hairvtk, for example ``git worktree add --detach ../before COMMIT``), taking turns
``--pairs`` times, the side that goes first alternating: old then new, new then old, old
then new, ... (a run that always came second, after the other's run had just ended, would
carry whatever that order costs: an A/A run, this checkout against itself, shows it). On a
shared machine a slower minute then slows both sides of a pair alike, and each pair's
ratio (new over old, above 1 is slower) is read against the other pairs': the medians of
the figures and the median of the pairs' ratios are printed for CPU time (the process's,
which counts llvmpipe's threads, and does not grow while the process waits for a core) and
wall time.

Times only: the figures are each bench's own (seconds per frame, per render, per release),
taken from its ``--json``; a frame rate is turned into seconds per frame so that every ratio
reads the same way.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent.parent

#: name -> (script, extra arguments)
BENCHES = {"window": ("bench_window.py", []),
           "page": ("bench_web.py", ["--rounds", "1"]),
           "render": ("bench_lod.py", [])}


def _per_frame(fps):
    return 1.0 / fps if fps else None


def figures(name: str, result: dict) -> dict:
    """``{figure: (kind, seconds)}`` of one run, ``kind`` ``"cpu"`` or ``"wall"``."""
    out = {}
    if name == "window":
        for mode in ("window", "baseline"):
            row = result[mode]
            tag = "" if mode == "window" else " (coarse off)"
            out[f"moving frame{tag}"] = {"cpu": row["moving_cpu_per_frame_s"],
                                         "wall": _per_frame(row["moving_fps"])}
            out[f"still frame{tag}"] = {"cpu": row["still_cpu_per_frame_s"],
                                        "wall": _per_frame(row["still_fps"])}
            out[f"release shown{tag}"] = {"wall": row["shown_s"]}
            out[f"release in full{tag}"] = {"wall": row["detail_s"]}
    elif name == "page":
        page, window = result["rounds"][0]["page"], result["rounds"][0]["window"]
        out["page moving frame"] = {"cpu": page["server_cpu_per_frame_s"],
                                    "wall": _per_frame(page["moving_fps"])}
        out["page moving frame, chromium"] = {"cpu": page["browser_cpu_per_frame_s"]}
        out["page change shown"] = {"wall": page["shown_s"]}
        out["page change in full"] = {"wall": page["detail_s"]}
        out["window (page size) moving frame"] = {"cpu": window["moving_cpu_per_frame_s"],
                                                  "wall": _per_frame(window["moving_fps"])}
        out["window (page size) still frame"] = {"cpu": window["still_cpu_per_frame_s"],
                                                 "wall": _per_frame(window["still_fps"])}
    elif name == "render":
        for key in ("render_5k_full", "render_5k_auto", "render_5k_lines",
                    "render_big_auto", "render_big_lines"):
            out[key.replace("render_", "render ").replace("_", " ")] = {
                "cpu": result[key]["cpu_s"], "wall": result[key]["wall_s"]}
        out["six figures, full + auto"] = {"wall": sum(p["full_s"] + p["auto_s"]
                                                      for p in result["presets"].values())}
    return out


def run_once(name: str, tree: Path, extra: list) -> dict:
    """One run of bench ``name`` from ``tree``: its figures, and the child's total CPU."""
    script, fixed = BENCHES[name]
    env = dict(os.environ, PYTHONPATH=str(tree))
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "out.json"
        before = os.times()
        start = time.perf_counter()
        done = subprocess.run([sys.executable, str(tree / "scripts" / script), *fixed,
                               "--json", str(out), *extra], cwd=tree, env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                              timeout=1800)
        wall = time.perf_counter() - start
        after = os.times()
        if not out.exists():  # bench_lod exits 1 when a target is missed, with its numbers
            raise RuntimeError(f"{script} in {tree} failed ({done.returncode}): "
                               f"{done.stderr[-2000:]}")
        result = json.loads(out.read_text())
    row = figures(name, result)
    row["whole run"] = {"cpu": (after.children_user - before.children_user
                                + after.children_system - before.children_system),
                        "wall": wall}
    return row


def _median(values):
    return statistics.median(values) if values else float("nan")


def paired(old_runs: list, new_runs: list) -> list:
    """Rows ``(figure, kind, old median, new median, median ratio, min ratio, max ratio,
    median ratio of the pairs run old first, of those run new first)``.

    Pair ``k`` (from 0) ran old first when ``k`` is even (:func:`main`).
    """
    rows = []
    for figure, kinds in new_runs[0].items():
        for kind in ("cpu", "wall"):
            if kind not in kinds:
                continue
            old = [r[figure][kind] for r in old_runs]
            new = [r[figure][kind] for r in new_runs]
            ratios = [(k, n / o) for k, (o, n) in enumerate(zip(old, new)) if o and n]
            if not ratios:
                continue
            values = [r for _, r in ratios]
            rows.append((figure, kind, statistics.median(old), statistics.median(new),
                         statistics.median(values), min(values), max(values),
                         _median([r for k, r in ratios if k % 2 == 0]),
                         _median([r for k, r in ratios if k % 2 == 1])))
    return rows


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    extra = []
    if "--" in argv:
        at = argv.index("--")
        argv, extra = argv[:at], argv[at + 1:]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bench", choices=sorted(BENCHES))
    parser.add_argument("--against", required=True, type=Path,
                        help="the other checkout of hairvtk (the old side)")
    parser.add_argument("--pairs", type=int, default=5, help="old/new pairs, in turn")
    parser.add_argument("--json", default=None, help="also write the runs and rows here")
    args = parser.parse_args(argv)
    if args.pairs < 1:
        parser.error(f"--pairs must be at least 1, got {args.pairs}")
    old_tree = args.against.resolve()
    if not (old_tree / "scripts" / BENCHES[args.bench][0]).exists():
        parser.error(f"--against: no scripts/{BENCHES[args.bench][0]} in {old_tree}")
    loads = [os.getloadavg()[0]]
    old_runs, new_runs = [], []
    for number in range(args.pairs):
        first = "old" if number % 2 == 0 else "new"  # the first side alternates
        for side in ("old", "new") if first == "old" else ("new", "old"):
            if side == "old":
                old_runs.append(run_once(args.bench, old_tree, extra))
            else:
                new_runs.append(run_once(args.bench, HERE, extra))
        loads.append(os.getloadavg()[0])
        o, n = old_runs[-1]["whole run"], new_runs[-1]["whole run"]
        print(f"pair {number + 1} ({first} first): whole run CPU {o['cpu']:.1f} / "
              f"{n['cpu']:.1f} s, wall {o['wall']:.1f} / {n['wall']:.1f} s (old / new), "
              f"load {loads[-1]:.1f}", flush=True)
    rows = paired(old_runs, new_runs)
    lines = [f"`{args.bench}`: {HERE} (new) against {old_tree} (old), {args.pairs} pairs in "
             f"turn (the first side alternating), load average "
             f"{min(loads):.1f}-{max(loads):.1f}",
             "",
             "| figure | clock | old (median) | new (median) | new / old, median of pairs "
             "| range | old first / new first |",
             "|---|---|---:|---:|---:|---:|---:|"]
    for figure, kind, old, new, ratio, low, high, old_first, new_first in rows:
        lines.append(f"| {figure} | {kind} | {old:.4f} s | {new:.4f} s | {ratio:.3f} | "
                     f"{low:.2f}-{high:.2f} | {old_first:.2f} / {new_first:.2f} |")
    print("\n".join(lines))
    if args.json:
        Path(args.json).write_text(json.dumps({"old": old_runs, "new": new_runs,
                                               "rows": rows, "loads": loads,
                                               "markdown": lines}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
