"""The mesh's memory: page population, span-by-span topology, side threads, the lazy path."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from hairvtk import HairParams, grow
from hairvtk.buffers import MeshBuffers, spans
from hairvtk.memory import PARALLEL_TOUCH_ABOVE, SPAN, prefault, side_threads
from hairvtk.topology import StrandTopology, grid_strips, strand_topology

SMALL = dict(clusters=6, strands_per_cluster=7, parts=4, samples_along=5, samples_around=6)


def test_spans_cover_every_strand_once_in_fixed_sizes():
    assert spans(0) == []
    assert spans(SPAN) == [(0, SPAN)]
    parts = spans(2 * SPAN + 3)
    assert parts == [(0, SPAN), (SPAN, 2 * SPAN), (2 * SPAN, 2 * SPAN + 3)]


@pytest.mark.parametrize("cuts", [[0, 42], [0, 1, 2, 41, 42], [0, 17, 30, 42]])
def test_topology_filled_by_spans_equals_it_filled_at_once(cuts):
    ids = np.arange(42, dtype=np.int32) // 7 * 3
    whole = strand_topology(42, 5, 6, ids)
    parts = StrandTopology(42, 5, 6, ids)
    for start, stop in zip(cuts, cuts[1:]):
        parts.fill(start, stop)
    for name, array in whole.items():
        np.testing.assert_array_equal(parts.arrays[name], array, err_msg=name)
    np.testing.assert_array_equal(whole["strips"], grid_strips(42, 5, 6))
    np.testing.assert_array_equal(whole["strand_id"], np.repeat(np.arange(42), 30))
    np.testing.assert_array_equal(whole["cluster_id"], np.repeat(ids, 30))
    np.testing.assert_allclose(whole["TCoords"][:30, 0], whole["s"][:30])


def test_prefault_maps_pages_without_changing_values():
    import sys
    fresh = np.empty(3 * 2**20, dtype=np.uint8)
    populated = prefault(fresh)
    assert populated is sys.platform.startswith("linux")
    if populated:
        assert not fresh.any()  # populated anonymous pages read as zeros
    written = np.arange(2**20, dtype=np.float64)
    prefault(written)  # already mapped: left as it was
    np.testing.assert_array_equal(written, np.arange(2**20, dtype=np.float64))
    assert prefault(np.empty(0)) is False
    assert prefault(np.empty(8, dtype=np.uint8)) is False  # inside one page: nothing whole


def test_side_threads_for_the_first_touch_of_large_grooms(monkeypatch):
    import hairvtk.memory as memory
    monkeypatch.setattr(memory, "_largest_grown", [0])
    monkeypatch.setattr(memory, "threads", lambda: 2)
    assert side_threads(2**20) == 1  # small: one side thread
    big = PARALLEL_TOUCH_ABOVE + 1
    assert side_threads(big) == 2  # larger than anything grown before: fresh memory
    assert side_threads(big) == 1  # regrown: the memory the last one freed is backed
    assert side_threads(2 * big) == 2
    monkeypatch.setattr(memory, "threads", lambda: 1)
    assert side_threads(4 * big) == 1  # one core: no second thread


@pytest.mark.parametrize("with_topology", [True, False])
def test_mesh_buffers(with_topology):
    params = HairParams(**SMALL)
    ids = np.repeat(np.arange(6, dtype=np.int32), 7)
    with ThreadPoolExecutor(2) as side:
        buffers = MeshBuffers(side, params, ids, with_topology=with_topology)
        assert buffers.points.shape == buffers.normals.shape == (42, 5, 6, 3)
        assert buffers.points.dtype == np.float32
        topology = buffers.topology()
    if with_topology:
        for name, array in strand_topology(42, 5, 6, ids).items():
            np.testing.assert_array_equal(topology[name], array)
    else:
        assert topology is None


def test_lazy_tessellation_gives_the_same_mesh():
    params = HairParams(base="sphere", **SMALL)
    eager = grow(params)
    lazy = grow(params, tessellate=False)
    assert lazy._points is None
    topology = lazy.topology()  # topology first, then the surfaces: only the pages are new
    mesh = lazy.surface
    assert lazy.topology() is topology
    np.testing.assert_array_equal(lazy.points, eager.points)
    np.testing.assert_array_equal(lazy.normals, eager.normals)
    for name in ("TCoords", "s", "strand_id", "cluster_id", "Normals"):
        np.testing.assert_array_equal(mesh.point_data[name], eager.surface.point_data[name])
    np.testing.assert_array_equal(mesh.strips, eager.surface.strips)
