"""USD BasisCurves through usd-core: cubic bases, the export's linear curves on the NURBS
centrelines, compliance, round trips and damaged stages."""

import numpy as np
import pytest

pxr = pytest.importorskip("pxr")
from pxr import Gf, Usd, UsdGeom, Vt  # noqa: E402

from hairvtk import grow  # noqa: E402
from hairvtk.groom.tubes import centerline_degree, centerline_knots  # noqa: E402
from hairvtk.io import HairFormatError, export, load, read_curves  # noqa: E402
from hairvtk.io.convert import curves_of_groom, save_curves  # noqa: E402
from hairvtk.io.usd import check_compliance, read_usd_curves  # noqa: E402
from hairvtk.io.usd_write import STRANDS_PATH  # noqa: E402
from hairvtk.nurbs import basis_matrix  # noqa: E402
from hairvtk.nurbs.cubic import basis_weights, evaluate_cubic, quadratic_to_cubic_bezier  # noqa: E402


def stage_with(path, counts, points, *, kind="cubic", basis="bspline", wrap="nonperiodic",
               widths=None, interpolation="vertex", translate=None):
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    root = UsdGeom.Xform.Define(stage, "/Root")
    if translate is not None:
        root.AddTranslateOp().Set(Gf.Vec3d(*translate))
    curves = UsdGeom.BasisCurves.Define(stage, "/Root/Curves")
    curves.CreateTypeAttr(kind)
    curves.CreateBasisAttr(basis)
    curves.CreateWrapAttr(wrap)
    curves.CreateCurveVertexCountsAttr(Vt.IntArray(list(map(int, counts))))
    curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(np.asarray(points, np.float32)))
    if widths is not None:
        curves.CreateWidthsAttr(Vt.FloatArray(list(map(float, widths))))
        curves.SetWidthsInterpolation(interpolation)
    stage.GetRootLayer().Save()
    return path


@pytest.mark.parametrize("basis", ["bezier", "bspline", "catmullRom"])
def test_basis_weights_partition_unity(basis):
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(basis_weights(basis, t).sum(axis=1), 1.0)


def test_catmull_rom_interpolates_and_bspline_is_a_uniform_cubic():
    rng = np.random.default_rng(0)
    control = rng.normal(size=(6, 3))
    points, counts, _ = evaluate_cubic(control, [6], basis="catmullRom", wrap="nonperiodic",
                                       samples_per_segment=4)
    assert counts.tolist() == [13]  # 3 segments of 4 samples, and the end
    np.testing.assert_allclose(points[::4], control[1:5], atol=1e-12)  # through P1 .. P4
    points, counts, _ = evaluate_cubic(control, [6], basis="bspline", wrap="nonperiodic",
                                       samples_per_segment=5)
    knots = np.arange(10.0)  # uniform cubic B-spline of 6 points: spans [3, 6]
    u = np.linspace(3, 6, 16)
    expected = basis_matrix(knots, 3, u) @ control
    np.testing.assert_allclose(points, expected, atol=1e-12)


def test_pinned_ends_at_the_end_vertices_and_periodic_closes():
    control = np.array([[0, 0, 0], [1, 2, 0], [3, 1, 0], [4, 4, 1.0]])
    for basis in ("bspline", "catmullRom"):
        points, counts, _ = evaluate_cubic(control, [4], basis=basis, wrap="pinned")
        np.testing.assert_allclose(points[[0, -1]], control[[0, -1]], atol=1e-12)
        assert counts.tolist() == [4 * 3 + 1]
        points, counts, _ = evaluate_cubic(control, [4], basis=basis, wrap="periodic")
        np.testing.assert_allclose(points[0], points[-1], atol=1e-12)
        assert counts.tolist() == [4 * 4 + 1]


def test_bad_vertex_count_for_the_basis():
    with pytest.raises(ValueError, match="curve 1 has 5 vertices, which is not a nonperiodic "
                                         "cubic bezier"):
        evaluate_cubic(np.zeros((9, 3)), [4, 5], basis="bezier", wrap="nonperiodic")


def test_quadratic_to_cubic_bezier_is_exact():
    """Bezier extraction + degree elevation reproduces the clamped quadratic everywhere."""
    rng = np.random.default_rng(1)
    counts = np.array([2, 3, 4, 7])
    control = rng.normal(size=(counts.sum(), 3))
    bezier, bezier_counts = quadratic_to_cubic_bezier(control, counts)
    np.testing.assert_array_equal(bezier_counts, [4, 4, 7, 16])
    points, sample_counts, _ = evaluate_cubic(bezier, bezier_counts, basis="bezier",
                                              wrap="nonperiodic", samples_per_segment=6)
    start = sample_start = 0
    for k, m in zip(counts, sample_counts):
        n_segments = max(k - 2, 1)
        u = np.linspace(0, 1, m)
        expected = (basis_matrix(centerline_knots(k), centerline_degree(k), u)
                    @ control[start:start + k])
        np.testing.assert_allclose(points[sample_start:sample_start + m], expected, atol=1e-12)
        assert m == 6 * n_segments + 1
        start += k
        sample_start += m


@pytest.mark.parametrize("suffix", [".usda", ".usdc", ".usd"])
def test_groom_export_is_compliant_and_on_the_centrelines(tmp_path, suffix):
    groom = grow(clusters=2, strands_per_cluster=3, parts=5, taper=0.5, seed=2)
    path = export(groom, tmp_path / f"g{suffix}")
    assert check_compliance(path) == []
    stage = Usd.Stage.Open(str(path))
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.y
    assert UsdGeom.GetStageMetersPerUnit(stage) == pytest.approx(0.01)
    curves = UsdGeom.BasisCurves(stage.GetPrimAtPath(STRANDS_PATH))
    assert curves.GetTypeAttr().Get() == "linear"  # importers read points as the strand's
    m = groom.samples_along
    assert list(curves.GetCurveVertexCountsAttr().Get()) == [m] * 6
    primvars = UsdGeom.PrimvarsAPI(curves.GetPrim())
    assert list(primvars.GetPrimvar("cluster_id").Get()) == groom.cluster_ids.tolist()
    assert list(primvars.GetPrimvar("groom_id").Get()) == list(range(6))
    assert primvars.GetPrimvar("cluster_id").GetInterpolation() == "uniform"
    assert stage.GetPrimAtPath("/Groom/Base").IsA(UsdGeom.Mesh)
    # read back: the points lie on the groom's own centreline, radius (taper) too
    read = read_usd_curves(path, isolate=False)
    np.testing.assert_allclose(read.points.reshape(6, m, 3), groom.sample_centerlines(m),
                               atol=1e-4, rtol=1e-5)
    u = np.linspace(0, 1, m)
    basis = basis_matrix(centerline_knots(6), 2, u)
    expected_radius = basis @ groom.radius.reshape(6, 6).T
    np.testing.assert_allclose(read.radius.reshape(6, m), expected_radius.T, rtol=1e-6)
    np.testing.assert_array_equal(read.curve_data["cluster_id"], groom.cluster_ids)


def test_linear_round_trip_both_ways(tmp_path):
    """Groom -> .usdc -> groom -> .usda: counts, float32 points, radii and cluster ids."""
    groom = grow(clusters=3, strands_per_cluster=2, parts=4, taper=0.3)
    hair = curves_of_groom(groom)
    first = save_curves(hair, tmp_path / "a.usdc")
    assert check_compliance(first) == []
    loaded = load(first, through_points=False)
    np.testing.assert_array_equal(loaded.strands.counts, groom.strands.counts)
    np.testing.assert_array_equal(loaded.strands.points, groom.strands.points.astype(np.float32))
    np.testing.assert_allclose(loaded.radius, groom.radius, rtol=1e-6)
    np.testing.assert_array_equal(loaded.cluster_ids, groom.cluster_ids)
    second = read_curves(save_curves(curves_of_groom(loaded), tmp_path / "b.usda"))
    np.testing.assert_array_equal(second.points, loaded.strands.points)
    np.testing.assert_allclose(second.radius, loaded.radius, rtol=1e-6)


def test_every_prim_in_world_space_with_widths_halved(tmp_path):
    path = tmp_path / "two.usda"
    stage_with(path, [4], np.arange(12.0).reshape(4, 3), kind="linear", widths=[0.5],
               interpolation="constant", translate=(10, 0, 0))
    stage = Usd.Stage.Open(str(path))
    other = UsdGeom.BasisCurves.Define(stage, "/Other")
    other.CreateTypeAttr("linear")
    other.CreateCurveVertexCountsAttr(Vt.IntArray([2]))
    other.CreatePointsAttr(Vt.Vec3fArray([(0, 0, 0), (0, 1, 0)]))
    stage.GetRootLayer().Save()
    read = read_curves(path)
    assert read.counts.tolist() == [4, 2]
    np.testing.assert_allclose(read.points[:4], np.arange(12.0).reshape(4, 3) + [10, 0, 0])
    np.testing.assert_allclose(read.radius[:4], 0.25)
    assert read.metadata["prims"] == ["/Root/Curves", "/Other"]


def test_varying_widths_and_cubic_load(tmp_path):
    control = np.array([[0, 0, 0], [0, 1, 0], [1, 2, 0], [1, 3, 1], [2, 4, 1.0]])
    path = stage_with(tmp_path / "c.usda", [5], control, basis="catmullRom",
                      widths=[0.2, 0.3, 0.4], interpolation="varying")
    groom = load(path)
    assert groom.n_strands == 1 and groom.strands.counts.tolist() == [2 * 4 + 1]
    np.testing.assert_allclose(groom.radius[[0, -1]], [0.1, 0.2])


def test_a_stage_without_curves_is_not_hair(tmp_path):
    stage = Usd.Stage.CreateNew(str(tmp_path / "mesh.usda"))
    UsdGeom.Mesh.Define(stage, "/Mesh")
    stage.GetRootLayer().Save()
    with pytest.raises(HairFormatError, match="no BasisCurves prim"):
        load(tmp_path / "mesh.usda")


def test_bad_counts_in_a_stage(tmp_path):
    path = stage_with(tmp_path / "bad.usda", [3, 3], np.zeros((5, 3)), kind="linear")
    with pytest.raises(HairFormatError, match="curveVertexCounts add up to 6 points, points has 5"):
        read_curves(path)


def test_every_truncation_of_usda_and_usdc(tmp_path):
    hair = curves_of_groom(grow(clusters=1, strands_per_cluster=2, parts=2))
    for suffix in (".usda", ".usdc"):
        data = save_curves(hair, tmp_path / f"h{suffix}").read_bytes()
        cut = tmp_path / f"cut{suffix}"
        for size in range(len(data) - 2):  # the last bytes of a .usda are a closing newline
            cut.write_bytes(data[:size])
            with pytest.raises(HairFormatError) as info:
                read_usd_curves(cut, isolate=False)
            assert str(cut) in str(info.value) and "\n" not in str(info.value)


def test_damaged_crate_files_never_crash_the_caller(tmp_path):
    """usd-core's crate reader crashed (SIGSEGV) on these flips when run in-process."""
    hair = curves_of_groom(grow(clusters=1, strands_per_cluster=2, parts=2))
    data = save_curves(hair, tmp_path / "h.usdc").read_bytes()
    rng = np.random.default_rng(11)
    path = tmp_path / "damaged.usdc"
    for _ in range(6):
        damaged = bytearray(data)
        for offset in rng.integers(0, len(data), size=4):
            damaged[offset] = rng.integers(256)
        path.write_bytes(bytes(damaged))
        try:
            read = read_curves(path)
        except HairFormatError as error:
            assert str(path) in str(error) and "\n" not in str(error)
        else:
            assert int(read.counts.sum()) == len(read.points)


def test_random_corruption_of_usda_in_process(tmp_path):
    hair = curves_of_groom(grow(clusters=1, strands_per_cluster=2, parts=2))
    data = save_curves(hair, tmp_path / "h.usda").read_bytes()
    rng = np.random.default_rng(23)
    path = tmp_path / "damaged.usda"
    for _ in range(100):
        damaged = bytearray(data)
        for offset in rng.integers(0, len(data), size=rng.integers(1, 5)):
            damaged[offset] = rng.integers(256)
        path.write_bytes(bytes(damaged))
        try:
            read = read_usd_curves(path, isolate=False)
        except HairFormatError as error:
            assert str(path) in str(error) and "\n" not in str(error)
        else:
            assert int(read.counts.sum()) == len(read.points)
            assert np.isfinite(read.points).all()


def test_quadratic_to_cubic_bezier_one_count_and_mixed_counts_agree():
    """The equal-counts path (strided views) and the mixed-counts path (masks) give the same
    bits for the same curves, for points and for 1-D values (the radius)."""
    rng = np.random.default_rng(4)
    counts = np.full(50, 6)
    control = rng.normal(size=(counts.sum(), 3))
    one, one_counts = quadratic_to_cubic_bezier(control, counts)
    mixed, mixed_counts = quadratic_to_cubic_bezier(np.vstack([control, rng.normal(size=(4, 3))]),
                                                    np.append(counts, 4))
    np.testing.assert_array_equal(mixed[:len(one)], one)
    np.testing.assert_array_equal(mixed_counts[:-1], one_counts)
    radius = rng.random(counts.sum())
    np.testing.assert_array_equal(
        quadratic_to_cubic_bezier(np.append(radius, [1, 2, 3.0]),
                                  np.append(counts, 3))[0][:len(one)],
        quadratic_to_cubic_bezier(radius, counts)[0])
    two, two_counts = quadratic_to_cubic_bezier(np.zeros((6, 3)) + np.arange(6)[:, None], [2, 2, 2])
    assert two_counts.tolist() == [4, 4, 4]
    np.testing.assert_allclose(two[:4, 0], [0, 1 / 3, 2 / 3, 1])

