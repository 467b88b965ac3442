"""hairvtk.load and the readers: .data, .npz, VTK polylines; damaged files; the memory guard."""

import struct
import tracemalloc
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import hairvtk
from hairvtk import Groom, MemoryLimitError, grow
from hairvtk.io import HairArrays, HairFormatError, HairFormatWarning, load, read_curves
from hairvtk.io.convert import curves_of_groom, save_curves
from hairvtk.io.hair import write_hair
from hairvtk.io.load import DEFAULT_RADIUS_FRACTION
from hairvtk.io.salon import MAX_POINTS, read_salon_arrays, strand_headers, write_salon
from hairvtk.io.vtk_lines import read_polylines


def small_curves(seed=1):
    rng = np.random.default_rng(seed)
    counts = np.array([2, 3, 4])
    points = rng.normal(size=(9, 3)).astype(np.float32)
    return HairArrays(points, counts, np.linspace(0.1, 0.2, 9), {},
                      {"cluster_id": np.array([0, 1, 2], np.int32)}, {})


def same_strands(read, expected):
    return (np.array_equal(read.counts, expected.counts)
            and np.array_equal(read.points, expected.points))


# ---------------------------------------------------------------- USC-HairSalon .data


def test_salon_layout_is_the_published_one(tmp_path):
    points = np.arange(18, dtype=np.float32).reshape(6, 3)
    path = write_salon(tmp_path / "s.data", points, [1, 2, 3])
    data = path.read_bytes()
    assert struct.unpack_from("<i", data, 0)[0] == 3
    assert struct.unpack_from("<i", data, 4)[0] == 1
    assert struct.unpack_from("<3f", data, 8) == (0.0, 1.0, 2.0)
    assert struct.unpack_from("<i", data, 20)[0] == 2
    assert len(data) == 4 + 3 * 4 + 6 * 12


def test_salon_skips_roots_without_hair_and_counts_them(tmp_path):
    rng = np.random.default_rng(0)
    counts = np.array([100, 1, 1, 100, 1, 50])
    points = rng.normal(size=(counts.sum(), 3))
    path = write_salon(tmp_path / "s.data", points, counts)
    arrays, info = read_salon_arrays(path)
    np.testing.assert_array_equal(arrays["counts"], [100, 100, 50])
    keep = np.repeat(counts > 1, counts)
    np.testing.assert_array_equal(arrays["points"], points[keep].astype(np.float32))
    assert info["skipped_roots"] == 3 and info["n_strands_in_file"] == 6
    groom = load(path)
    assert groom.n_strands == 3 and groom.metadata["skipped_roots"] == 3


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(1, 40), min_size=0, max_size=30), st.integers(0, 2**32 - 1),
       st.floats(0, 1))
def test_salon_round_trip_property(tmp_path_factory, counts, seed, zeros):
    """Any counts, with coordinates that are exactly 0.0 (the slow, general path) or not."""
    counts = np.array(counts, dtype=np.int64)
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(int(counts.sum()), 3)).astype(np.float32)
    points[rng.random(points.shape) < zeros] = 0.0
    path = write_salon(tmp_path_factory.mktemp("salon") / "p.data", points, counts)
    arrays, info = read_salon_arrays(path)
    keep = counts >= 2
    np.testing.assert_array_equal(arrays["counts"], counts[keep])
    np.testing.assert_array_equal(arrays["points"], points[np.repeat(keep, counts)])
    assert info["skipped_roots"] == int((counts == 1).sum())


def test_strand_headers_fast_and_general_paths_agree():
    rng = np.random.default_rng(4)
    counts = rng.integers(1, 9, size=200)
    words = []
    for count in counts:
        words.append(count)
        words.extend(rng.integers(1 << 30, 1 << 31, size=3 * count))
    words = np.array(words, dtype="<i4")
    expected = np.concatenate([[0], np.cumsum(1 + 3 * counts)])
    np.testing.assert_array_equal(strand_headers(words, len(counts)), expected)
    words[1::7] = 0  # zeros among the coordinates: candidates that are not headers
    words[expected[:-1]] = counts
    np.testing.assert_array_equal(strand_headers(words, len(counts)), expected)


def test_salon_every_truncation_is_an_error(tmp_path):
    points = np.random.default_rng(2).normal(size=(9, 3))
    data = write_salon(tmp_path / "s.data", points, [2, 3, 4]).read_bytes()
    cut = tmp_path / "cut.data"
    for size in range(len(data)):
        cut.write_bytes(data[:size])
        with pytest.raises(HairFormatError, match="truncated") as info:
            read_salon_arrays(cut)
        assert str(cut) in str(info.value) and "\n" not in str(info.value)


def test_salon_trailing_bytes_are_a_warning(tmp_path):
    path = write_salon(tmp_path / "s.data", np.ones((4, 3)), [2, 2])
    path.write_bytes(path.read_bytes() + b"\1\2\3")
    with pytest.warns(HairFormatWarning, match="3 trailing bytes"):
        arrays, info = read_salon_arrays(path)
    assert arrays["counts"].tolist() == [2, 2] and info["trailing_bytes"] == 3


@pytest.mark.parametrize("patch_at, value, match", [
    (0, -5, "negative strand count -5"),
    (0, 1000, "truncated: the count says 1000 strands"),
    (4, -1, "strand 0 has point count -1"),
    (4 + 4 + 24, 2**30, "strand 1 has point count 1073741824"),
    (4 + 4 + 24, 7, "truncated"),
])
def test_salon_bad_counts(tmp_path, patch_at, value, match):
    path = write_salon(tmp_path / "s.data", np.ones((5, 3)), [2, 3])
    data = bytearray(path.read_bytes())
    struct.pack_into("<i", data, patch_at, value)
    path.write_bytes(bytes(data))
    with pytest.raises(HairFormatError, match=match):
        read_salon_arrays(path)


def test_salon_nan_point(tmp_path):
    points = np.ones((5, 3))
    points[3, 1] = np.nan
    path = tmp_path / "n.data"
    words = np.concatenate([[2, 2], np.ones(6), [3], np.ones(9)]).astype("<i4")
    words.view("<f4")[[2, 3, 4, 5, 6, 7]] = 1.0
    words.view("<f4")[9:18] = points[2:].ravel()
    path.write_bytes(words.tobytes())
    with pytest.raises(HairFormatError, match=r"point 3 \(strand 1\) is not finite"):
        read_salon_arrays(path)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 4 + 4 * 3 + 9 * 12 - 1), st.integers(0, 255)),
                min_size=1, max_size=6))
def test_salon_random_corruption(tmp_path_factory, flips):
    """Damage gives one line naming the file, or strands consistent with the file's own counts."""
    folder = tmp_path_factory.mktemp("salonfuzz")
    path = write_salon(folder / "f.data", np.random.default_rng(0).normal(size=(9, 3)), [2, 3, 4])
    data = bytearray(path.read_bytes())
    for offset, byte in flips:
        data[offset] = byte
    path.write_bytes(bytes(data))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HairFormatWarning)
            arrays, info = read_salon_arrays(path)
    except HairFormatError as error:
        assert str(path) in str(error) and "\n" not in str(error)
        return
    assert info["n_strands_in_file"] == struct.unpack_from("<i", data, 0)[0]
    assert int(arrays["counts"].sum()) == len(arrays["points"])
    assert np.isfinite(arrays["points"]).all()


def test_salon_write_rejects_bad_input(tmp_path):
    with pytest.raises(ValueError, match="counts add up to 5 points, got 4"):
        write_salon(tmp_path / "a.data", np.zeros((4, 3)), [2, 3])
    with pytest.raises(ValueError, match=rf"counts must be in \[1, {MAX_POINTS}\]"):
        write_salon(tmp_path / "a.data", np.zeros((4, 3)), [0, 4])
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- .npz


def test_npz_round_trip_with_attributes(tmp_path):
    hair = small_curves()
    hair.point_data["s"] = np.linspace(0, 1, 9)
    path = save_curves(hair, tmp_path / "h.npz")
    read = read_curves(path)
    assert same_strands(read, hair)
    np.testing.assert_array_equal(read.radius, hair.radius)
    np.testing.assert_array_equal(read.curve_data["cluster_id"], [0, 1, 2])
    np.testing.assert_array_equal(read.point_data["s"], hair.point_data["s"])


@pytest.mark.parametrize("arrays, match", [
    (dict(points=np.zeros((4, 3))), "no counts array"),
    (dict(points=np.zeros((4, 2)), counts=[4]), r"points must be a \(n_points, 3\)"),
    (dict(points=np.zeros((4, 3)), counts=[2, 3]), "counts add up to 5 points"),
    (dict(points=np.zeros((4, 3)), counts=[2.0, 2.0]), "counts must be a 1-D integer array"),
    (dict(points=np.full((4, 3), np.nan), counts=[4]), "points of point 0 is not finite"),
    (dict(points=np.zeros((4, 3)), counts=[4], radius=-1.0), "radius must be > 0"),
    (dict(points=np.zeros((4, 3)), counts=[4], radius=np.ones(3)), "radius must be a number"),
])
def test_npz_errors(tmp_path, arrays, match):
    path = tmp_path / "bad.npz"
    np.savez(path, **arrays)
    with pytest.raises(HairFormatError, match=match) as info:
        load(path)
    assert str(path) in str(info.value)


def test_npz_refuses_pickles(tmp_path):
    path = tmp_path / "p.npz"
    np.savez(path, points=np.zeros((2, 3)), counts=np.array([2]),
             extra=np.array([{"a": 1}], dtype=object))
    with pytest.raises(HairFormatError, match="not a valid hair .npz"):
        read_curves(path)


# ---------------------------------------------------------------- VTK polylines


@pytest.mark.parametrize("suffix", [".vtp", ".vtk"])
def test_polylines_round_trip(tmp_path, suffix):
    hair = small_curves()
    read = read_curves(save_curves(hair, tmp_path / f"h{suffix}"))
    assert same_strands(read, hair)
    np.testing.assert_allclose(read.radius, hair.radius)
    np.testing.assert_array_equal(read.curve_data["cluster_id"], [0, 1, 2])


def test_a_mesh_without_lines_is_not_hair(tmp_path):
    import pyvista as pv

    path = tmp_path / "sphere.vtp"
    pv.Sphere().save(path)
    with pytest.raises(HairFormatError, match="no line cells"):
        load(path)


@pytest.mark.parametrize("suffix", [".vtp", ".vtk"])
def test_polylines_every_truncation(tmp_path, suffix, capfd):
    """Every prefix: one line naming the file, or (a legacy file cut at a section boundary,
    which is itself a valid file) exactly the strands before the cut."""
    hair = small_curves()
    data = save_curves(hair, tmp_path / f"h{suffix}").read_bytes()
    cut = tmp_path / f"cut{suffix}"
    read_ok = 0
    for size in range(len(data)):
        cut.write_bytes(data[:size])
        try:
            read = read_polylines(cut)
        except HairFormatError as error:
            assert str(cut) in str(error) and "\n" not in str(error)
            continue
        read_ok += 1
        assert same_strands(read, hair)
        if suffix == ".vtp":  # cut in the closing tags, after every array: all of it
            np.testing.assert_allclose(read.radius, hair.radius)
            np.testing.assert_array_equal(read.curve_data["cluster_id"], [0, 1, 2])
    assert read_ok < len(data) // 20
    assert capfd.readouterr().err == ""  # VTK's own messages do not leak to stderr


def test_legacy_vtk_random_corruption_in_a_child_process(tmp_path):
    """VTK's legacy reader crashes (SIGSEGV) on some damaged headers: it runs in a child."""
    data = bytearray(save_curves(small_curves(), tmp_path / "h.vtk").read_bytes())
    data[22] = 3  # '# vtk DataFile Version\x035.1': a crash in VTK when read in-process
    path = tmp_path / "damaged.vtk"
    path.write_bytes(bytes(data))
    with pytest.raises(HairFormatError) as info:
        read_curves(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)
    rng = np.random.default_rng(5)
    for _ in range(4):
        damaged = bytearray(save_curves(small_curves(), tmp_path / "h.vtk").read_bytes())
        for offset in rng.integers(0, len(damaged), size=3):
            damaged[offset] = rng.integers(256)
        path.write_bytes(bytes(damaged))
        try:
            read = read_curves(path)
        except HairFormatError as error:
            assert str(path) in str(error)
        else:
            assert int(read.counts.sum()) == len(read.points)


# ---------------------------------------------------------------- load()


def test_load_is_exported():
    assert hairvtk.load is load


def test_load_hair_file_radius_and_attributes(tmp_path):
    rng = np.random.default_rng(3)
    points = rng.normal(size=(12, 3))
    thickness = rng.random(12) + 0.1
    transparency = rng.random(12)
    path = write_hair(tmp_path / "a.hair", points, counts=[5, 7], thickness=thickness,
                      transparency=transparency, info="two strands")
    groom = load(path)
    assert isinstance(groom, Groom) and groom.n_strands == 2
    np.testing.assert_allclose(groom.radius, thickness.astype(np.float32))
    assert groom.metadata["radius_source"] == "file" and groom.metadata["info"] == "two strands"
    # the file's transparency is the groom's opacity (tests/test_file_colors.py)
    np.testing.assert_allclose(groom.opacity, 1 - transparency.astype(np.float32), rtol=1e-6)
    assert groom.shape is None and groom.base is None
    given = load(path, radius=0.5)
    np.testing.assert_allclose(given.radius, 0.5)
    assert given.metadata["radius_source"] == "given"


def test_load_default_radius_is_a_fraction_of_the_size(tmp_path):
    points = np.array([[0, 0, 0], [0, 3, 0], [4, 0, 0], [4, 3, 0.0]])
    groom = load(write_salon(tmp_path / "a.data", points, [2, 2]))
    np.testing.assert_allclose(groom.radius, 5 * DEFAULT_RADIUS_FRACTION)
    assert "default" in groom.metadata["radius_source"]


def test_one_radius_is_not_stored_per_point(tmp_path):
    rng = np.random.default_rng(5)
    path = write_hair(tmp_path / "a.hair", rng.normal(size=(4, 6, 3)))  # the default thickness
    groom = load(path)
    radius = groom.strands.point_data["radius"]
    assert radius.shape == (24,) and radius.strides == (0,)  # a view of one number
    np.testing.assert_array_equal(groom.radius, groom.metadata["radius"])
    stored = Groom.from_curves(groom.strands.points, groom.strands.counts,
                               radius=groom.metadata["radius"])
    np.testing.assert_array_equal(groom.spine_radius, stored.spine_radius)


def test_keep_points_false_draws_the_same_groom_from_its_control_points(tmp_path):
    groom = grow(base="sphere", clusters=4, strands_per_cluster=5, parts=6, seed=2)
    path = save_curves(curves_of_groom(groom), tmp_path / "g.hair")
    kept, drawn = load(path), load(path, keep_points=False)
    assert drawn.strands.points is drawn.control_points  # one array of points
    np.testing.assert_array_equal(drawn.control_points, kept.control_points)
    np.testing.assert_array_equal(drawn.spines, kept.spines)
    np.testing.assert_array_equal(drawn.tangents, kept.tangents)
    np.testing.assert_array_equal(drawn.roots, kept.roots)
    np.testing.assert_array_equal(drawn.directions, kept.directions)
    np.testing.assert_array_equal(drawn.radius, kept.radius)
    assert drawn.describe() == kept.describe()
    np.testing.assert_array_equal(drawn.tessellate().points, kept.tessellate().points)
    unchanged = load(path, through_points=False, keep_points=False)
    np.testing.assert_array_equal(unchanged.strands.points, kept.strands.points)


def test_keep_points_false_keeps_the_render_memory_down(tmp_path):
    """The points a drawn groom holds: the control points only (not the file's points too)."""
    rng = np.random.default_rng(1)
    path = write_hair(tmp_path / "a.hair", rng.normal(size=(2000, 10, 3)).cumsum(axis=1))
    sizes = {}
    for keep in (True, False):
        tracemalloc.start()
        groom = load(path, keep_points=keep)
        groom.control_points
        sizes[keep] = tracemalloc.get_traced_memory()[0]
        tracemalloc.stop()
        del groom
    points = 2000 * 10 * 3 * 8
    assert sizes[True] - sizes[False] > 0.9 * points
    assert sizes[False] < 1.3 * points  # and the roots, directions, offsets


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
def test_load_with_a_base(tmp_path, base):
    groom = grow(base=base, clusters=3, strands_per_cluster=3, parts=4)
    path = save_curves(curves_of_groom(groom), tmp_path / "g.npz")
    loaded = load(path, base=base, through_points=False)
    assert loaded.base_kind == base and loaded.base is not None
    np.testing.assert_allclose(loaded.spines, groom.spines, atol=1e-3)


def test_load_empty_hair_file(tmp_path):
    path = write_hair(tmp_path / "e.hair", np.zeros((0, 3)), counts=np.zeros(0, int))
    groom = load(path)
    assert groom.n_strands == 0


@pytest.mark.parametrize("name, match", [
    ("hair.txt", "unknown suffix '.txt'"),
    ("missing.hair", "no such file"),
    ("noext", "unknown suffix '\\(none\\)'"),
])
def test_load_bad_paths(tmp_path, name, match):
    path = tmp_path / name
    if name != "missing.hair":
        path.write_text("x")
    with pytest.raises(HairFormatError, match=match):
        load(path)


def test_load_refuses_a_folder(tmp_path):
    folder = tmp_path / "dir.hair"
    folder.mkdir()
    with pytest.raises(HairFormatError, match="not a file"):
        load(folder)


@pytest.mark.parametrize("suffix", [".hair", ".data", ".npz", ".vtp"])
def test_memory_guard_refuses_before_allocating(tmp_path, suffix):
    hair = small_curves()
    path = save_curves(hair, tmp_path / f"h{suffix}")
    with pytest.raises(MemoryLimitError, match="over the memory limit") as info:
        read_curves(path, max_memory=64)
    assert str(path) in str(info.value)


def test_memory_guard_on_a_huge_header(tmp_path):
    """A .hair header claiming 2^32 - 1 points in a 200-byte file: refused, nothing allocated."""
    path = write_hair(tmp_path / "h.hair", np.zeros((1, 2, 3)))
    data = bytearray(path.read_bytes())
    struct.pack_into("<II", data, 4, 1, 2**32 - 1)
    struct.pack_into("<I", data, 16, 2**32 - 2)
    path.write_bytes(bytes(data) + bytes(100))
    tracemalloc.start()
    with pytest.raises(HairFormatError, match="truncated"):
        read_curves(path)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 1 << 20
    with pytest.raises(MemoryLimitError):
        from hairvtk.io.arrays import check_read_memory

        check_read_memory(path, 2.0**50)


def test_zero_thickness_is_an_error_naming_the_file(tmp_path):
    path = write_hair(tmp_path / "flat.hair", np.zeros((1, 3, 3)) + np.arange(3)[:, None],
                      thickness=0.0)
    with pytest.raises(HairFormatError, match="radius must be > 0") as info:
        load(path)
    assert str(path) in str(info.value)
    assert load(path, radius=0.1).n_strands == 1  # a radius given replaces the file's


def test_damaged_appended_headers_are_refused_before_vtk_reads(tmp_path):
    """VTK trusts an appended array's offset and block header: a flipped byte there made it
    count blocks that are not in the file (22 s to refuse a 3 kB file)."""
    import re

    data = save_curves(small_curves(), tmp_path / "h.vtp").read_bytes()
    last = list(re.finditer(rb'offset="(\d+)"', data))[-1]
    bad_offset = data[:last.end(1) - 1] + b"v" + data[last.end(1):]
    (tmp_path / "offset.vtp").write_bytes(bad_offset)
    with pytest.raises(HairFormatError, match="offset is not a whole number") as info:
        read_curves(tmp_path / "offset.vtp")
    assert "offset.vtp" in str(info.value) and "\n" not in str(info.value)

    start = data.index(b"_", data.index(b"<AppendedData")) + 1  # the first array's header
    blocks = data[:start] + struct.pack("<I", 2**28) + data[start + 4:]
    (tmp_path / "blocks.vtp").write_bytes(blocks)
    with pytest.raises(HairFormatError, match="268435456 compressed blocks"):
        read_curves(tmp_path / "blocks.vtp")
    sizes = data[:start + 12] + struct.pack("<I", 2**31) + data[start + 16:]
    (tmp_path / "sizes.vtp").write_bytes(sizes)
    with pytest.raises(HairFormatError, match="compressed blocks hold"):
        read_curves(tmp_path / "sizes.vtp")


@pytest.mark.parametrize("suffix", [".npz", ".vtp"])
def test_random_corruption_in_process_readers(tmp_path, suffix):
    """Seeded byte flips: one line naming the file, or strands consistent with themselves."""
    data = save_curves(small_curves(), tmp_path / f"h{suffix}").read_bytes()
    rng = np.random.default_rng(17)
    path = tmp_path / f"damaged{suffix}"
    for _ in range(150):
        damaged = bytearray(data)
        for offset in rng.integers(0, len(data), size=rng.integers(1, 6)):
            damaged[offset] = rng.integers(256)
        path.write_bytes(bytes(damaged))
        try:
            read = read_curves(path)
        except HairFormatError as error:
            assert str(path) in str(error) and "\n" not in str(error)
        else:
            assert int(read.counts.sum()) == len(read.points)
            assert np.isfinite(read.points).all()
