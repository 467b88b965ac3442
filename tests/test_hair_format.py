"""Cem Yuksel's .hair format: round trips, and clear errors for every kind of damaged file."""

import struct
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hairvtk import HairParams, grow
from hairvtk.io import (
    HairFormatError,
    HairFormatWarning,
    export,
    read_hair,
    read_hair_arrays,
    write_hair,
)
from hairvtk.io.hair import HAIR_HEADER

HEADER = 128


def full_file(tmp_path, name="full.hair"):
    """3 hairs of 1, 2 and 4 points with every optional array: 358 bytes."""
    rng = np.random.default_rng(7)
    segments = np.array([0, 1, 3])
    n = int(segments.sum()) + 3
    path = write_hair(tmp_path / name, rng.normal(size=(n, 3)), segments=segments,
                      thickness=rng.random(n) + 0.5, transparency=rng.random(n),
                      color=rng.random((n, 3)), info="three hairs")
    return path, n


def patch(path, offset, fmt, *values):
    data = bytearray(path.read_bytes())
    struct.pack_into(fmt, data, offset, *values)
    path.write_bytes(bytes(data))
    return path


def test_header_is_128_bytes_little_endian(tmp_path):
    assert HAIR_HEADER.size == HEADER
    path = write_hair(tmp_path / "a.hair", np.zeros((2, 3, 3)), thickness=0.25, info="hello")
    data = path.read_bytes()
    assert data[:4] == b"HAIR"
    n_hairs, n_points, flags, default_segments = struct.unpack_from("<4I", data, 4)
    assert (n_hairs, n_points, flags, default_segments) == (2, 6, 0b10, 2)
    assert struct.unpack_from("<f", data, 20)[0] == 0.25
    assert data[40:45] == b"hello" and data[45] == 0
    assert len(data) == HEADER + 6 * 12


def test_round_trip_with_every_array(tmp_path):
    rng = np.random.default_rng(3)
    segments = np.array([2, 0, 5, 1])
    n = int(segments.sum()) + len(segments)
    points, thickness = rng.normal(size=(n, 3)), rng.random(n)
    transparency, color = rng.random(n), rng.random((n, 3))
    path = write_hair(tmp_path / "r.hair", points, segments=segments, thickness=thickness,
                      transparency=transparency, color=color, info="round trip")
    mesh = read_hair(path)
    assert mesh.n_lines == 4 and mesh.n_points == n
    np.testing.assert_allclose(mesh.points, points.astype(np.float32))
    np.testing.assert_allclose(mesh.point_data["thickness"], thickness.astype(np.float32))
    np.testing.assert_allclose(mesh.point_data["transparency"], transparency.astype(np.float32))
    np.testing.assert_allclose(mesh.point_data["color"], color.astype(np.float32))
    np.testing.assert_array_equal(mesh.point_data["strand_id"],
                                  np.repeat(np.arange(4), segments + 1))
    assert mesh.field_data["info"][0] == "round trip"
    lengths = np.diff(mesh.lines_offsets if hasattr(mesh, "lines_offsets") else
                      _offsets(mesh.lines))
    np.testing.assert_array_equal(lengths, segments + 1)


def _offsets(lines):
    offsets, i = [0], 0
    while i < len(lines):
        offsets.append(offsets[-1] + lines[i])
        i += lines[i] + 1
    return np.array(offsets)


def test_defaults_without_arrays(tmp_path):
    path = write_hair(tmp_path / "d.hair", np.ones((5, 4, 3)), thickness=0.5, transparency=0.25,
                      color=(0.1, 0.2, 0.3))
    mesh = read_hair(path)
    assert set(mesh.point_data.keys()) == {"strand_id"}
    assert mesh.field_data["default_thickness"][0] == 0.5
    assert mesh.field_data["default_transparency"][0] == 0.25
    assert mesh.field_data["default_segments"][0] == 3
    np.testing.assert_allclose(mesh.field_data["default_color"], [0.1, 0.2, 0.3], rtol=1e-6)
    assert mesh.n_lines == 5 and mesh.n_points == 20


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(0, 6), min_size=1, max_size=12), st.integers(0, 2**32 - 1),
       st.booleans())
def test_round_trip_property(tmp_path_factory, segments, seed, with_thickness):
    segments = np.array(segments)
    n = int(segments.sum()) + len(segments)
    rng = np.random.default_rng(seed)
    points = rng.uniform(-1e3, 1e3, size=(n, 3))
    path = tmp_path_factory.mktemp("prop") / "p.hair"
    write_hair(path, points, segments=segments, thickness=rng.random(n) if with_thickness else 2.0)
    arrays, header = read_hair_arrays(path)
    np.testing.assert_array_equal(arrays["counts"], segments + 1)
    np.testing.assert_array_equal(arrays["points"], points.astype(np.float32))
    assert (arrays["thickness"] is not None) == with_thickness
    assert header["n_hairs"] == len(segments) and header["n_points"] == n


def test_groom_export_round_trip(tmp_path):
    groom = grow(HairParams(clusters=3, strands_per_cluster=4, parts=5, seed=11, taper=0.5))
    mesh = read_hair(export(groom, tmp_path / "g.hair"))
    assert mesh.n_lines == groom.n_strands == 12
    np.testing.assert_allclose(mesh.points, groom.spines.reshape(-1, 3), rtol=1e-6, atol=1e-4)
    thickness = mesh.point_data["thickness"].reshape(12, -1)
    assert thickness[:, 0] == pytest.approx(1.0) and thickness[:, -1] == pytest.approx(0.5)
    assert np.all(np.diff(thickness, axis=1) < 0)  # the taper shrinks it monotonically
    assert "seed=11" in mesh.field_data["info"][0]


def test_groom_export_without_taper_uses_default_thickness(tmp_path):
    groom = grow(HairParams(clusters=2, strands_per_cluster=2, parts=3, thickness=2.5))
    mesh = read_hair(export(groom, tmp_path / "g.hair"))
    assert "thickness" not in mesh.point_data
    assert mesh.field_data["default_thickness"][0] == 2.5


# ---------------------------------------------------------------- damaged files


def test_every_truncation_is_an_error(tmp_path):
    path, _ = full_file(tmp_path)
    data = path.read_bytes()
    assert len(data) == HEADER + 3 * 2 + 7 * (12 + 4 + 4 + 12)
    cut = tmp_path / "cut.hair"
    for size in range(len(data)):  # every prefix, through every section
        cut.write_bytes(data[:size])
        with pytest.raises(HairFormatError, match="truncated") as info:
            read_hair(cut)
        assert str(cut) in str(info.value)


def test_trailing_bytes_are_a_warning(tmp_path):
    """cyHairFile stops reading after the last array: so do we, and say so."""
    path, n = full_file(tmp_path)
    path.write_bytes(path.read_bytes() + b"\0extra")
    with pytest.warns(HairFormatWarning, match="ignoring 6 trailing bytes"):
        arrays, header = read_hair_arrays(path)
    assert header["trailing_bytes"] == 6 and len(arrays["points"]) == n


@pytest.mark.parametrize("signature", [b"HAIQ", b"hair", b"\0\0\0\0", b"RIAH"])
def test_bad_signature(tmp_path, signature):
    path, _ = full_file(tmp_path)
    patch(path, 0, "4s", signature)
    with pytest.raises(HairFormatError, match="signature") as info:
        read_hair(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("n_hairs, n_points", [(2**32 - 1, 7), (3, 2**32 - 1),
                                               (2**32 - 1, 2**32 - 1),
                                               (4, 7), (2, 7), (3, 8), (3, 6)])
def test_counts_inconsistent_with_file_size(tmp_path, n_hairs, n_points):
    path, _ = full_file(tmp_path)
    patch(path, 4, "<II", n_hairs, n_points)
    with pytest.raises(HairFormatError, match="truncated|adds up|cannot make") as info:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HairFormatWarning)
            read_hair(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("flags", [0, 0b10, 0b11111])
def test_zero_hairs_is_a_valid_empty_file(tmp_path, flags):
    path = tmp_path / "zero.hair"
    path.write_bytes(HAIR_HEADER.pack(b"HAIR", 0, 0, flags, 0, 1.0, 0.0, 0, 0, 0, b""))
    arrays, header = read_hair_arrays(path)
    assert header["n_hairs"] == 0 and arrays["points"].shape == (0, 3)
    assert arrays["counts"].shape == (0,)
    assert read_hair(path).n_points == 0


def test_write_and_read_an_empty_file(tmp_path):
    path = write_hair(tmp_path / "empty.hair", np.zeros((0, 3)), counts=np.zeros(0, int))
    arrays, header = read_hair_arrays(path)
    assert header["n_hairs"] == 0 and len(path.read_bytes()) == HEADER


def test_fewer_points_than_hairs(tmp_path):
    path = tmp_path / "few.hair"
    path.write_bytes(HAIR_HEADER.pack(b"HAIR", 3, 2, 0b10, 0, 1.0, 0.0, 0, 0, 0, b"")
                     + np.zeros(6, "<f4").tobytes())
    with pytest.raises(HairFormatError, match="2 points cannot make 3 hairs"):
        read_hair(path)


def test_segments_do_not_add_up(tmp_path):
    path, _ = full_file(tmp_path)
    patch(path, HEADER + 2, "<H", 2)  # second hair: 2 segments instead of 1
    with pytest.raises(HairFormatError, match="segments array adds up to 8 points"):
        read_hair(path)


def test_default_segments_do_not_match_points(tmp_path):
    path = write_hair(tmp_path / "d.hair", np.zeros((4, 3, 3)))
    patch(path, 16, "<I", 3)
    with pytest.raises(HairFormatError, match="default segments need 16 points"):
        read_hair(path)


def test_no_points_flag(tmp_path):
    path, _ = full_file(tmp_path)
    patch(path, 12, "<I", 0b11101)
    with pytest.raises(HairFormatError, match="no points array"):
        read_hair(path)


def test_unknown_flag_bits_are_a_warning(tmp_path):
    """cyHairFile reads the arrays it knows and ignores other bits: so do we, and say so."""
    path, n = full_file(tmp_path)
    patch(path, 12, "<I", 0b11111 | 1 << 7)
    with pytest.warns(HairFormatWarning, match="unknown flag bits 0x80"):
        arrays, _ = read_hair_arrays(path)
    assert len(arrays["points"]) == n


# offsets in the 3-hair file: segments 128..134, points 134..218, thickness 218..246,
# transparency 246..274, colours 274..358
@pytest.mark.parametrize("offset, value, what", [
    (134 + 12 * 3 + 4, np.nan, "points of point 3"),
    (134, np.inf, "points of point 0"),
    (218 + 4 * 6, np.nan, "thickness of point 6"),
    (246 + 4 * 2, -np.inf, "transparency of point 2"),
    (274 + 12 * 5 + 8, np.nan, "color of point 5"),
])
def test_non_finite_values(tmp_path, offset, value, what):
    path, _ = full_file(tmp_path)
    patch(path, offset, "<f", value)
    with pytest.raises(HairFormatError, match=f"{what} is not finite"):
        read_hair(path)


def test_negative_thickness(tmp_path):
    path, _ = full_file(tmp_path)
    patch(path, 218 + 4, "<f", -1.0)
    with pytest.raises(HairFormatError, match="thickness of point 1 is negative"):
        read_hair(path)


def test_non_finite_header_default(tmp_path):
    path = write_hair(tmp_path / "d.hair", np.zeros((1, 2, 3)))
    patch(path, 20, "<f", np.nan)
    with pytest.raises(HairFormatError, match="default values are not finite"):
        read_hair(path)


def test_missing_file_and_folder(tmp_path):
    with pytest.raises(HairFormatError, match="cannot read .hair file"):
        read_hair(tmp_path / "missing.hair")
    with pytest.raises(HairFormatError, match="cannot read .hair file"):
        read_hair(tmp_path)


def test_not_a_hair_file(tmp_path):
    path = tmp_path / "text.hair"
    path.write_text("this is not a hair file at all " * 10)
    with pytest.raises(HairFormatError, match="signature"):
        read_hair(path)


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 357), st.integers(0, 255)), min_size=1, max_size=6))
def test_random_corruption_never_crashes(tmp_path_factory, flips):
    """Any damage gives HairFormatError or a read that is consistent with itself."""
    folder = tmp_path_factory.mktemp("fuzz")
    path, _ = full_file(folder)
    data = bytearray(path.read_bytes())
    for offset, byte in flips:
        data[offset] = byte
    path.write_bytes(bytes(data))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HairFormatWarning)
            mesh = read_hair(path)
    except HairFormatError as error:
        assert str(path) in str(error)
        return
    assert np.all(np.isfinite(mesh.points))
    assert mesh.n_lines == struct.unpack_from("<I", data, 4)[0]
    assert mesh.n_points == struct.unpack_from("<I", data, 8)[0]


# ---------------------------------------------------------------- writing bad input


@pytest.mark.parametrize("kwargs, match", [
    (dict(points=np.zeros((4, 3))), r"shape \(n_hairs, n_points_per_hair, 3\)"),
    (dict(points=np.full((1, 2, 3), np.nan)), "points must be finite"),
    (dict(points=np.zeros((5, 3)), segments=np.array([1, 1])), "segments add up to 4 points"),
    (dict(points=np.zeros((5, 3)), segments=np.array([1.0, 2.0])), "integer array"),
    (dict(points=np.zeros((5, 3)), segments=np.array([-1, 4])), r"\[0, 65535\]"),
    (dict(points=np.zeros((1, 2, 3)), thickness=np.array([1.0, np.nan])),
     "thickness must be finite"),
])
def test_write_hair_rejects_bad_input(tmp_path, kwargs, match):
    with pytest.raises(ValueError, match=match):
        write_hair(tmp_path / "bad.hair", **kwargs)
    assert list(tmp_path.iterdir()) == []
