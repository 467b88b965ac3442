"""A file read in part: ``load(path, span=(start, stop))`` is the whole read's strands, bit for bit.

What a render worker of ``hairvtk render FILE --workers N`` holds (:mod:`hairvtk.sweep.composite`):
the file's strand counts, then its own strands. The USD and Alembic cases through the child
readers start processes (``subprocess``, the full run); in-process readers run in the quick set.
"""

from __future__ import annotations

import numpy as np
import pytest

import hairvtk
from hairvtk import HairParams
from hairvtk.io.hair import write_hair
from hairvtk.io.load import SPAN_SUFFIXES, load, load_chunk, read_curves, strand_counts
from hairvtk.sweep.chunk_tasks import subset

CHUNKS = (1, 3, 7)


def spans(n):
    return [(k * n // n_chunks, (k + 1) * n // n_chunks) for n_chunks in CHUNKS
            for k in range(n_chunks)]


def assert_same_groom(part, whole):
    """Every array of the chunk's groom is the whole groom's, bit for bit, and its detail too."""
    for name in ("points", "offsets"):
        a, b = getattr(part.strands, name), getattr(whole.strands, name)
        assert a.dtype == b.dtype and np.array_equal(a, b), name
    assert np.array_equal(part.control_points, whole.control_points)
    assert np.array_equal(part.spines, whole.spines)
    assert np.array_equal(part.spine_radius, whole.spine_radius)
    assert (part.samples_along, part.samples_around) == (whole.samples_along,
                                                         whole.samples_around)
    for data in ("point_data", "curve_data"):
        a, b = getattr(part.strands, data), getattr(whole.strands, data)
        assert a.keys() == b.keys(), data
        for key in a:
            assert np.array_equal(np.asarray(a[key]), np.asarray(b[key])), (data, key)
    assert part.metadata == whole.metadata


def assert_same_arrays(part, whole):
    for name in ("points", "counts"):
        a, b = getattr(part, name), getattr(whole, name)
        assert a.dtype == b.dtype and np.array_equal(a, b), name
    assert np.array_equal(np.asarray(part.radius), np.asarray(whole.radius))
    for data in ("point_data", "curve_data"):
        a, b = getattr(part, data), getattr(whole, data)
        assert a.keys() == b.keys(), data
        for key in a:
            assert a[key].dtype == b[key].dtype and np.array_equal(a[key], b[key]), (data, key)
    assert part.metadata == whole.metadata


def strands(rng, n=60, short=True):
    """Counts from 1 (short: left out, and counted) to 11 points: the longest in one place."""
    counts = rng.integers(2 if not short else 1, 9, n)
    counts[n // 2] = 11  # the longest strand, in one chunk only: samples_along is the file's
    points = rng.normal(size=(int(counts.sum()), 3)).astype(np.float32)
    return points, counts


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """The in-process formats read in part: .hair, .npz stored and compressed, an animation."""
    folder = tmp_path_factory.mktemp("span")
    rng = np.random.default_rng(35)
    points, counts = strands(rng)
    n_points = len(points)
    out = {}
    out["hair"] = write_hair(folder / "a.hair", points, counts=counts,
                             thickness=rng.uniform(0.01, 0.02, n_points),
                             color=rng.uniform(0, 1, (n_points, 3)))
    out["npz, no radius"] = folder / "plain.npz"  # the default radius: the whole file's box
    np.savez(out["npz, no radius"], points=points, counts=counts,
             cluster_id=np.arange(len(counts)) // 7, up_axis=np.array("Z"))
    out["npz, compressed"] = folder / "packed.npz"
    np.savez_compressed(out["npz, compressed"], points=points.astype(np.float64),
                        counts=counts.astype(np.int32), radius=rng.uniform(0.1, 0.2, n_points),
                        opacity=rng.uniform(0.5, 1, n_points), meters_per_unit=np.array(0.01))
    out["npz, empty strands"] = folder / "empty.npz"
    holes = counts.copy()
    holes[[3, 4, 40]] = 0
    np.savez(out["npz, empty strands"], points=points[:int(holes.sum())], counts=holes,
             radius=np.full(len(holes), 0.05))
    return out


@pytest.mark.parametrize("kind", ["hair", "npz, no radius", "npz, compressed",
                                  "npz, empty strands"])
def test_a_span_is_the_whole_reads_strands_bit_for_bit(files, kind):
    path = files[kind]
    whole = load(path)
    arrays = read_curves(path)
    n = whole.n_strands
    assert np.array_equal(strand_counts(path), arrays.counts)
    for span in spans(n) + [(n, n), (0, 0), (n // 2, n // 2 + 1)]:
        assert_same_groom(load(path, span=span), subset(whole, *span))
        assert_same_arrays(read_curves(path, span=span), arrays.span(*span))
    drawn = load(path, keep_points=False, samples_along=30)  # as hairvtk render draws a file
    assert_same_groom(load(path, keep_points=False, samples_along=30, span=(5, 17)),
                      subset(drawn, 5, 17))


def test_an_animations_first_frame_in_part(tmp_path):
    from hairvtk.groom.dynamics import simulate

    animation = simulate(HairParams(clusters=4, strands_per_cluster=3, parts=4), seconds=0.1,
                         fps=20)
    path = animation.save(tmp_path / "shot.npz")
    whole = load(path)
    for span in spans(whole.n_strands):
        assert_same_groom(load(path, span=span), subset(whole, *span))


def test_the_hair_reader_reads_the_spans_bytes_alone(files, monkeypatch):
    """The header and segments, then the span's points: never the file's whole body."""
    from hairvtk.io import hair

    path = files["hair"]
    sizes = []
    real = hair.BinaryReader.readinto

    def readinto(self, array):
        sizes.append(array.nbytes)
        return real(self, array)

    monkeypatch.setattr(hair.BinaryReader, "readinto", readinto)
    n_points = int(read_curves(path).counts.sum())  # the whole read: one body of all arrays
    assert max(sizes) >= n_points * 28
    sizes.clear()
    part = load(path, span=(10, 12))
    assert part.n_strands == 2
    # the segments array (two bytes a strand, twice: counts, then the span), then the span's
    # points and colours (12 bytes a point) and thickness (4)
    assert sorted(sizes) == sorted([2 * 60, 2 * 60] + [12 * len(part.strands.points)] * 2
                                   + [4 * len(part.strands.points)])


def test_a_compressed_npz_is_read_forward_to_its_rows(files, monkeypatch):
    """No member is read whole: the rows are read into arrays of the span's size."""
    from hairvtk.io import arrays

    whole = np.load(files["npz, compressed"])["points"]
    calls = []
    real = arrays._npz_rows
    monkeypatch.setattr(arrays, "_npz_rows", lambda *a: calls.append(a[1:]) or real(*a))
    whole_member = np.lib.npyio.NpzFile.__getitem__
    monkeypatch.setattr(np.lib.npyio.NpzFile, "__getitem__",
                        lambda self, name: calls.append(name) or whole_member(self, name))
    hair = read_curves(files["npz, compressed"], span=(20, 22))
    assert {c for c in calls if isinstance(c, str)} <= {"counts", "meters_per_unit"}
    rows = {c[0]: c[2] for c in calls if isinstance(c, tuple)}
    assert set(rows) == {"points", "radius", "opacity"}
    assert rows["points"] == len(hair.points) < len(whole) // 10


@pytest.mark.parametrize("span", [(5, 3), (0, 10**6), (-1, 2), (1.5, 3), "0:3", (1, 2, 3),
                                  (True, 2)])
def test_a_bad_span_is_one_line_naming_it(files, span):
    n = len(strand_counts(files["hair"]))
    with pytest.raises(ValueError) as caught:
        load(files["hair"], span=span)
    message = str(caught.value)
    assert message == (f"span must be (start, stop) with 0 <= start <= stop <= {n} (the file's "
                       f"strands), got {span!r}")


def test_a_named_base_or_a_bad_chunk_is_refused_with_a_span(files):
    with pytest.raises(ValueError, match=r"span: a named base .* got base='sphere'"):
        load(files["hair"], span=(0, 4), base="sphere")
    with pytest.raises(ValueError, match=r"^k must be an integer <= 2, got 3$"):
        load_chunk(files["hair"], 3, 3)
    with pytest.raises(ValueError, match=r"^n_chunks must be an integer >= 1, got 0$"):
        load_chunk(files["hair"], 0, 0)


def test_a_format_read_whole_is_cut_the_same(tmp_path):
    """Formats outside SPAN_SUFFIXES (here VTK's XML polylines) are read whole, then cut."""
    from hairvtk.io.arrays import HairArrays
    from hairvtk.io.convert import save_curves

    assert ".vtp" not in SPAN_SUFFIXES
    points, counts = strands(np.random.default_rng(3), short=False)
    path = save_curves(HairArrays(points, counts, 0.05), tmp_path / "a.vtp")
    whole = load(path)
    for span in spans(whole.n_strands):
        assert_same_groom(load(path, span=span), subset(whole, *span))


# ---------------------------------------------------------------- USD and Alembic


def _usd_stage(path):
    """Three prims: cubic B-splines with vertex widths and a colour, linear ones without a
    colour, a guide (left out); uniform primvars, one on every prim and one not."""
    from pxr import Sdf, Usd, UsdGeom, Vt

    rng = np.random.default_rng(7)
    stage = Usd.Stage.CreateNew(str(path))
    UsdGeom.SetStageUpAxis(stage, "Z")
    for name, kind, n, colour in (("Cubic", "cubic", 9, True), ("Guides", "linear", 2, False),
                                  ("Linear", "linear", 8, False)):
        curves = UsdGeom.BasisCurves.Define(stage, f"/Hair/{name}")
        counts = rng.integers(4, 8, n)
        curves.CreateTypeAttr(kind)
        curves.CreateBasisAttr("bspline")
        curves.CreateCurveVertexCountsAttr(Vt.IntArray(counts.tolist()))
        points = rng.normal(size=(int(counts.sum()), 3))
        curves.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points.astype(np.float32)))
        curves.CreateWidthsAttr(Vt.FloatArray(rng.uniform(0.01, 0.03, len(points)).tolist()))
        curves.SetWidthsInterpolation(UsdGeom.Tokens.vertex)
        if colour:
            curves.CreateDisplayColorPrimvar(UsdGeom.Tokens.uniform).Set(
                Vt.Vec3fArray.FromNumpy(rng.uniform(0, 1, (n, 3)).astype(np.float32)))
        primvars = UsdGeom.PrimvarsAPI(curves)
        primvars.CreatePrimvar("groom_group_id", Sdf.ValueTypeNames.IntArray,
                               UsdGeom.Tokens.uniform).Set(Vt.IntArray(list(range(n))))
        if name == "Cubic":
            primvars.CreatePrimvar("only_here", Sdf.ValueTypeNames.FloatArray,
                                   UsdGeom.Tokens.uniform).Set(Vt.FloatArray([1.0] * n))
        if name == "Guides":
            curves.CreatePurposeAttr(UsdGeom.Tokens.guide)
    stage.GetRootLayer().Save()
    return path


@pytest.mark.parametrize("suffix", [".usda", ".usdc"])
def test_usd_prims_read_in_part_in_process(tmp_path, suffix):
    """Cubic and linear prims, a colour on one, a primvar on one: spans across the prims."""
    pytest.importorskip("pxr")
    from hairvtk.io.usd import read_usd_counts, read_usd_curves

    path = _usd_stage(tmp_path / f"hair{suffix}")
    whole = read_usd_curves(path, isolate=False)
    assert whole.metadata["prims"] == ["/Hair/Cubic", "/Hair/Linear"]
    assert "color" in whole.point_data and "only_here" not in whole.curve_data
    assert np.array_equal(read_usd_counts(path, isolate=False), whole.counts)
    for span in spans(whole.n_strands) + [(17, 17), (9, 9), (0, 0)]:
        assert_same_arrays(read_usd_curves(path, isolate=False, span=span), whole.span(*span))
    with pytest.raises(ValueError, match=r"^span must be .* <= 17 .* got \(3, 18\)$"):
        read_usd_curves(path, isolate=False, span=(3, 18))


def test_a_usd_stage_with_widths_on_some_prims_is_read_whole_and_cut(tmp_path):
    """The prims without widths get the median radius of all: every prim is read."""
    pytest.importorskip("pxr")
    from pxr import Usd, UsdGeom

    from hairvtk.io.usd import read_usd_curves

    path = _usd_stage(tmp_path / "mixed.usda")
    stage = Usd.Stage.Open(str(path))
    UsdGeom.BasisCurves(stage.GetPrimAtPath("/Hair/Linear")).GetWidthsAttr().Clear()
    stage.GetRootLayer().Save()
    whole = read_usd_curves(path, isolate=False)
    for span in spans(whole.n_strands):
        assert_same_arrays(read_usd_curves(path, isolate=False, span=span), whole.span(*span))


@pytest.fixture(scope="module")
def chunked(tmp_path_factory):
    """A groom of 1000 children written in chunks of 300: four curves prims or objects."""
    from hairvtk.io.stream import write_chunked

    folder = tmp_path_factory.mktemp("chunked")
    params = HairParams(clusters=10, strands_per_cluster=10, parts=6,
                        modifiers=[{"type": "interpolate", "count": 1000},
                                   {"type": "clump", "tightness": 0.8}])
    out = {}
    for suffix in (".usdc", ".abc"):
        if suffix == ".abc" and not _has("alembic3d"):
            continue
        if suffix == ".usdc" and not _has("pxr"):
            continue
        out[suffix] = write_chunked(params, folder / f"film{suffix}", chunk=300)[0]
    return out


def _has(module):
    import importlib.util

    return importlib.util.find_spec(module) is not None


@pytest.mark.parametrize("suffix", [".usdc", ".abc"])
def test_chunked_prims_read_in_part_in_process(chunked, suffix):
    """Spans of 1, 3 and 7 chunks across the file's four prims (Strands .. Strands_3)."""
    if suffix not in chunked:
        pytest.skip(f"{suffix} needs its extra")
    if suffix == ".usdc":
        from hairvtk.io.usd import read_usd_curves as read
    else:
        from hairvtk.io.alembic_read import read_abc_curves as read
    whole = read(chunked[suffix], isolate=False)
    assert whole.n_strands == 1000
    for span in spans(1000) + [(299, 301), (1000, 1000)]:
        assert_same_arrays(read(chunked[suffix], isolate=False, span=span), whole.span(*span))


@pytest.mark.subprocess
@pytest.mark.parametrize("suffix", [".usdc", ".abc"])
def test_chunked_files_load_in_part_through_the_child_reader(chunked, suffix):
    if suffix not in chunked:
        pytest.skip(f"{suffix} needs its extra")
    path = chunked[suffix]
    whole = hairvtk.load(path)
    assert len(strand_counts(path)) == whole.n_strands == 1000
    for n_chunks in CHUNKS:
        for k in range(n_chunks):
            groom, start, stop, n = load_chunk(path, k, n_chunks)
            assert (start, stop, n) == (k * 1000 // n_chunks, (k + 1) * 1000 // n_chunks, 1000)
            assert_same_groom(groom, subset(whole, start, stop))


# ---------------------------------------------------------------- what a worker holds


@pytest.fixture(scope="module")
def large_npz(tmp_path_factory):
    rng = np.random.default_rng(0)
    n, m = 20_000, 12
    path = tmp_path_factory.mktemp("large") / "large.npz"
    np.savez(path, points=rng.normal(size=(n * m, 3)).astype(np.float32),
             counts=np.full(n, m), radius=np.full(n, 0.01))
    return path


def _peak(function):
    import tracemalloc

    tracemalloc.start()
    try:
        out = function()
        return tracemalloc.get_traced_memory()[1], out
    finally:
        tracemalloc.stop()


def test_a_file_chunk_task_reads_its_strands_alone(large_npz, monkeypatch):
    """render FILE --workers: a chunk task neither loads the groom whole nor holds it."""
    from hairvtk.sweep import chunk_tasks, composite

    recipe = composite.GroomRecipe(path=str(large_npz), load={"samples_along": 20})
    whole_peak, whole = _peak(lambda: chunk_tasks.make_chunk(recipe, 0, 1))
    monkeypatch.setattr(composite.GroomRecipe, "groom", lambda self: pytest.fail("read all"))
    chunk_peak, chunk = _peak(lambda: chunk_tasks.make_chunk(recipe, 3, 8))
    assert (chunk["start"], chunk["stop"], chunk["n"]) == (7500, 10000, 20000)
    assert_same_groom(chunk["groom"], subset(whole["groom"], 7500, 10000))
    # an eighth of the strands and the counts (the whole read in chunks: over a half of the whole)
    assert chunk_peak < 0.35 * whole_peak


def test_a_file_with_modifiers_or_a_named_base_is_still_read_whole(large_npz, monkeypatch):
    """A modifier stack works on the whole groom (clumps, the longest strand), and a named base
    is fitted to all the roots: those chunks read the file whole, as before."""
    import sys

    from hairvtk.sweep import chunk_tasks, composite

    monkeypatch.setattr(sys.modules["hairvtk.io.load"], "load_chunk",
                        lambda *a, **k: pytest.fail("read in part"))
    for recipe in (composite.GroomRecipe(path=str(large_npz), modifiers=(
            {"type": "cut", "fraction": 0.5},)),
            composite.GroomRecipe(path=str(large_npz), load={"base": "plane"})):
        chunk = chunk_tasks.make_chunk(recipe, 1, 2)
        assert (chunk["start"], chunk["stop"], chunk["n"]) == (10000, 20000, 20000)


def _abc_archive(path):
    """Cubic B-splines with widths, then linear curves under a moved Xform (read whole, cut)."""
    import imath
    from alembic3d import Abc, AbcGeom

    rng = np.random.default_rng(11)

    def write():
        archive = Abc.OArchive(str(path), asOgawa=True)
        moved = AbcGeom.OXform(archive.getTop(), "moved")
        matrix = imath.M44d()
        matrix.setTranslation(imath.V3d(1.0, 2.0, 3.0))
        sample = AbcGeom.XformSample()
        sample.setMatrix(matrix)
        moved.getSchema().set(sample)
        for parent, name, kind, basis, n in (
                (archive.getTop(), "cubic", AbcGeom.CurveType.kCubic,
                 AbcGeom.BasisType.kBsplineBasis, 9),
                (moved, "linear", AbcGeom.CurveType.kLinear, AbcGeom.BasisType.kNoBasis, 8)):
            counts = rng.integers(4, 8, n).astype(np.int32)
            points = rng.normal(size=(int(counts.sum()), 3)).astype(np.float32)
            positions = imath.V3fArray(len(points))
            np.asarray(positions)[:] = points
            numbers = imath.IntArray(n)
            np.asarray(numbers)[:] = counts
            widths = imath.FloatArray(len(points))
            np.asarray(widths)[:] = rng.uniform(0.01, 0.03, len(points))
            schema = AbcGeom.OCurves(parent, name).getSchema()
            schema.set(AbcGeom.OCurvesSchemaSample(
                positions, numbers, kind, AbcGeom.CurvePeriodicity.kNonPeriodic,
                AbcGeom.OFloatGeomParamSample(widths, AbcGeom.GeometryScope.kVertexScope),
                AbcGeom.OV2fGeomParamSample(), AbcGeom.ON3fGeomParamSample(), basis))

    write()  # the archive is written when its last object goes
    return path


def test_alembic_objects_read_in_part_in_process(tmp_path):
    """A cubic object (evaluated, then cut) and a moved linear one (read whole, then cut)."""
    pytest.importorskip("alembic3d")
    from hairvtk.io.alembic_read import read_abc_counts, read_abc_curves

    path = _abc_archive(tmp_path / "hair.abc")
    whole = read_abc_curves(path, isolate=False)
    assert whole.metadata["objects"] == ["/moved/linear", "/cubic"] and whole.n_strands == 17
    assert np.array_equal(read_abc_counts(path, isolate=False), whole.counts)
    for span in spans(17) + [(17, 17), (9, 9), (0, 0)]:
        assert_same_arrays(read_abc_curves(path, isolate=False, span=span), whole.span(*span))
