"""Same input, same hair: a strand's bits never depend on what is computed beside it.

In one process (one configuration) the comparisons are exact: the block
sizes, the threads and the other strands in the call change nothing. Across
OpenBLAS kernels (``OPENBLAS_CORETYPE``) the runs are subprocesses and are
compared within the bound the README and the manual state (:data:`BOUND`, relative to the
groom's size); hairvtk's results call no BLAS, so the kernels agree exactly
here, but the bound is what is promised across CPUs.
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from hairvtk import Groom, HairParams, grow
from hairvtk.groom.modifiers import Clump, Curl, Cut, Frizz, Gravity, pool
from hairvtk.nurbs import sweep

#: Across CPUs and BLAS kernels, results agree within this fraction of the groom's size.
BOUND = 1e-6

STACK = [Clump(tightness=0.7), Curl(radius=1.0, frequency=0.05, start=0.2), Frizz(amplitude=0.5),
         Cut(fraction=0.9, random=0.2), Gravity(strength=0.5)]


@pytest.mark.parametrize("base_name", ["plane", "sphere", "torus"])
def test_grow_does_not_depend_on_the_block_size(monkeypatch, base_name):
    params = HairParams(base=base_name, clusters=6, strands_per_cluster=7, parts=5, seed=3)
    reference = grow(params)
    points, normals = reference.points.copy(), reference.normals.copy()
    for block, span in ((1, 1), (5, 3), (64, 1024), (1000, 7)):
        monkeypatch.setattr(sweep, "BLOCK", block)
        monkeypatch.setattr(sweep, "SPAN", span)
        again = grow(params)
        assert again.points.tobytes() == points.tobytes(), (block, span)
        assert again.normals.tobytes() == normals.tobytes(), (block, span)


def test_a_strand_is_the_same_alone_and_beside_others():
    grown = grow(HairParams(base="sphere", clusters=5, strands_per_cluster=8, parts=6, seed=1),
                 tessellate=False)
    curves = grown.strands
    whole = Groom.from_curves(curves.points, curves.counts, radius=1.5, base=grown.shape)
    pick = np.array([3, 17, 18, 39])
    counts = curves.counts
    offsets = np.concatenate([[0], np.cumsum(counts)])
    rows = np.concatenate([np.arange(offsets[i], offsets[i + 1]) for i in pick])
    alone = Groom.from_curves(curves.points[rows], counts[pick], radius=1.5, base=grown.shape)
    assert alone.points.tobytes() == whole.points[pick].tobytes()
    assert alone.normals.tobytes() == whole.normals[pick].tobytes()
    assert alone.control_points.tobytes() == whole.control_points[rows].tobytes()


def test_stack_does_not_depend_on_the_block_size_or_the_threads(monkeypatch):
    params = HairParams(clusters=4, strands_per_cluster=5, parts=4, modifiers=STACK)
    default = grow(params).strands.points
    monkeypatch.setattr(pool, "BLOCK_POINTS", 64)  # a block of one strand, shared by two threads
    monkeypatch.setattr(pool, "THREADS", 2)
    assert grow(params).strands.points.tobytes() == default.tobytes()
    monkeypatch.setattr(pool, "THREADS", 1)  # the same on one thread
    assert grow(params).strands.points.tobytes() == default.tobytes()


def test_the_stack_obeys_the_process_thread_limit(monkeypatch):
    monkeypatch.delenv("HAIRVTK_THREADS", raising=False)
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    monkeypatch.setenv("OMP_NUM_THREADS", "1")  # as a Dask worker pinned to one thread
    assert pool.modifier_threads() == 1
    monkeypatch.setenv("HAIRVTK_THREADS", "1")
    monkeypatch.setenv("OMP_NUM_THREADS", "8")
    assert pool.modifier_threads() == 1  # hairvtk's own setting first
    seen = []
    monkeypatch.setattr(pool, "_POOL", [])
    pool.each_block(lambda block: seen.append(block.start), 10, pool.BLOCK_POINTS)
    assert seen == list(range(10)) and pool._POOL == []  # all here, in order, no pool made
    monkeypatch.setenv("HAIRVTK_THREADS", "two")
    with pytest.raises(ValueError, match="HAIRVTK_THREADS must be a whole number of "
                                         "threads, got 'two'"):
        pool.modifier_threads()


CHILD = r"""
import hashlib, json, sys
import numpy as np
from hairvtk import Groom, HairParams, grow
from hairvtk.groom.modifiers import Clump, Curl, Cut, Frizz, Gravity
from hairvtk.stats import summarize
from threadpoolctl import threadpool_info

stack = [Clump(tightness=0.7), Curl(radius=1.0, frequency=0.05, start=0.2), Frizz(amplitude=0.5),
         Cut(fraction=0.9, random=0.2), Gravity(strength=0.5)]
groom = grow(HairParams(base="sphere", clusters=6, strands_per_cluster=6, parts=6, seed=2,
                        modifiers=stack))
plain = grow(HairParams(base="torus", clusters=6, strands_per_cluster=6, parts=6, seed=2),
             tessellate=False)
loaded = Groom.from_curves(plain.strands.points, plain.strands.counts, radius=1.0)
out = sys.argv[1]
np.savez(out, grown=groom.points, grown_normals=groom.normals, loaded=loaded.points,
         loaded_control=loaded.control_points)
stats = {k: v for k, v in summarize(groom).items() if isinstance(v, (int, float))}
kernels = sorted({str(i.get("architecture")) for i in threadpool_info()
                  if i.get("internal_api") == "openblas"})
print(json.dumps({"stats": stats, "kernels": kernels,
                  "hash": hashlib.sha1(groom.points.tobytes()).hexdigest()}))
"""


def _run_child(tmp_path, kernel, threads=None):
    env = dict(os.environ)
    env.pop("OPENBLAS_CORETYPE", None)
    if kernel != "default":
        env["OPENBLAS_CORETYPE"] = kernel
    if threads is not None:
        env["OPENBLAS_NUM_THREADS"] = str(threads)
    out = tmp_path / f"{kernel}-{threads}.npz"
    result = subprocess.run([sys.executable, "-c", CHILD, str(out)], env=env, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-2000:]
    return json.loads(result.stdout.strip().splitlines()[-1]), np.load(out)


@pytest.mark.subprocess
def test_results_agree_across_blas_kernels_and_threads(tmp_path):
    """grow with a modifier stack, Groom.from_curves and summarize under three OpenBLAS kernels."""
    reference, arrays = _run_child(tmp_path, "default")
    size = float(np.ptp(arrays["grown"].reshape(-1, 3), axis=0).max())
    runs = {"threads=1": _run_child(tmp_path, "default", threads=1)}
    for kernel in ("Prescott", "Sandybridge"):
        runs[kernel] = _run_child(tmp_path, kernel)
    assert runs["Prescott"][0]["kernels"] != reference["kernels"] or reference["kernels"] == []
    for name, (summary, other) in runs.items():
        for key in ("grown", "grown_normals", "loaded", "loaded_control"):
            scale = 1.0 if key == "grown_normals" else size
            difference = float(np.abs(other[key].astype(float) - arrays[key]).max())
            assert difference <= BOUND * scale, (name, key, difference / scale)
        for key, value in reference["stats"].items():
            assert summary["stats"][key] == pytest.approx(value, rel=BOUND, abs=BOUND), (name, key)
    # one configuration, the threads changed: the same bits
    assert runs["threads=1"][0]["hash"] == reference["hash"]


def test_a_strands_level_of_detail_is_the_same_alone_and_beside_others():
    from hairvtk.mesh.lod import auto_mesh, lines_mesh
    from hairvtk.view import default_camera

    grown = grow(HairParams(base="plane", clusters=6, strands_per_cluster=6, parts=5, seed=4,
                            length_range=8.0, rest_angle_range=8.0, thickness=0.4,
                            base_size=60.0), tessellate=False)
    curves = grown.strands
    whole = Groom.from_curves(curves.points, curves.counts, radius=0.4)
    pick = np.array([2, 11, 12, 30])
    offsets = np.concatenate([[0], np.cumsum(curves.counts)])
    rows = np.concatenate([np.arange(offsets[i], offsets[i + 1]) for i in pick])
    alone = Groom.from_curves(curves.points[rows], curves.counts[pick], radius=0.4)
    camera = default_camera(whole, (320, 240))
    meshes = auto_mesh(whole, (320, 240), camera), auto_mesh(alone, (320, 240), camera)
    for new_id, old_id in enumerate(pick):
        mine = meshes[1].point_data["strand_id"] == new_id
        theirs = meshes[0].point_data["strand_id"] == old_id
        assert mine.any()
        assert meshes[1].points[mine].tobytes() == meshes[0].points[theirs].tobytes()
        for name in ("Normals", "Tangents"):
            assert (meshes[1].point_data[name][mine].tobytes()
                    == meshes[0].point_data[name][theirs].tobytes())
    # the lines' ribbons: their width is the median of the strands drawn, their directions a
    # strand's own
    lines = lines_mesh(whole, (320, 240), camera), lines_mesh(alone, (320, 240), camera)
    for new_id, old_id in enumerate(pick):
        mine = lines[1].point_data["strand_id"] == new_id
        theirs = lines[0].point_data["strand_id"] == old_id
        for name in ("Normals", "Tangents"):
            assert (lines[1].point_data[name][mine].tobytes()
                    == lines[0].point_data[name][theirs].tobytes())
