"""Issue 36's stack (interpolate, clump, curl) over blocks of children on two threads.

The children do not depend on the threads or the block size, bit for bit, and they
are what the stack made before it was split into blocks (main at 67cd9e5): within
1e-6 of the groom's size of ``tests/baseline/stack_before_blocks.npz``. That file was
written by this module on that commit (``python tests/test_stack_blocks.py write``)
and is not to be written again: it is the reference the new code is held to.
"""

import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from hairvtk import HairParams
from hairvtk.groom.growing import grow_guides
from hairvtk.groom.modifiers import apply_modifiers, pool

REFERENCE = Path(__file__).with_name("baseline") / "stack_before_blocks.npz"
#: The results agree with the stack before the blocks within this fraction of the groom's size.
BOUND = 1e-6

#: Guides like issue 36's (16 points on a sphere of radius 10), fewer of them; ``taper`` makes
#: the radius change along the strand, so it is combined and resampled, not kept constant.
GUIDES = dict(base="sphere", base_size=10.0, clusters=30, strands_per_cluster=10, parts=15,
              length_range=1.0, rest_angle_range=0.5, taper=0.5, thickness=0.05, seed=4)
ISSUE = [{"type": "interpolate", "count": 300, "neighbors": 4},
         {"type": "clump", "tightness": 0.8},
         {"type": "curl", "radius": 0.5, "frequency": 0.18}]
#: Each case: the guides' changes, the stack, and the strands' own colour (or None).
CASES = {
    "interpolate": ({}, ISSUE[:1], None),
    "clump": ({}, ISSUE[:2], None),
    "curl": ({}, ISSUE, None),
    "options": ({"clusters": 4},
                [{"type": "interpolate", "count": 150, "neighbors": 3, "keep_guides": True,
                  "guide_group": "cluster_id"},
                 {"type": "clump", "tightness": 0.6, "shape": "root", "tip_spread": 0.4,
                  "stray": 0.2, "preserve_length": True},
                 {"type": "curl", "radius": 0.3, "frequency": 0.12, "start": 0.3}],
                "color"),
}


def run(name, **options):
    """The case's strands: ``(Curves, guides' size)``."""
    changes, stack, color = CASES[name]
    guides, shape = grow_guides(HairParams(**{**GUIDES, **changes}))
    if color:  # a colour along every guide, from the root to the tip
        s = np.tile(np.linspace(0.0, 1.0, guides.counts[0]), guides.n_curves)
        guides.point_data["color"] = np.stack([s, 1.0 - s, 0.5 + 0.0 * s], axis=1)
    out, _ = apply_modifiers(guides, modifiers=stack, shape=shape, output="curves", **options)
    return out, float(np.ptp(guides.points, axis=0).max())


def arrays(curves):
    found = {"points": curves.points, "radius": curves.point_data["radius"],
             "cluster_id": curves.curve_data["cluster_id"], "root": curves.curve_data["root"],
             "direction": curves.curve_data["direction"]}
    if "color" in curves.point_data:
        found["color"] = curves.point_data["color"]
    return found


def write():
    """The reference: run on main before the blocks, once."""
    stored = {}
    for name in CASES:
        out, _ = run(name)
        for key, value in arrays(out).items():
            stored[f"{name}/{key}"] = value.astype(np.float32) if value.dtype.kind == "f" else value
    np.savez_compressed(REFERENCE, **stored)
    print(f"wrote {REFERENCE} ({REFERENCE.stat().st_size} bytes)")


@pytest.mark.parametrize("name", list(CASES))
def test_the_children_are_what_the_stack_made_before_the_blocks(name):
    out, size = run(name)
    with np.load(REFERENCE) as stored:
        for key, value in arrays(out).items():
            before = stored[f"{name}/{key}"]
            assert value.shape == before.shape, key
            if value.dtype.kind == "f":
                scale = size if key in ("points", "root") else 1.0
                assert np.max(np.abs(value - before), initial=0.0) <= BOUND * scale, key
            else:
                np.testing.assert_array_equal(value, before)


@pytest.mark.parametrize("name", ["curl", "options"])
def test_the_children_do_not_depend_on_the_threads_or_the_block_size(monkeypatch, name):
    monkeypatch.setenv("HAIRVTK_THREADS", "1")
    reference = {key: value.tobytes() for key, value in arrays(run(name)[0]).items()}
    # blocks of one strand, of a few and of part of one (a block is at least a strand), on
    # one thread and on two
    for threads in ("1", "2"):
        for points in (1, 61 * 7 + 3, 1 << 12, pool.BLOCK_POINTS):
            monkeypatch.setenv("HAIRVTK_THREADS", threads)
            monkeypatch.setattr(pool, "BLOCK_POINTS", points)
            again = arrays(run(name)[0])
            for key, value in again.items():
                assert value.tobytes() == reference[key], (threads, points, key)


def test_interpolate_holds_no_temporary_of_all_children():
    """The children's points are made block by block into the state: the stack's peak is the
    state, the output and a block's temporaries, not a neighbour's copy of every child."""
    changes, stack, _ = CASES["interpolate"]
    guides, shape = grow_guides(HairParams(**{**GUIDES, **changes}))
    stack = [{**stack[0], "count": 20000}]
    tracemalloc.start()
    try:
        out, _ = apply_modifiers(guides, modifiers=stack, shape=shape, output="curves")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    points = out.points.nbytes  # (n m, 3) float64: the state is one of these, the output two
    assert peak <= 3.3 * points, peak / points  # 3.76 before the blocks, 3.05 with them


if __name__ == "__main__" and sys.argv[1:] == ["write"]:
    write()
