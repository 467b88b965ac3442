"""Bases: exact NURBS sphere and torus, the polygonal plane, any mesh."""

import numpy as np
import pytest
import pyvista as pv

from hairvtk.groom.errors import ParamError
from hairvtk.groom.shapes import sphere_surface, torus_surface
from hairvtk.mesh import bases, tessellate


@pytest.mark.parametrize("radius", [0.5, 1.0, 150.0])
def test_sphere_points_on_radius_and_normals_outward(radius):
    mesh = bases.sphere(radius, resolution=(31, 29))
    r = np.linalg.norm(mesh.points, axis=1)
    np.testing.assert_allclose(r, radius, rtol=0, atol=1e-12 * radius)
    normals = mesh.point_data["Normals"]
    np.testing.assert_allclose(normals, mesh.points / radius, atol=1e-12)
    assert mesh.n_points == 31 * 29


def test_torus_points_on_torus_and_normals_outward():
    big, small = 150.0, 60.0
    mesh = bases.torus(big, small, resolution=(25, 33))
    p = mesh.points
    rho = np.hypot(p[:, 0], p[:, 1])
    np.testing.assert_allclose(np.hypot(rho - big, p[:, 2]), small, atol=1e-12 * big)
    centre = np.column_stack([p[:, 0] / rho * big, p[:, 1] / rho * big, np.zeros(len(p))])
    np.testing.assert_allclose(mesh.point_data["Normals"], (p - centre) / small, atol=1e-11)


def test_default_tessellation_is_20_by_20():
    assert bases.sphere().n_points == 400
    assert bases.torus().n_points == 400
    assert bases.sphere().n_cells == 19 * 19


@pytest.mark.parametrize("surface, area", [
    (sphere_surface(2.0), 4 * np.pi * 4.0),
    (torus_surface(3.0, 1.0), 4 * np.pi**2 * 3.0),
])
def test_exact_area_by_quadrature(surface, area):
    # Gauss-Legendre over each knot span of the exact area element |S_u x S_v|.
    x, w = np.polynomial.legendre.leggauss(12)

    def nodes(knots, degree):
        breaks = np.unique(knots[degree:-degree])
        a, b = breaks[:-1, None], breaks[1:, None]
        return ((b - a) / 2 * x + (a + b) / 2).ravel(), ((b - a) / 2 * w).ravel()

    u, wu = nodes(surface.knots_u, surface.degree_u)
    v, wv = nodes(surface.knots_v, surface.degree_v)
    total = wu @ surface.area_elements(u, v) @ wv
    assert total == pytest.approx(area, rel=1e-10)


def test_fields_area_and_texture_coordinates():
    for mesh, area in [(bases.sphere(2.0), 16 * np.pi), (bases.torus(3.0, 1.0), 12 * np.pi**2),
                       (bases.plane(4.0), 16.0)]:
        assert float(mesh.field_data["area"][0]) == pytest.approx(area)
        tc = mesh.active_texture_coordinates
        assert tc is not None and tc.min() >= 0 and tc.max() <= 1
        assert np.ptp(tc[:, 0]) == pytest.approx(1) and np.ptp(tc[:, 1]) == pytest.approx(1)
        assert np.allclose(np.linalg.norm(mesh.point_data["Normals"], axis=1), 1)


def test_plane_is_polygonal_at_y0_facing_up():
    mesh = bases.plane(10.0, resolution=5)
    assert np.all(mesh.points[:, 1] == 0)
    assert np.all(mesh.point_data["Normals"] == [0, 1, 0])
    computed = mesh.compute_normals(cell_normals=True, point_normals=False)
    assert np.allclose(computed.cell_data["Normals"], [0, 1, 0])


def test_quads_face_outward_like_the_normals():
    mesh = bases.sphere(1.0).compute_normals(cell_normals=True, point_normals=False,
                                             consistent_normals=False, auto_orient_normals=False)
    centres = mesh.cell_centers().points
    assert np.all(np.sum(mesh.cell_data["Normals"] * centres, axis=1) > 0)


def test_tessellate_quads_and_strips_cover_same_area():
    surface = torus_surface(3.0, 1.0)
    quads = tessellate(surface, (30, 40))
    strips = tessellate(surface, (30, 40), cells="strips")
    assert quads.n_cells == 29 * 39
    assert strips.n_cells == 29
    assert quads.triangulate().area == pytest.approx(strips.triangulate().area, rel=1e-12)
    assert quads.area == pytest.approx(12 * np.pi**2, rel=1e-2)


def test_mesh_base_from_polydata_and_file(tmp_path):
    source = pv.Icosphere(radius=50.0, nsub=3)
    base = bases.from_mesh(source)
    assert base.field_data["base"][0] == "mesh"
    normals = base.point_data["Normals"]
    outward = np.sum(normals * base.points, axis=1)
    assert np.all(outward > 0)
    assert float(base.field_data["area"][0]) == pytest.approx(source.area)
    path = tmp_path / "ball.stl"
    source.save(path)
    assert bases.from_mesh(path).n_points == base.n_points


@pytest.mark.parametrize("call, match", [
    (lambda: bases.sphere(0.0), "radius must be > 0"),
    (lambda: bases.sphere(-1.0), "radius must be > 0"),
    (lambda: bases.sphere(float("nan")), "radius must be finite"),
    (lambda: bases.torus(1.0, 2.0), "minor_radius must be < major_radius"),
    (lambda: bases.torus(1.0, 0.0), "minor_radius must be > 0"),
    (lambda: bases.plane(-3.0), "size must be > 0"),
    (lambda: bases.sphere(1.0, resolution=(2, 20)), "base_resolution must be an integer >= 3"),
    (lambda: bases.from_mesh("/nonexistent/x.stl"), "does not exist"),
])
def test_bad_base_arguments(call, match):
    with pytest.raises((ValueError, TypeError), match=match):
        call()


def test_unreadable_mesh_file(tmp_path):
    bad = tmp_path / "bad.stl"
    bad.write_bytes(b"not a mesh")
    with pytest.raises(ParamError, match="bad.stl"):
        bases.from_mesh(bad)


def test_a_mesh_file_base_is_read_above_the_groom_layer(tmp_path):
    """hairvtk.grow, estimate_bytes and simulate read a mesh-file base (mesh.grooms) and hand the
    groom layer its Shape; the groom layer itself reads no file and says who does."""
    import hairvtk
    from hairvtk import Groom, HairParams
    from hairvtk.groom import growing
    from hairvtk.groom.dynamics import simulate as groom_simulate

    path = tmp_path / "ball.stl"
    pv.Sphere(radius=50.0).save(path)
    params = HairParams(base=str(path), clusters=3, strands_per_cluster=2, parts=4)
    with pytest.raises(ParamError, match="mesh_shape"):
        growing.grow(params)
    with pytest.raises(ParamError, match="mesh_shape"):
        groom_simulate(params, seconds=0.1)
    with pytest.raises(ValueError, match="mesh_shape"):
        Groom.from_curves(np.zeros((4, 3)) + np.arange(4)[:, None], [4], base=str(path))
    grown = hairvtk.grow(params)
    shape = bases.mesh_shape(str(path))
    assert grown.shape.kind == "mesh"
    np.testing.assert_array_equal(grown.strands.points,
                                  growing.grow(params, shape=shape).strands.points)
    assert hairvtk.estimate_bytes(params) > 0
    moving = hairvtk.simulate(params, seconds=0.1)  # the distance grid built at the VTK edge
    assert moving.n_frames == 4
