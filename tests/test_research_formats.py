"""The research formats: CT2Hair's ``.bin`` (read) and AMD TressFX 4's ``.tfx`` (read, written).

Files are written here from the published layouts (CT2Hair's ``save_bin_strands``:
an int32 strand count, per strand an int32 point count and rows of 7 float32;
TressFX's ``TressFXTFXFileHeader``: a float version, uint32 strand and vertex counts,
five uint32 array offsets, 32 reserved words, float4 positions), one value at a time
with ``struct``, independently of hairvtk's readers and writer.
"""

import json
import struct
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hairvtk import MemoryLimitError
from hairvtk.cli import main
from hairvtk.io import HairArrays, HairFormatError, HairFormatWarning, convert, load, read_curves
from hairvtk.io.convert import save_curves
from hairvtk.io.ct2hair import read_ct2hair_arrays
from hairvtk.io.tressfx import read_tfx_arrays, resample_strands, write_tfx

# ---------------------------------------------------------------- the published layouts


def ct2hair_bytes(strands) -> bytes:
    """CT2Hair's layout, as its ``save_bin_strands`` writes it: one ``struct.pack`` per value."""
    out = [struct.pack("<i", len(strands))]
    for rows in strands:
        out.append(struct.pack("<i", len(rows)))
        for row in rows:
            out.extend(struct.pack("<f", float(value)) for value in row)
    return b"".join(out)


def ct2hair_strands(counts, seed=0, *, directions=True):
    rng = np.random.default_rng(seed)
    strands = []
    for count in counts:
        rows = np.zeros((count, 7), np.float32)
        rows[:, :3] = rng.normal(size=(count, 3))
        if directions:
            rows[:, 3:6] = rng.normal(size=(count, 3))
            rows[:, 6] = rng.integers(0, 5, size=count)
        strands.append(rows)
    return strands


def tfx_bytes(positions, *, version=4.0, strand_uv=None, thickness=None, vertex_uv=None,
              vertex_color=None, offset=160, header_vertices=None) -> bytes:
    """TressFX 4's layout: the header field by field, then the arrays after it in its order."""
    n_strands, n = positions.shape[:2]
    arrays = [("positions", positions), ("strand_uv", strand_uv), ("vertex_uv", vertex_uv),
              ("thickness", thickness), ("vertex_color", vertex_color)]
    offsets, blocks, at = [], [], offset
    for _, values in arrays:
        if values is None:
            offsets.append(0)
            continue
        data = b"".join(struct.pack("<f", float(v)) for v in np.ravel(values))
        data += bytes(-len(data) % 8)
        offsets.append(at)
        blocks.append(data)
        at += len(data)
    header = struct.pack("<f", version) + struct.pack("<I", n_strands)
    header += struct.pack("<I", n if header_vertices is None else header_vertices)
    header += b"".join(struct.pack("<I", o) for o in offsets) + bytes(4 * 32)
    assert len(header) == 160
    return header + bytes(offset - 160) + b"".join(blocks)


def tfx_positions(n_strands, n, seed=0):
    rng = np.random.default_rng(seed)
    positions = np.ones((n_strands, n, 4), np.float32)
    positions[..., :3] = np.cumsum(rng.normal(size=(n_strands, n, 3)), axis=1)
    positions[:, :2, 3] = 0.0
    return positions


def interp_reference(points, counts, n):
    """Each strand resampled to ``n`` points evenly along its length, one strand at a time."""
    out, start = [], 0
    for count in counts:
        strand = np.asarray(points[start:start + count], dtype=np.float64)
        start += count
        if count == n:
            out.append(strand)
            continue
        along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(strand, axis=0), axis=1))])
        wanted = np.linspace(0.0, along[-1], n)
        out.append(np.column_stack([np.interp(wanted, along, strand[:, i]) for i in range(3)]))
    return np.array(out)


def one_line_naming(error, path):
    return str(path) in str(error) and "\n" not in str(error)


# ---------------------------------------------------------------- CT2Hair .bin


def test_ct2hair_reads_the_published_layout(tmp_path):
    strands = ct2hair_strands([3, 8, 2, 40])
    path = tmp_path / "s.bin"
    path.write_bytes(ct2hair_bytes(strands))
    arrays, info = read_ct2hair_arrays(path)
    rows = np.concatenate(strands)
    np.testing.assert_array_equal(arrays["counts"], [3, 8, 2, 40])
    np.testing.assert_array_equal(arrays["points"], rows[:, :3])
    np.testing.assert_array_equal(arrays["orientation"], rows[:, 3:6])
    np.testing.assert_array_equal(arrays["label"], rows[:, 6])
    assert info == {"n_strands_in_file": 4, "skipped_nonfinite": 0, "trailing_bytes": 0}
    groom = load(path)
    assert groom.n_strands == 4 and groom.metadata["format"] == "CT2Hair .bin"
    np.testing.assert_array_equal(groom.strands.point_data["label"], rows[:, 6])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 30), min_size=0, max_size=25), st.integers(0, 2**32 - 1),
       st.booleans())
def test_ct2hair_any_counts_with_or_without_directions(tmp_path_factory, counts, seed, directions):
    """CT2Hair writes zeros where it has no directions and a label 0.0: words that look like
    point counts, so the headers are found by the chain through the whole file."""
    strands = ct2hair_strands(counts, seed, directions=directions)
    path = tmp_path_factory.mktemp("ct2hair") / "p.bin"
    path.write_bytes(ct2hair_bytes(strands))
    hair = read_curves(path)
    keep = [rows for rows in strands if len(rows) >= 2]
    np.testing.assert_array_equal(hair.counts, [len(rows) for rows in keep])
    expected = np.concatenate(keep)[:, :3] if keep else np.empty((0, 3), np.float32)
    np.testing.assert_array_equal(hair.points, expected)
    assert hair.metadata.get("skipped_roots", 0) == sum(len(rows) == 1 for rows in strands)


def test_ct2hair_skips_strands_with_nan_as_its_reader_does(tmp_path):
    strands = ct2hair_strands([4, 5, 6])
    strands[1][2, 0] = np.nan  # a position
    strands[2][0, 4] = np.inf  # a direction
    path = tmp_path / "n.bin"
    path.write_bytes(ct2hair_bytes(strands))
    with pytest.warns(HairFormatWarning, match="skipping 2 of the 3 strands"):
        arrays, info = read_ct2hair_arrays(path)
    np.testing.assert_array_equal(arrays["points"], strands[0][:, :3])
    assert info["skipped_nonfinite"] == 2


def test_ct2hair_every_truncation_is_an_error(tmp_path):
    data = ct2hair_bytes(ct2hair_strands([2, 3, 4]))
    cut = tmp_path / "cut.bin"
    for size in range(len(data)):
        cut.write_bytes(data[:size])
        with pytest.raises(HairFormatError, match="truncated") as info:
            read_ct2hair_arrays(cut)
        assert one_line_naming(info.value, cut)


@pytest.mark.parametrize("patch_at, value, match", [
    (0, -5, "negative strand count -5"),
    (0, 1000, "truncated: the count says 1000 strands"),
    (4, -1, "strand 0 has point count -1"),
    (4 + 4 + 2 * 28, 2**30, "strand 1 has point count 1073741824"),
])
def test_ct2hair_bad_counts(tmp_path, patch_at, value, match):
    data = bytearray(ct2hair_bytes(ct2hair_strands([2, 3])))
    struct.pack_into("<i", data, patch_at, value)
    path = tmp_path / "s.bin"
    path.write_bytes(bytes(data))
    with pytest.raises(HairFormatError, match=match) as info:
        read_ct2hair_arrays(path)
    assert "is not a valid .bin file" in str(info.value)


def test_ct2hair_trailing_bytes_are_a_warning(tmp_path):
    path = tmp_path / "t.bin"
    path.write_bytes(ct2hair_bytes(ct2hair_strands([2, 2])) + b"\1\2\3")
    with pytest.warns(HairFormatWarning, match="3 trailing bytes"):
        arrays, info = read_ct2hair_arrays(path)
    assert arrays["counts"].tolist() == [2, 2] and info["trailing_bytes"] == 3


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 4 + 3 * 4 + 9 * 28 - 1), st.integers(0, 255)),
                min_size=1, max_size=6))
def test_ct2hair_random_corruption(tmp_path_factory, flips):
    """Damage gives one line naming the file, or strands consistent with the file's counts."""
    data = bytearray(ct2hair_bytes(ct2hair_strands([2, 3, 4])))
    for offset, byte in flips:
        data[offset] = byte
    path = tmp_path_factory.mktemp("binfuzz") / "f.bin"
    path.write_bytes(bytes(data))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HairFormatWarning)
            arrays, info = read_ct2hair_arrays(path)
    except HairFormatError as error:
        assert one_line_naming(error, path)
        return
    assert info["n_strands_in_file"] == struct.unpack_from("<i", data, 0)[0]
    assert int(arrays["counts"].sum()) == len(arrays["points"]) == len(arrays["label"])
    assert np.isfinite(arrays["points"]).all() and np.isfinite(arrays["orientation"]).all()


def test_ct2hair_is_read_not_written(tmp_path):
    path = tmp_path / "s.bin"
    path.write_bytes(ct2hair_bytes(ct2hair_strands([3, 3])))
    with pytest.raises(ValueError, match="must end in one of"):
        convert(path, tmp_path / "back.bin")
    assert not (tmp_path / "back.bin").exists()


# ---------------------------------------------------------------- TressFX .tfx


def test_tfx_reads_the_published_layout(tmp_path):
    rng = np.random.default_rng(3)
    positions = tfx_positions(5, 16)
    strand_uv, thickness = rng.random((5, 2)), rng.random(5) + 0.5
    vertex_uv, vertex_color = rng.random((5, 16, 2)), rng.random((5, 16, 4))
    path = tmp_path / "h.tfx"
    path.write_bytes(tfx_bytes(positions, strand_uv=strand_uv, thickness=thickness,
                               vertex_uv=vertex_uv, vertex_color=vertex_color))
    arrays, header = read_tfx_arrays(path)
    assert header["version"] == 4.0 and header["n_strands"] == 5
    assert header["vertices_per_strand"] == 16 and header["offsets"]["positions"] == 160
    np.testing.assert_array_equal(arrays["counts"], [16] * 5)
    np.testing.assert_array_equal(arrays["points"], positions[..., :3].reshape(-1, 3))
    np.testing.assert_array_equal(arrays["inverse_mass"], positions[..., 3].reshape(-1))
    np.testing.assert_array_equal(arrays["strand_uv"], strand_uv.astype(np.float32))
    np.testing.assert_array_equal(arrays["thickness"], thickness.astype(np.float32))
    np.testing.assert_array_equal(arrays["vertex_uv"], vertex_uv.reshape(-1, 2).astype(np.float32))
    np.testing.assert_array_equal(arrays["vertex_color"],
                                  vertex_color.reshape(-1, 4).astype(np.float32))
    groom = load(path)  # the file's colour and alpha: the groom's own colour and opacity
    np.testing.assert_allclose(groom.color, vertex_color.reshape(-1, 4)[:, :3], atol=1e-6)
    np.testing.assert_allclose(groom.opacity, vertex_color.reshape(-1, 4)[:, 3], atol=1e-6)
    assert groom.metadata["format"] == "TressFX .tfx"


def test_tfx_written_header_is_the_published_one(tmp_path):
    points = np.column_stack([np.arange(20.0), np.zeros(20), np.zeros(20)])
    path = write_tfx(tmp_path / "w.tfx", points, [8, 12], vertices_per_strand=8,
                     strand_uv=np.zeros((2, 2)), thickness=np.ones(2))
    data = path.read_bytes()
    version, n_strands, n = struct.unpack_from("<fII", data, 0)
    offsets = struct.unpack_from("<5I", data, 12)
    assert (version, n_strands, n) == (4.0, 2, 8)
    assert offsets[0] == 160 and offsets[2] == 0 and offsets[4] == 0  # no vertex UVs, colours
    assert offsets[1] == 160 + 2 * 8 * 16 and offsets[3] == offsets[1] + 2 * 8
    assert all(o % 8 == 0 for o in offsets)
    assert struct.unpack_from("<32I", data, 32) == (0,) * 32
    w = np.frombuffer(data, "<f4", count=2 * 8 * 4, offset=160).reshape(2, 8, 4)[..., 3]
    np.testing.assert_array_equal(w, [[0, 0, 1, 1, 1, 1, 1, 1]] * 2)  # the roots held
    assert len(data) == offsets[3] + 8  # two floats of thickness, padded to 8 bytes


@pytest.mark.parametrize("n", [4, 8, 16, 32, 64])
def test_tfx_writing_resamples_evenly_along_each_strand(tmp_path, n):
    rng = np.random.default_rng(n)
    counts = np.array([2, 5, n, 17, 70, 3])
    points = np.cumsum(rng.normal(size=(counts.sum(), 3)), axis=0)
    points[7:10] = points[6]  # a strand with zero-length edges
    path = write_tfx(tmp_path / "r.tfx", points, counts, vertices_per_strand=n)
    arrays, header = read_tfx_arrays(path)
    assert header["vertices_per_strand"] == n
    expected = interp_reference(points, counts, n)
    np.testing.assert_allclose(arrays["points"].reshape(-1, n, 3), expected, rtol=1e-6, atol=1e-5)
    np.testing.assert_array_equal(arrays["points"].reshape(-1, n, 3)[2],
                                  points[7:7 + n].astype(np.float32))  # n points: as they are


def test_tfx_round_trip_through_hairvtk(tmp_path):
    """A file written by the published layout, loaded, converted to .npz and back to .tfx: the
    same points and arrays, exactly; and a .hair file's strands through .tfx."""
    rng = np.random.default_rng(8)
    positions = tfx_positions(7, 32, seed=2)
    source = tmp_path / "a.tfx"
    source.write_bytes(tfx_bytes(positions, strand_uv=rng.random((7, 2)),
                                 vertex_color=rng.random((7, 32, 4))))
    first, _ = read_tfx_arrays(source)
    back, _ = read_tfx_arrays(convert(convert(source, tmp_path / "b.npz"), tmp_path / "c.tfx"))
    for key in ("points", "inverse_mass", "strand_uv", "vertex_color"):
        np.testing.assert_array_equal(back[key], first[key])
    groom = load(tmp_path / "c.tfx")
    np.testing.assert_array_equal(groom.strands.points, positions[..., :3].reshape(-1, 3))

    counts = np.array([4, 9, 40])
    points = np.cumsum(rng.normal(size=(counts.sum(), 3)), axis=0).astype(np.float32)
    hair = save_curves(HairArrays(points, counts, 0.1, {}, {}, {}), tmp_path / "d.hair")
    tfx = convert(hair, tmp_path / "d.tfx", vertices_per_strand=16)
    np.testing.assert_allclose(read_curves(tfx).points.reshape(-1, 16, 3),
                               interp_reference(points, counts, 16), rtol=1e-6, atol=1e-5)


def test_resample_strands_keeps_the_ends_and_spacing():
    rng = np.random.default_rng(5)
    counts = rng.integers(2, 40, size=50)
    points = np.cumsum(rng.normal(size=(counts.sum(), 3)), axis=0)
    out, (values,) = resample_strands(points, counts, 16, [points[:, :1] * 2])
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    np.testing.assert_allclose(out[:, 0], points[starts])
    np.testing.assert_allclose(out[:, -1], points[starts + counts - 1])
    np.testing.assert_allclose(values[..., 0], 2 * out[..., 0])  # values interpolated alike
    np.testing.assert_allclose(out, interp_reference(points, counts, 16), atol=1e-9)


@pytest.mark.parametrize("change, match", [
    (dict(version=3.0), "version 3: hairvtk reads TressFX 4 files"),
    (dict(version=float("nan")), "version nan"),
    (dict(header_vertices=12), "12 vertices per strand: TressFX needs a power of two"),
    (dict(header_vertices=128), "128 vertices per strand"),
])
def test_tfx_bad_headers(tmp_path, change, match):
    path = tmp_path / "b.tfx"
    path.write_bytes(tfx_bytes(tfx_positions(2, 8), **change))
    with pytest.raises(HairFormatError, match=match) as info:
        read_tfx_arrays(path)
    assert one_line_naming(info.value, path)


@pytest.mark.parametrize("field, value, match", [
    (12, 0, "offset of vertex positions is 0"),
    (12, 100, "positions start at byte 100, inside the 160-byte header"),
    (12, 10**6, "truncated: its positions"),
    (16, 10**6, "truncated: its strand uv"),
    (28, 8, "vertex color start at byte 8"),
    (4, 2**31, "truncated: its positions for 2147483648 strands"),
])
def test_tfx_bad_offsets_and_counts(tmp_path, field, value, match):
    data = bytearray(tfx_bytes(tfx_positions(2, 8), strand_uv=np.zeros((2, 2))))
    struct.pack_into("<I", data, field, value)
    path = tmp_path / "o.tfx"
    path.write_bytes(bytes(data))
    with pytest.raises(HairFormatError, match=match):
        read_tfx_arrays(path)


def test_tfx_non_finite_values(tmp_path):
    positions = tfx_positions(3, 4)
    positions[1, 2, 1] = np.nan
    path = tmp_path / "nan.tfx"
    path.write_bytes(tfx_bytes(positions))
    with pytest.raises(HairFormatError, match=r"positions of vertex 6 is not finite"):
        read_tfx_arrays(path)
    color = np.zeros((3, 4, 4))
    color[2, 0, 0] = np.inf
    path.write_bytes(tfx_bytes(tfx_positions(3, 4), vertex_color=color))
    with pytest.raises(HairFormatError, match=r"vertex color of vertex 8 is not finite"):
        read_tfx_arrays(path)


def test_tfx_every_truncation_is_an_error(tmp_path):
    data = tfx_bytes(tfx_positions(2, 4), strand_uv=np.zeros((2, 2)), thickness=np.ones(2))
    cut = tmp_path / "cut.tfx"
    for size in range(len(data) - 4):  # the last 4 bytes are the thickness's padding
        cut.write_bytes(data[:size])
        with pytest.raises(HairFormatError, match="truncated") as info:
            read_tfx_arrays(cut)
        assert one_line_naming(info.value, cut)


def test_tfx_trailing_bytes_and_empty_files(tmp_path):
    path = tmp_path / "t.tfx"
    path.write_bytes(tfx_bytes(tfx_positions(2, 4)) + bytes(5))
    with pytest.warns(HairFormatWarning, match="ignoring 5 bytes"):
        read_tfx_arrays(path)
    empty = write_tfx(tmp_path / "e.tfx", np.empty((0, 3)), np.empty(0, np.int64))
    assert load(empty).n_strands == 0


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 160 + 2 * 4 * 16 + 16 - 1), st.integers(0, 255)),
                min_size=1, max_size=6))
def test_tfx_random_corruption(tmp_path_factory, flips):
    """Damage gives one line naming the file, or strands consistent with the header."""
    data = bytearray(tfx_bytes(tfx_positions(2, 4), strand_uv=np.zeros((2, 2))))
    for offset, byte in flips:
        data[offset] = byte
    path = tmp_path_factory.mktemp("tfxfuzz") / "f.tfx"
    path.write_bytes(bytes(data))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HairFormatWarning)
            arrays, _ = read_tfx_arrays(path, max_memory=1 << 20)
    except (HairFormatError, MemoryLimitError) as error:
        assert one_line_naming(error, path)
        return
    n_strands, n = struct.unpack_from("<II", data, 4)
    assert arrays["points"].shape == (n_strands * n, 3) and n in (4, 8, 16, 32, 64)
    assert np.isfinite(arrays["points"]).all()


@pytest.mark.parametrize("kwargs, match", [
    (dict(vertices_per_strand=30), "power of two from 4 to 64"),
    (dict(vertices_per_strand=2), "power of two from 4 to 64"),
    (dict(counts=[1, 5]), "counts must be >= 2"),
    (dict(counts=[2, 3]), "counts add up to 5 points, got 6"),
    (dict(points=np.full((6, 3), np.nan)), "points must be finite"),
    (dict(vertex_color=np.zeros((5, 4))), r"vertex_color must have shape \(6, 4\)"),
    (dict(strand_uv=np.zeros(2)), r"strand_uv must have shape \(2, 2\)"),
])
def test_tfx_writer_rejects_bad_input_and_leaves_nothing(tmp_path, kwargs, match):
    arguments = dict(points=np.zeros((6, 3)), counts=[3, 3])
    arguments.update(kwargs)
    with pytest.raises(ValueError, match=match):
        write_tfx(tmp_path / "x.tfx", arguments.pop("points"), arguments.pop("counts"), **arguments)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix", [".bin", ".tfx"])
def test_memory_guard_refuses_before_allocating(tmp_path, suffix):
    path = tmp_path / f"m{suffix}"
    path.write_bytes(ct2hair_bytes(ct2hair_strands([3, 4])) if suffix == ".bin"
                     else tfx_bytes(tfx_positions(3, 8)))
    with pytest.raises(MemoryLimitError, match="over the memory limit") as info:
        read_curves(path, max_memory=64)
    assert str(path) in str(info.value)


# ---------------------------------------------------------------- the command line


@pytest.fixture
def research_files(tmp_path):
    binary = tmp_path / "scan.bin"
    binary.write_bytes(ct2hair_bytes(ct2hair_strands([6, 9, 12, 1])))
    tfx = tmp_path / "game.tfx"
    tfx.write_bytes(tfx_bytes(tfx_positions(4, 16)))
    return binary, tfx


def test_cli_compare_takes_both(tmp_path, research_files, capsys):
    """A .tfx file against its own strands as .npz, and a .bin file against itself: 1, 1, 1."""
    binary, tfx = research_files
    copy = convert(tfx, tmp_path / "copy.npz")
    for a, b in ((tfx, copy), (binary, binary)):
        assert main(["compare", str(a), str(b), "--scale-a", "1", "--scale-b", "1", "--json"]) == 0
        scores = json.loads(capsys.readouterr().out)["scores"]
        assert all(row[key] == 1.0 for row in scores for key in ("precision", "recall", "f1"))
    assert main(["compare", str(tfx), str(binary)]) == 2  # files without units need a scale
    assert "--scale-a" in capsys.readouterr().err


def test_cli_stats_and_convert_take_both(tmp_path, research_files, capsys):
    binary, tfx = research_files
    assert main(["stats", str(binary), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["n_strands"] == 3  # the one-point strand skipped
    assert main(["stats", str(tfx), str(binary)]) == 0
    assert "n_strands" in capsys.readouterr().out
    out = tmp_path / "scan.tfx"
    assert main(["convert", str(binary), str(out), "--vertices-per-strand", "8"]) == 0
    assert read_tfx_arrays(out)[1]["vertices_per_strand"] == 8
    assert main(["convert", str(tfx), str(tmp_path / "game.vtp")]) == 0
    np.testing.assert_array_equal(read_curves(tmp_path / "game.vtp").points,
                                  tfx_positions(4, 16)[..., :3].reshape(-1, 3))
    assert main(["convert", str(binary), str(tmp_path / "default.tfx")]) == 0
    assert read_tfx_arrays(tmp_path / "default.tfx")[1]["vertices_per_strand"] == 32


@pytest.mark.parametrize("argv, match", [
    (["stats", "{damaged_bin}"], "is not a valid .bin file"),
    (["stats", "{damaged_tfx}"], "is not a valid .tfx file"),
    (["convert", "{damaged_tfx}", "{tmp}/out.tfx"], "is not a valid .tfx file"),
    (["convert", "{tfx}", "{tmp}/out.bin"], "must end in one of"),
    (["convert", "{tfx}", "{tmp}/out.tfx", "--vertices-per-strand", "30"],
     "--vertices-per-strand must be a power of two from 4 to 64"),
    (["convert", "{tfx}", "{tmp}/out.tfx", "--vertices-per-strand", "x"],
     "--vertices-per-strand"),
    (["convert", "{tfx}", "{tmp}/out.vtp", "--vertices-per-strand", "16"],
     "--vertices-per-strand applies to a .tfx output"),
])
def test_cli_errors_are_one_line_and_leave_nothing(tmp_path, research_files, capsys, argv, match):
    binary, tfx = research_files
    damaged_bin = tmp_path / "damaged.bin"
    damaged_bin.write_bytes(binary.read_bytes()[:-3])
    damaged_tfx = tmp_path / "damaged.tfx"
    damaged_tfx.write_bytes(tfx.read_bytes()[:300])
    values = {"damaged_bin": damaged_bin, "damaged_tfx": damaged_tfx, "tfx": tfx, "tmp": tmp_path}
    before = set(tmp_path.iterdir())
    assert main([a.format(**values) for a in argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("hairvtk: error: ") and err.count("\n") == 1 and match in err
    assert set(tmp_path.iterdir()) == before
