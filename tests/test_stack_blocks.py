"""Issue 36's stack (interpolate, clump, curl) over blocks of children on two threads.

The children do not depend on the threads or the block size, bit for bit, and they
are what the stack made before it was split into blocks (main at 67cd9e5): within
1e-6 of the groom's size of ``tests/baseline/stack_before_blocks.npz``. That file was
written by this module on that commit (``python tests/test_stack_blocks.py write``)
and is not to be written again: it is the reference the new code is held to.
"""

import sys
import threading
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


def colored_guides(changes):
    """Issue 36's guides with the changes, a colour along every guide."""
    guides, shape = grow_guides(HairParams(**{**GUIDES, **changes}))
    s = np.tile(np.linspace(0.0, 1.0, guides.counts[0]), guides.n_curves)
    guides.point_data["color"] = np.stack([s, 1.0 - s, 0.5 + 0.0 * s], axis=1)
    return guides, shape


def test_the_output_is_made_in_the_blocks_without_copies_of_all_strands():
    """The output's radius and colour are written once, into their arrays, in the blocks: the
    colour was converted, clipped and reordered after them in three copies of every point's."""
    changes, stack, _ = CASES["options"]
    guides, shape = colored_guides(changes)
    stack = [{**stack[0], "count": 20000}, *stack[1:]]
    tracemalloc.start()
    try:
        out, _ = apply_modifiers(guides, modifiers=stack, shape=shape, output="curves")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    color = out.point_data["color"]
    assert color.dtype == np.float64 and color.min() >= 0.0 and color.max() <= 1.0
    assert out.point_data["radius"].dtype == np.float64
    points = out.points.nbytes
    assert peak <= 4.0 * points, peak / points  # 4.60 before, 3.73 with the blocks


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="madvise and /proc are Linux's")
def test_the_stacks_large_arrays_are_on_ordinary_pages(monkeypatch):
    """The output's and the children's large arrays come from ``_pages.empty`` (no transparent
    huge pages: their first touch in a fresh process stalled on the kernel's compaction)."""
    from test_pages import vm_flags

    from hairvtk.groom import _pages
    from hairvtk.groom.modifiers import interpolate

    made = []
    real = _pages.empty

    def empty(shape, dtype):
        made.append(real(shape, dtype))
        return made[-1]
    monkeypatch.setattr(_pages, "SMALL_PAGES_ABOVE", 2**20)
    changes, stack, _ = CASES["options"]
    guides, shape = colored_guides(changes)
    stack = [{**stack[0], "count": 5000}, *stack[1:]]
    out, _ = apply_modifiers(guides, modifiers=stack, shape=shape, output="curves")
    for name, values in (("points", out.points), ("radius", out.point_data["radius"]),
                         ("color", out.point_data["color"])):
        assert values.nbytes > 2**20 and "nh" in vm_flags(values), name
    monkeypatch.setattr(interpolate, "fresh_array", empty)  # the children's state
    apply_modifiers(guides, modifiers=[{**stack[0], "count": 20000}], shape=shape,
                    output="curves")  # 16 points a child: xyz 3.7 MiB, radius 1.2 MiB
    assert len(made) == 2
    assert all(array.nbytes > 2**20 and "nh" in vm_flags(array) for array in made)


def test_the_output_is_checked_finite_in_its_blocks(monkeypatch):
    """The output's points are checked where the blocks make them (Curves does not check them
    again): a point that is not finite is still the one-line error naming it."""
    from hairvtk.groom.modifiers import stack

    real = stack.sharpen

    def spoiled(xyz):
        out = real(xyz)
        out[1, -1, 5] = np.inf  # the last strand of every block, its sixth point
        return out
    monkeypatch.setattr(stack, "sharpen", spoiled)
    guides, shape = grow_guides(HairParams(**GUIDES))
    with pytest.raises(ValueError, match=r"^points must be finite \(no NaN or inf\), got inf$"):
        apply_modifiers(guides, modifiers=ISSUE, shape=shape, output="curves")


def test_each_part_shares_the_parts_and_raises_the_first_error(monkeypatch):
    monkeypatch.setenv("HAIRVTK_THREADS", "2")
    threads, done = set(), np.zeros(9, int)

    def work(part):
        threads.add(threading.get_ident())
        done[part] += 1
    pool.each_part(work, [slice(i, i + 1) for i in range(9)])
    assert done.tolist() == [1] * 9
    if pool.modifier_threads() == 2:
        assert len(threads) == 2

    def failing(part):
        if part == 3:
            raise ValueError("part 3")
    with pytest.raises(ValueError, match="part 3"):
        pool.each_part(failing, list(range(6)))


if __name__ == "__main__" and sys.argv[1:] == ["write"]:
    write()
