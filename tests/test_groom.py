"""grow(): the paper's technique end to end (issue 3)."""

import json
import subprocess
import sys

import numpy as np
import pytest

from hairvtk import HairParams, grow
from hairvtk.groom.growth import PAPER_EPSILON, ring_centers, tangent_frames
from hairvtk.groom.presets import load_preset, preset_names

SMALL = dict(clusters=4, strands_per_cluster=5, parts=4)


def on_base_distance(groom):
    """Distance of each root from the exact base surface."""
    p, shape = groom.roots, groom.shape
    if shape.kind == "plane":
        return np.abs(p[:, 1])
    if shape.kind == "sphere":
        return np.abs(np.linalg.norm(p, axis=1) - shape.size)
    rho = np.hypot(p[:, 0], p[:, 1])
    minor = groom.params.minor_radius or 0.4 * shape.size
    return np.abs(np.hypot(rho - shape.size, p[:, 2]) - minor)


def exact_normals(groom):
    p, shape = groom.roots, groom.shape
    if shape.kind == "plane":
        return np.tile([0.0, 1.0, 0.0], (len(p), 1))
    if shape.kind == "sphere":
        return p / np.linalg.norm(p, axis=1, keepdims=True)
    rho = np.hypot(p[:, 0], p[:, 1])
    centre = np.column_stack([p[:, 0] / rho, p[:, 1] / rho, np.zeros(len(p))]) * shape.size
    d = p - centre
    return d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
@pytest.mark.parametrize("roots", ["area", "vertex"])
def test_roots_on_base_and_directions_are_normals(base, roots):
    groom = grow(HairParams(base=base, roots=roots, **SMALL))
    assert np.all(on_base_distance(groom) < 1e-9 * groom.shape.size)
    np.testing.assert_allclose(groom.directions, exact_normals(groom), atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(groom.directions, axis=1), 1.0, atol=1e-12)
    np.testing.assert_array_equal(groom.ring_centers[:, 0], groom.roots)


def test_vertex_roots_are_base_vertices():
    groom = grow(HairParams(base="sphere", roots="vertex", **SMALL))
    verts = groom.shape.points
    d = np.min(np.linalg.norm(groom.roots[:, None] - verts[None], axis=-1), axis=1)
    assert np.all(d < 1e-9)


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
def test_shapes_and_counts(base):
    p = HairParams(base=base, clusters=3, strands_per_cluster=7, parts=6, samples_along=9,
                   samples_around=11)
    g = grow(p)
    assert g.n_strands == 21
    assert g.roots.shape == (21, 3) and g.directions.shape == (21, 3)
    assert g.ring_centers.shape == (21, 7, 3)
    assert g.points.shape == (21, 9, 11, 3) and g.points.dtype == np.float32
    np.testing.assert_array_equal(g.cluster_ids, np.repeat(np.arange(3), 7))
    s = g.surface
    assert s.n_points == 21 * 9 * 11
    assert s.n_cells == s.n_strips == 21 * 8  # one triangle strip per band between rings
    assert s.triangulate().n_cells == 21 * 8 * 10 * 2
    for name in ("strand_id", "cluster_id", "s", "Normals", "TCoords"):
        assert name in s.point_data
    assert s.point_data["s"].min() == 0 and s.point_data["s"].max() == 1
    np.testing.assert_array_equal(np.unique(s.point_data["strand_id"]), np.arange(21))
    assert json.loads(s.field_data["params"][0]) == p.to_dict()
    assert g.centerlines.n_lines == 21 and g.centerlines.n_points == 21 * 9
    assert g.base.n_points > 0


def test_strand_surfaces_are_tubes_of_the_thickness_around_the_spine():
    g = grow(HairParams(thickness=2.5, rest_angle_range=0.0, **SMALL))
    radial = np.linalg.norm(g.points - g.spines[:, :, None, :].astype(np.float32), axis=-1)
    np.testing.assert_allclose(radial, 2.5, atol=1e-4)  # float32 mesh


def test_point_normals_are_unit_and_outward():
    g = grow(HairParams(base="sphere", **SMALL))
    n = g.normals
    np.testing.assert_allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-5)
    radial = g.points - g.spines[:, :, None, :]
    radial /= np.linalg.norm(radial, axis=-1, keepdims=True)
    cosine = np.sum(radial * n, axis=-1)
    assert np.median(cosine) > 0.99  # S_u x S_v points out of the tube
    assert np.mean(cosine > 0) > 0.99  # (sharp kinks can fold a tube locally)


def test_root_ring_starts_on_the_base():
    g = grow(HairParams(base="torus", **SMALL))
    first_ring = g.points[:, 0].astype(float)
    np.testing.assert_allclose(np.linalg.norm(first_ring - g.roots[:, None], axis=-1), 1.0,
                               atol=1e-4)
    np.testing.assert_allclose(g.spines[:, 0], g.roots, atol=1e-9)


def test_combed_cluster_shares_offsets_messy_does_not():
    combed = grow(HairParams(style="combed", **SMALL))
    messy = grow(HairParams(style="messy", **SMALL))
    for groom, shared in ((combed, True), (messy, False)):
        for c in range(4):
            block = groom.offsets[groom.cluster_ids == c]
            centred = (groom.ring_centers - groom.roots[:, None, :])[groom.cluster_ids == c]
            assert np.allclose(centred, block[:1], atol=1e-12) is shared
    np.testing.assert_array_equal(combed.roots, messy.roots)  # only the twist differs


def test_combed_on_sphere_shares_local_offsets():
    g = grow(HairParams(base="sphere", style="combed", **SMALL))
    t1, t2 = tangent_frames(g.directions)
    off = g.ring_centers - g.roots[:, None]
    local = np.stack([np.einsum("nk,npk->np", f, off) for f in (t1, g.directions, t2)], -1)
    for c in range(4):
        block = local[g.cluster_ids == c]
        np.testing.assert_allclose(block, np.broadcast_to(block[:1], block.shape), atol=1e-9)


@pytest.mark.parametrize("preset", ["fig14", "fig16"])
def test_combed_strands_grow_near_parallel_and_never_far_from_their_normal(preset):
    from hairvtk.groom.growth import SHARED_MAX_ANGLE, combed_directions

    params = load_preset(preset)
    g = grow(params, tessellate=False)
    ids, d = g.cluster_ids, g.directions

    def spread(v):  # per cell: the widest angle of its vectors from their mean, degrees
        # atan2(|v x m|, v . m): exact near 0, where arccos of a rounded cosine is not (one
        # ulp below 1 is 8.5e-7 degrees); element-wise, with no BLAS product to round
        def widest(cell):
            mean = cell.mean(0)
            return np.degrees(np.arctan2(np.linalg.norm(np.cross(cell, mean), axis=1),
                                         np.sum(cell * mean, axis=1))).max()

        return np.array([widest(v[ids == c]) for c in range(ids.max() + 1)])

    # every cell of the sphere's 100 grows one direction; the torus's fan far less than their
    # normals
    if preset == "fig14":
        assert spread(d).max() < 1e-6
    else:
        x = g.roots  # the torus's exact normals, about the z axis
        rim = params.base_size * np.c_[x[:, :2] / np.hypot(x[:, 0], x[:, 1])[:, None],
                                       np.zeros(len(x))]
        normals = (x - rim) / params.minor_radius
        fan, normal_spread = spread(d), spread(normals)
        assert np.mean(fan < 1e-6) > 0.3 and np.all(fan <= 0.5 * normal_spread)
        angle = np.degrees(np.arccos(np.clip(np.sum(d * normals, axis=1), -1, 1)))
        assert angle.max() <= SHARED_MAX_ANGLE + 1e-9
        # and the strands stay out of the base: the rest angle's wander puts a few ring centres
        # just below the surface (as it does, fewer, in messy hair), none deep
        c = g.ring_centers[:, 1:].reshape(-1, 3)
        depth = params.minor_radius - np.hypot(np.hypot(c[:, 0], c[:, 1]) - params.base_size,
                                               c[:, 2])
        assert np.mean(depth > 0) < 0.01 and depth.max() < params.minor_radius / 4
    # against the base's own normals: never more than SHARED_MAX_ANGLE (45 degrees) off
    rng = np.random.default_rng(0)
    n = rng.normal(size=(2000, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    cells = rng.integers(0, 30, 2000)
    out = combed_directions(n, cells)
    assert np.all(np.sum(out * n, axis=1) >= np.cos(np.radians(SHARED_MAX_ANGLE)) - 1e-12)
    np.testing.assert_allclose(np.linalg.norm(out, axis=1), 1.0)


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
def test_rest_angle_zero_gives_straight_strands(base):
    g = grow(HairParams(base=base, rest_angle_range=0.0, **SMALL))
    off = g.ring_centers - g.roots[:, None]
    lateral = (off - np.sum(off * g.directions[:, None], axis=-1, keepdims=True)
               * g.directions[:, None])
    assert np.abs(lateral).max() < 1e-9
    heights = np.sum(off * g.directions[:, None], axis=-1)
    assert np.all(np.diff(heights, axis=1) >= 0)


def test_frame_mode_equals_paper_mode_on_the_plane():
    frame = grow(HairParams(twist="frame", **SMALL))
    paper = grow(HairParams(twist="paper", **SMALL))
    np.testing.assert_array_equal(frame.ring_centers, paper.ring_centers)


def test_paper_rule_literally():
    """Figure 9: |n_k| < 1e-4 wanders around the root, other components grow along n."""
    roots = np.zeros((2, 3))
    normals = np.array([[0.0, 1.0, 0.0], [0.6, 0.8, 0.0]])
    draws = np.random.default_rng(0).random((2, 3, 3))
    c = ring_centers(roots, normals, draws, length_range=10.0, rest_angle_range=4.0, twist="paper")
    np.testing.assert_allclose(c[0, 1:, 0], (draws[0, :, 0] - 0.5) * 4.0)  # x wanders
    np.testing.assert_allclose(c[0, 1:, 1], np.cumsum(draws[0, :, 1] * 10.0))  # y grows
    np.testing.assert_allclose(c[1, 1:, 0], np.cumsum(0.6 * draws[1, :, 0] * 10.0))
    np.testing.assert_allclose(c[1, 1:, 2], (draws[1, :, 2] - 0.5) * 4.0)  # n_z = 0 wanders
    assert PAPER_EPSILON == 1e-4


def test_frame_mode_on_sphere_side_twists_like_the_plane():
    # A strand on the side of the sphere keeps lateral wander in its tangent plane.
    g = grow(HairParams(base="sphere", twist="frame", **SMALL))
    off = g.ring_centers - g.roots[:, None]
    height = np.sum(off * g.directions[:, None], axis=-1)
    lateral = np.linalg.norm(off - height[..., None] * g.directions[:, None], axis=-1)
    assert np.all(lateral[:, 1:] <= np.sqrt(2) * 20.0 + 1e-9)
    assert np.all(np.diff(height, axis=1) >= 0)


def test_translate_rings_are_the_papers_circles_moved():
    g = grow(HairParams(rings="translate", **SMALL))
    # Every ring lies in a plane y = const (the x-z circle moved), radius 1.
    from hairvtk.groom.tubes import control_nets
    nets = control_nets(g.ring_centers, 1.0, rings="translate", dtype=np.float64)
    ring_y = np.swapaxes(g.ring_centers, 0, 1)[..., 1]
    np.testing.assert_allclose(nets[..., 1], np.broadcast_to(ring_y[..., None], nets.shape[:3]))
    np.testing.assert_allclose(np.linalg.norm(nets[..., [0, 2]] - np.swapaxes(
        g.ring_centers, 0, 1)[:, :, None, [0, 2]], axis=-1)[..., ::2], 1.0)


def test_aligned_rings_are_perpendicular_to_the_centreline():
    from hairvtk.groom.tubes import centerline_tangents, control_nets
    g = grow(HairParams(base="sphere", **SMALL))
    nets = control_nets(g.ring_centers, 1.0, dtype=np.float64)  # (k, n, 9, 3)
    tangents = np.swapaxes(centerline_tangents(g.ring_centers), 0, 1)
    radial = nets - np.swapaxes(g.ring_centers, 0, 1)[:, :, None, :]
    assert np.abs(np.sum(radial * tangents[:, :, None, :], axis=-1)).max() < 1e-9


def test_taper_shrinks_to_the_tip():
    g = grow(HairParams(taper=0.75, thickness=2.0, rest_angle_range=0.0, **SMALL))
    radial = np.linalg.norm(g.points - g.spines[:, :, None, :], axis=-1)
    np.testing.assert_allclose(radial[:, 0], 2.0, rtol=1e-4)
    np.testing.assert_allclose(radial[:, -1], 0.5, rtol=1e-4)


def test_plane_clusters_tile_the_plane():
    g = grow(HairParams(clusters=100, strands_per_cluster=20, parts=2, samples_along=3,
                        samples_around=3))
    cell = 400.0 / 10
    col = np.floor((g.roots[:, 0] + 200) / cell).astype(int)
    row = np.floor((g.roots[:, 2] + 200) / cell).astype(int)
    np.testing.assert_array_equal(row * 10 + col, g.cluster_ids)
    assert np.all(g.roots[:, 1] == 0)


def test_density_map_black_means_no_hair(tmp_path):
    from skimage import io
    image = np.full((64, 64), 255, dtype=np.uint8)
    image[:, :32] = 0  # left half black: u < 0.5 on the plane is bald
    path = tmp_path / "half.png"
    io.imsave(path, image, check_contrast=False)
    g = grow(HairParams(clusters=16, strands_per_cluster=50, parts=2, density_map=str(path)))
    assert 0 < g.n_strands < 800
    assert np.all(g.root_uv[:, 0] > 0.49)
    # grey keeps about that fraction
    image[:] = 128
    io.imsave(path, image, check_contrast=False)
    grey = grow(HairParams(clusters=16, strands_per_cluster=50, parts=2, density_map=str(path)))
    assert grey.n_strands == pytest.approx(800 * 128 / 255, rel=0.15)


def test_mesh_base_grows_on_the_mesh():
    import pyvista as pv

    from hairvtk.mesh import bases
    mesh = pv.Icosphere(radius=80.0, nsub=3)
    base = bases.from_mesh(mesh)
    import os
    import tempfile
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "ball.vtp")
        mesh.save(path)
        g = grow(HairParams(base=path, **SMALL))
    _, closest = base.find_closest_cell(g.roots, return_closest_point=True)
    assert np.abs(np.linalg.norm(closest - g.roots, axis=1)).max() < 1e-6
    assert np.all(np.sum(g.directions * g.roots, axis=1) > 0)  # outward on a ball


def test_same_seed_same_hair_other_seed_other_hair():
    a, b = grow(HairParams(seed=7, **SMALL)), grow(HairParams(seed=7, **SMALL))
    c = grow(HairParams(seed=8, **SMALL))
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.ring_centers, b.ring_centers)
    assert not np.array_equal(a.ring_centers, c.ring_centers)


def test_identical_in_two_processes():
    code = ("import hashlib; from hairvtk import HairParams, grow; "
            "g = grow(HairParams(base='torus', clusters=4, strands_per_cluster=5, "
            "parts=4, seed=3)); "
            "print(hashlib.sha256(g.points.tobytes() + g.ring_centers.tobytes()).hexdigest())")
    digests = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              check=True).stdout.strip() for _ in range(2)}
    assert len(digests) == 1


@pytest.mark.parametrize("name", ["fig11", "fig12", "fig13", "fig14", "fig15", "fig16"])
def test_presets_are_the_papers_figures(name):
    p = load_preset(name)
    assert (p.strands_per_cluster, p.clusters, p.length_range, p.parts, p.rest_angle_range) == (
        50, 100, 40.0, 10, 40.0)
    assert p.style == ("messy" if name in ("fig11", "fig13", "fig15") else "combed")
    assert p.base == {"fig11": "plane", "fig12": "plane", "fig13": "sphere", "fig14": "sphere",
                      "fig15": "torus", "fig16": "torus"}[name]
    assert name in preset_names()


def test_full_paper_groom_has_5000_strands():
    g = grow(load_preset("fig15"))
    assert g.n_strands == 5000
    assert g.surface.n_strips == 5000 * 19
    assert not np.isnan(g.points).any() and not np.isnan(g.normals).any()
    assert np.all(on_base_distance(g) < 1e-9 * g.shape.size)


def test_all_black_density_map_is_a_clear_error(tmp_path):
    from skimage import io

    from hairvtk import ParamError
    path = tmp_path / "black.png"
    io.imsave(path, np.zeros((8, 8), dtype=np.uint8), check_contrast=False)
    with pytest.raises(ParamError, match="density_map leaves no strand"):
        grow(HairParams(density_map=str(path), **SMALL))


@pytest.mark.parametrize("changes", [dict(base="sphere"), dict(base="torus", rings="translate"),
                                     dict(base="plane", taper=0.5, twist="paper")])
def test_strand_surfaces_are_the_control_nets_nurbs_surfaces(changes):
    """The groom's factored evaluation (hairvtk.nurbs.sweep) against the full NURBS surface
    of each strand's control net, in float64."""
    from hairvtk.groom.tubes import control_nets
    from hairvtk.nurbs import NurbsSurface, circle, clamped_uniform_knots

    g = grow(HairParams(**{**SMALL, **changes}))
    p = g.params
    nets = control_nets(g.ring_centers, p.thickness, rings=p.rings, taper=p.taper,
                        dtype=np.float64)
    u, v = np.linspace(0, 1, p.samples_along), np.linspace(0, 1, p.samples_around)
    for k in (0, g.n_strands // 2, g.n_strands - 1):
        surface = NurbsSurface(nets[:, k], np.tile(circle().weights, (p.parts + 1, 1)),
                               clamped_uniform_knots(p.parts + 1, 2), circle().knots, 2, 2)
        scale = np.abs(g.points[k]).max()
        np.testing.assert_allclose(g.points[k], surface.evaluate(u, v), rtol=0, atol=2e-6 * scale)
        np.testing.assert_allclose(g.normals[k], surface.normals(u, v), rtol=0, atol=1e-3)
    np.testing.assert_allclose(np.linalg.norm(g.normals, axis=-1), 1.0, rtol=0, atol=1e-6)


def test_presets_are_package_data_found_through_importlib_resources():
    """The bundled presets are the package's own files (not ``sys.prefix``'s), and setup.cfg's
    package data installs every one of them."""
    import configparser
    import fnmatch
    from importlib import resources
    from pathlib import Path

    from hairvtk.groom import presets

    folder = resources.files("hairvtk.groom") / "data"
    files = sorted(p.name for p in folder.iterdir() if p.name.endswith(".json"))
    assert len(files) == 10 and [f[:-len(".json")] for f in files] == presets.preset_names()
    assert str(presets.preset_dir()) == str(folder)
    assert "sys.prefix" not in Path(presets.__file__).read_text()
    setup = configparser.ConfigParser()
    setup.read(Path(__file__).resolve().parent.parent / "setup.cfg")
    patterns = [p.strip() for p in setup["options.package_data"]["hairvtk.groom.data"].split(",")]
    assert all(any(fnmatch.fnmatch(f, p) for p in patterns) for f in files)
    assert not setup.has_section("options.data_files")  # nothing installed beside the package
