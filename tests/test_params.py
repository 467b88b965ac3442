"""HairParams validation, JSON round trip, the memory guard, grow across the parameter space."""

import json
import tracemalloc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hairvtk import HairParams, MemoryLimitError, ParamError, estimate_bytes, grow
from hairvtk.groom.memory import bytes_per_strand

NAN, INF = float("nan"), float("inf")

BAD = [
    # (field, value, message fragment)
    ("base", "cube", "base must be one of"),
    ("base", "", "base must be one of"),
    ("base", 3, "base must be one of"),
    ("base", "/no/such/mesh.stl", "base must be one of"),
    ("style", "wild", "style must be one of"),
    ("style", None, "style must be one of"),
    ("twist", "spiral", "twist must be one of"),
    ("rings", "square", "rings must be one of"),
    ("roots", "random", "roots must be one of"),
    ("clusters", 0, "clusters must be an integer >= 1, got 0"),
    ("clusters", -5, "clusters must be an integer >= 1, got -5"),
    ("clusters", 2.5, "clusters must be an integer, got 2.5"),
    ("clusters", "10", "clusters must be an integer, got '10'"),
    ("clusters", True, "clusters must be an integer, got True"),
    ("clusters", 10**12, "clusters must be an integer <= 1000000000"),
    ("clusters", NAN, "clusters must be an integer, got nan"),
    ("strands_per_cluster", 0, "strands_per_cluster must be an integer >= 1, got 0"),
    ("strands_per_cluster", INF, "strands_per_cluster must be an integer, got inf"),
    ("parts", 0, "parts must be an integer >= 1, got 0"),
    ("parts", -1, "parts must be an integer >= 1, got -1"),
    ("parts", 1.5, "parts must be an integer, got 1.5"),
    ("length_range", 0.0, "length_range must be > 0.0, got 0.0"),
    ("length_range", -40.0, "length_range must be > 0.0, got -40.0"),
    ("length_range", NAN, "length_range must be finite, got nan"),
    ("length_range", INF, "length_range must be finite, got inf"),
    ("length_range", "long", "length_range must be a number, got 'long'"),
    ("rest_angle_range", -1.0, "rest_angle_range must be >= 0.0, got -1.0"),
    ("rest_angle_range", NAN, "rest_angle_range must be finite, got nan"),
    ("seed", -1, "seed must be an integer >= 0, got -1"),
    ("seed", 1.25, "seed must be an integer, got 1.25"),
    ("thickness", 0.0, "thickness must be > 0.0, got 0.0"),
    ("thickness", -1.0, "thickness must be > 0.0, got -1.0"),
    ("taper", 1.0, "taper must be < 1.0, got 1.0"),
    ("taper", -0.1, "taper must be >= 0.0, got -0.1"),
    ("density_map", "/no/such.png", "density_map must be an existing image file"),
    ("density_map", 5, "density_map must be an image path, got 5"),
    ("base_size", 0.0, "base_size must be > 0.0, got 0.0"),
    ("base_size", INF, "base_size must be finite, got inf"),
    ("minor_radius", -2.0, "minor_radius must be > 0.0, got -2.0"),
    ("base_resolution", 2, "base_resolution must be an integer >= 3, got 2"),
    ("base_resolution", 10**6, "base_resolution must be an integer <= 4096"),
    ("samples_along", 1, "samples_along must be an integer >= 3, got 1"),
    ("samples_around", 0, "samples_around must be an integer >= 3, got 0"),
    ("max_memory", 0, "max_memory must be > 0.0, got 0.0"),
    ("max_memory", NAN, "max_memory must be finite, got nan"),
]


@pytest.mark.parametrize("field, value, message", BAD, ids=[f"{f}={v!r}" for f, v, _ in BAD])
def test_bad_values_name_the_field_and_value(field, value, message):
    with pytest.raises(ParamError) as info:
        HairParams(**{field: value})
    text = str(info.value)
    assert message in text
    assert "\n" not in text
    assert isinstance(info.value, ValueError)


def test_torus_minor_radius_must_fit():
    with pytest.raises(ParamError, match="minor_radius must be < base_size = 100.0, got 120.0"):
        HairParams(base="torus", minor_radius=120.0)


def test_unknown_field_and_bad_json():
    with pytest.raises(ParamError, match="unknown parameter 'colour'"):
        HairParams.from_dict({"colour": "red"})
    with pytest.raises(ParamError, match="not valid JSON"):
        HairParams.from_json("{nope")
    with pytest.raises(ParamError, match="must be a JSON object"):
        HairParams.from_json("[1, 2]")
    with pytest.raises(TypeError):
        HairParams(clusters=3).replace(colour="red")


def test_dict_and_json_round_trip():
    p = HairParams(base="torus", style="combed", clusters=7, taper=0.3, seed=11, minor_radius=30.0)
    assert HairParams.from_dict(p.to_dict()) == p
    assert HairParams.from_json(p.to_json()) == p
    assert json.loads(p.to_json())["style"] == "combed"


def test_frozen_and_normalised():
    p = HairParams(clusters=3.0, length_range=5)
    assert p.clusters == 3 and isinstance(p.clusters, int)
    assert isinstance(p.length_range, float)
    with pytest.raises(AttributeError):
        p.clusters = 4


def test_grow_rejects_non_params():
    with pytest.raises(TypeError, match="params must be a HairParams, got dict"):
        grow({"clusters": 3})


def test_memory_estimate_is_close_to_the_real_arrays():
    p = HairParams(clusters=10, strands_per_cluster=20, parts=6)
    g = grow(p)
    mesh = g.surface
    real = sum(mesh.point_data[k].nbytes for k in mesh.point_data.keys()) + mesh.points.nbytes
    real += mesh.GetStrips().GetConnectivityArray().GetNumberOfValues() * 4
    assert 0.9 < p.n_strands * bytes_per_strand(p) / real < 1.2
    assert estimate_bytes(p) >= real


@pytest.mark.parametrize("changes", [
    dict(clusters=10**9),
    dict(clusters=10**5, strands_per_cluster=10**4),
    dict(parts=10**9, clusters=1, strands_per_cluster=1),
    dict(samples_along=4096, samples_around=4096, clusters=10**4),
])
def test_memory_guard_refuses_before_allocating(changes):
    """The guard answers from the parameters alone: refusing allocates next to nothing
    (a few MB at most, against the GiB these grooms would need)."""
    tracemalloc.start()
    try:
        with pytest.raises(MemoryLimitError) as info:
            grow(HairParams(**changes))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 16 * 2**20, peak
    text = str(info.value)
    assert "GiB" in text and "max_memory" in text and "--max-memory" in text


def test_memory_guard_limit_is_configurable():
    p = HairParams(clusters=4, strands_per_cluster=5, parts=4, max_memory=1000)
    with pytest.raises(MemoryLimitError, match="over the limit"):
        grow(p)
    assert grow(p.replace(max_memory=1e9)).n_strands == 20


# long hair on a small base is drawn here on purpose
@pytest.mark.filterwarnings("ignore:hair up to")
@settings(max_examples=25, deadline=None)
@given(
    base=st.sampled_from(["plane", "sphere", "torus"]),
    style=st.sampled_from(["messy", "combed"]),
    twist=st.sampled_from(["frame", "paper"]),
    rings=st.sampled_from(["aligned", "translate"]),
    roots=st.sampled_from(["area", "vertex"]),
    clusters=st.integers(1, 6),
    per=st.integers(1, 6),
    parts=st.integers(1, 12),
    length=st.floats(1e-3, 500.0),
    rest=st.floats(0.0, 500.0),
    thickness=st.floats(1e-3, 20.0),
    taper=st.floats(0.0, 0.95),
    seed=st.integers(0, 2**32),
)
def test_grow_across_the_parameter_space(base, style, twist, rings, roots, clusters, per, parts,
                                         length, rest, thickness, taper, seed):
    p = HairParams(base=base, style=style, twist=twist, rings=rings, roots=roots, clusters=clusters,
                   strands_per_cluster=per, parts=parts, length_range=length,
                   rest_angle_range=rest, thickness=thickness, taper=taper, seed=seed,
                   samples_along=5, samples_around=6)
    g = grow(p)
    assert g.n_strands == clusters * per
    assert g.ring_centers.shape == (clusters * per, parts + 1, 3)
    for array in (g.points, g.normals, g.ring_centers, g.spines, g.directions):
        assert np.all(np.isfinite(array))
    np.testing.assert_array_equal(g.ring_centers[:, 0], g.roots)
    # rooted on the base: plane y = 0, sphere radius, torus tube
    size = g.shape.size
    if base == "plane":
        assert np.all(g.roots[:, 1] == 0)
    elif base == "sphere":
        assert np.allclose(np.linalg.norm(g.roots, axis=1), size, atol=1e-9 * size)
    else:
        rho = np.hypot(g.roots[:, 0], g.roots[:, 1])
        assert np.allclose(np.hypot(rho - size, g.roots[:, 2]), 0.4 * size, atol=1e-9 * size)
