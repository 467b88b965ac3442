"""Clusters tile the base: Voronoi cells of relaxed centres, strands_per_cluster roots in each."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from hairvtk import HairParams, grow
from hairvtk.groom import samplers, voronoi
from hairvtk.groom.shapes import plane_shape, sphere_shape, torus_shape


@pytest.mark.parametrize("shape", [sphere_shape(100.0), torus_shape(100.0, 40.0),
                                   plane_shape(400.0)])
def test_every_root_is_in_its_own_centres_cell(shape):
    rng = np.random.default_rng(1)
    clusters, per = 30, 12  # 30 is not a square: the plane takes the Voronoi rule too
    sample = samplers.base_sampler(shape)
    points, normals, uv, centers = voronoi.voronoi_roots(sample, clusters, per, rng,
                                                         return_centers=True)
    assert points.shape == (clusters * per, 3) and uv.shape == (clusters * per, 2)
    _, owner = cKDTree(centers).query(points)
    np.testing.assert_array_equal(owner, np.repeat(np.arange(clusters), per))


def test_cells_cover_the_sphere_without_gaps_and_have_near_equal_areas():
    groom = grow(HairParams(base="sphere", clusters=100, strands_per_cluster=20, parts=2,
                            samples_along=3, samples_around=3))
    probe = samplers.sample_base(groom.shape, 20000, np.random.default_rng(0))[0]
    distance, nearest = cKDTree(groom.roots).query(probe)
    spacing = np.sqrt(groom.shape.area / groom.n_strands)
    assert distance.max() < 3 * spacing  # no bare patch
    sample = samplers.base_sampler(groom.shape)
    spreads = []
    for steps in (0, voronoi.LLOYD_STEPS):  # relaxed (blue-noise) centres: near-equal cells
        centers = voronoi.relaxed_centers(sample, 100, np.random.default_rng(4), steps=steps)
        area = np.bincount(cKDTree(centers).query(probe)[1], minlength=100) / len(probe)
        spreads.append(area.std() / area.mean())
    assert spreads[1] < 0.7 * spreads[0]
    # each cluster one compact patch: a root's nearest roots are mostly of its own cluster
    _, near = cKDTree(groom.roots).query(groom.roots, k=6)
    same = (groom.cluster_ids[near[:, 1:]] == groom.cluster_ids[:, None]).mean()
    assert same > 0.7


def test_square_cluster_counts_keep_the_planes_grid_and_vertex_roots_stay():
    grid = grow(HairParams(clusters=16, strands_per_cluster=5, parts=2))
    cell = 400 / 4
    col = np.floor((grid.roots[:, 0] + 200) / cell).astype(int)
    row = np.floor((grid.roots[:, 2] + 200) / cell).astype(int)
    np.testing.assert_array_equal(row * 4 + col, grid.cluster_ids)
    vertex = grow(HairParams(base="torus", roots="vertex", clusters=4, strands_per_cluster=5,
                             parts=2))
    d, _ = cKDTree(vertex.shape.points).query(vertex.roots)
    assert d.max() < 1e-9


def test_sample_base_is_area_uniform_on_the_sphere():
    points = samplers.sample_base(sphere_shape(1.0), 40000, np.random.default_rng(3))[0]
    # area-uniform on a sphere: z is uniform in [-1, 1] (Archimedes)
    hist, _ = np.histogram(points[:, 2], bins=10, range=(-1, 1))
    assert np.abs(hist / 4000 - 1).max() < 0.06
