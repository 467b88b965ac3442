"""Path-traced pictures through Mitsuba 3 (hairvtk.view.pbr, issue 23).

The quick set checks the numbers (curve conversion, the melanin mapping, the variant
choice, the option errors); the renders (small: 160 x 120 at 4 samples per pixel) run in
the full run only (tests/conftest.py, CLASSIFIED).
"""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hairvtk import HairParams, grow
from hairvtk.nurbs.cubic import (
    BASIS_MATRICES,
    BEZIER_TO_BSPLINE,
    evaluate_cubic,
    quadratic_to_cubic_bezier,
    quadratic_to_uniform_bspline,
)
from hairvtk.view import melanin as pigment
from hairvtk.view import pbr

mitsuba = pytest.importorskip("mitsuba")

#: A small groom dense enough that its outline is hair, not a few strands' edges.
SMALL = HairParams(base="sphere", clusters=20, strands_per_cluster=15, parts=6, thickness=2.5,
                   base_size=60.0, length_range=20.0, rest_angle_range=20.0, seed=3)
SIZE = (160, 120)


def _exact(control, counts, radius, samples):
    """The degree-2 centrelines (and radii) at ``samples`` even parameters per knot span."""
    data, cubic_counts = quadratic_to_cubic_bezier(np.column_stack([control, radius]), counts)
    xyz, _, r = evaluate_cubic(data[:, :3], cubic_counts, basis="bezier", wrap="nonperiodic",
                               samples_per_segment=samples, values=data[:, 3:])
    return xyz, r[:, 0], cubic_counts


def _cubic(points, radii, counts, samples):
    xyz, _, r = evaluate_cubic(points, counts, basis="bspline", wrap="nonperiodic",
                               samples_per_segment=samples, values=radii[:, None])
    return xyz, r[:, 0]


# ---------------------------------------------------------------- curves


def test_every_curve_is_within_one_percent_of_the_radius_of_the_centreline():
    groom = grow(SMALL.replace(clusters=4, strands_per_cluster=5), tessellate=False)
    t = np.linspace(0.0, 3.0, 14)  # and a smooth strand, which one fitted B-spline follows
    control = np.vstack([groom.control_points, np.column_stack([t * 10, np.sin(t) * 3, t])])
    counts = np.concatenate([groom.strands.counts, [14]])
    radius = np.concatenate([groom.radius, np.full(14, 0.8)])
    points, radii, n, strand, error = quadratic_to_uniform_bspline(control, counts, radius)
    assert (error <= 0.01).all() and (np.diff(strand) >= 0).all()
    assert sorted(set(strand.tolist())) == list(range(len(counts)))
    assert (n[strand == len(counts) - 1] > 4).all()  # the smooth one: one curve
    point_starts = np.concatenate([[0], np.cumsum(n)])
    starts = np.concatenate([[0], np.cumsum(counts)])
    samples = 8
    for i in range(len(counts)):
        own = slice(starts[i], starts[i + 1])
        want, want_r, _ = _exact(control[own], [counts[i]], radius[own], samples)
        curves = np.flatnonzero(strand == i)
        got, got_r = [], []
        for c in curves:
            rows = slice(point_starts[c], point_starts[c + 1])
            per = samples if len(curves) > 1 else samples * (counts[i] - 2) // (n[c] - 3)
            xyz, r = _cubic(points[rows], radii[rows], [n[c]], per)
            got.append(xyz if not got else xyz[1:])  # a span's start is the last one's end
            got_r.append(r if not got_r else r[1:])
        got, got_r = np.concatenate(got), np.concatenate(got_r)
        if len(curves) > 1:  # exact segments: the same curve at the same parameters
            off = np.linalg.norm(got - want, axis=1) + np.abs(got_r - want_r)
        else:  # one fitted curve: its distance from the exact one, as the fit measures it
            dense, dense_r, _ = _exact(control[own], [counts[i]], radius[own], 256)
            a, b = dense[:-1], dense[1:]
            ab = b - a
            u = np.clip(np.einsum("pnd,nd->pn", got[:, None] - a[None], ab)
                        / np.einsum("nd,nd->n", ab, ab), 0, 1)
            nearest = a[None] + u[..., None] * ab[None]
            distance = np.linalg.norm(got[:, None] - nearest, axis=2)
            j = distance.argmin(axis=1)
            near_r = dense_r[:-1][j] + u[np.arange(len(got)), j] * np.diff(dense_r)[j]
            off = distance.min(axis=1) + np.abs(got_r - near_r)
        assert off.max() <= 0.01 * radius[own].max() + 1e-9


@settings(max_examples=25, deadline=None)
@given(st.integers(3, 9), st.integers(0, 10_000))
def test_exact_segments_are_the_quadratic(k, seed):
    rng = np.random.default_rng(seed)
    control = np.cumsum(rng.normal(scale=5.0, size=(k, 3)), axis=0)
    radius = rng.uniform(0.5, 1.5, size=k)
    points, radii, n, strand, error = quadratic_to_uniform_bspline(control, [k], radius,
                                                                   tolerance=0.0)
    assert (n == 4).all() and len(n) == k - 2 and error[0] == 0.0
    got, got_r = _cubic(points, radii, n, 4)
    exact, exact_r, _ = _exact(control, [k], radius, 4)
    keep = np.ones(len(got), bool)
    keep[np.arange(1, k - 2) * 5 - 1] = False
    np.testing.assert_allclose(got[keep], exact, atol=1e-9 * np.abs(control).max())
    np.testing.assert_allclose(got_r[keep], exact_r, atol=1e-9)


def test_bezier_to_bspline_is_the_same_polynomial():
    bezier = np.random.default_rng(0).normal(size=(4, 3))
    t = np.linspace(0, 1, 7)
    powers = np.stack([t**3, t**2, t, np.ones_like(t)], 1)
    np.testing.assert_allclose(powers @ BASIS_MATRICES["bspline"] @ (BEZIER_TO_BSPLINE @ bezier),
                               powers @ BASIS_MATRICES["bezier"] @ bezier, atol=1e-12)


def test_curve_file_has_a_blank_line_between_curves(tmp_path):
    points = np.arange(15, dtype=float).reshape(5, 3)
    path = pbr.write_curves(tmp_path / "c.txt", points, np.full(5, 0.25), [2, 3])
    blocks = path.read_text().strip("\n").split("\n\n")
    assert [len(b.splitlines()) for b in blocks] == [2, 3]
    values = np.array([line.split() for b in blocks for line in b.splitlines()], float)
    np.testing.assert_allclose(values[:, :3], points)
    np.testing.assert_allclose(values[:, 3], 0.25)


# ---------------------------------------------------------------- colour -> melanin


_B = pigment.AZIMUTHAL_ROUGHNESS
_DENOMINATOR = 5.969 - 0.215 * _B + 2.532 * _B**2 - 10.73 * _B**3 + 5.574 * _B**4 + 0.245 * _B**5
#: The most blue absorption whose colour the mapping does not clip: linear blue 2e-4 (twice
#: sigma_a_from_color's floor); blue absorbs most, for either melanin.
_BLUE_LIMIT = (np.log(1 / 2e-4) / _DENOMINATOR) ** 2


@st.composite
def unclipped_melanins(draw):
    """Eumelanin and pheomelanin (each up to 3) whose colour is not clipped by the mapping."""
    eu_blue, pheo_blue = pigment.EUMELANIN_SIGMA_A[2], pigment.PHEOMELANIN_SIGMA_A[2]
    eumelanin = draw(st.floats(0.0, min(3.0, _BLUE_LIMIT / eu_blue)))
    room = max(0.0, _BLUE_LIMIT - eu_blue * eumelanin)
    return eumelanin, draw(st.floats(0.0, min(3.0, room / pheo_blue)))


@settings(max_examples=30, deadline=None)
@given(unclipped_melanins())
def test_melanin_mapping_recovers_the_melanin_that_made_the_colour(melanins):
    eumelanin, pheomelanin = melanins
    sigma = (eumelanin * np.array(pigment.EUMELANIN_SIGMA_A)
             + pheomelanin * np.array(pigment.PHEOMELANIN_SIGMA_A))
    linear = np.exp(-np.sqrt(sigma) * _DENOMINATOR)  # eq. 9 turned round
    assert linear.min() >= 2e-4 * (1 - 1e-9)  # inside what the mapping keeps
    got = pigment.melanin_from_color(pigment.linear_to_srgb(linear))
    np.testing.assert_allclose(got / pigment.MELANIN_SCALE, [eumelanin, pheomelanin], atol=2e-3)


def test_melanin_is_non_negative_darker_for_darker_hair_and_overridden():
    colors = np.array([[0.9, 0.8, 0.6], [0.48, 0.29, 0.17], [0.1, 0.08, 0.07], [0.0, 0.5, 1.0]])
    melanin = pigment.melanin_from_color(colors)
    assert (melanin >= 0).all()
    assert melanin[0].sum() < melanin[1].sum() < melanin[2].sum()
    over = pigment.melanin_from_color(colors[1], melanin=4.0)
    assert over.sum() == pytest.approx(4.0)
    assert over[1] / over.sum() == pytest.approx(melanin[1, 1] / melanin[1].sum())


@pytest.mark.parametrize("value", [-1.0, float("nan"), float("inf"), "1", True])
def test_bad_melanin_is_refused(value):
    with pytest.raises(ValueError, match="melanin must be a number >= 0"):
        pigment.check_melanin(value)


# ---------------------------------------------------------------- variants


def test_llvm_versions_from_file_names():
    assert pbr.llvm_version("/usr/lib/x86_64-linux-gnu/libLLVM-19.so") == 19
    assert pbr.llvm_version("/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1") == 19
    assert pbr.llvm_version("/usr/lib/llvm-17/lib/libLLVM.so") == 17
    assert pbr.llvm_version("libLLVM-15.so.1") == 15


def test_old_llvm_is_passed_over(monkeypatch, tmp_path):
    for name in ("libLLVM-15.so.1", "libLLVM-19.so"):
        (tmp_path / name).write_bytes(b"")
    monkeypatch.delenv("DRJIT_LIBLLVM_PATH", raising=False)
    monkeypatch.setattr(pbr, "LLVM_GLOBS", (str(tmp_path / "libLLVM*.so*"),))
    assert pbr.llvm_library() == str(tmp_path / "libLLVM-19.so")
    (tmp_path / "libLLVM-19.so").unlink()
    assert pbr.llvm_library() is None
    monkeypatch.setenv("DRJIT_LIBLLVM_PATH", "/somewhere/libLLVM.so")
    assert pbr.llvm_library() == "/somewhere/libLLVM.so"


def test_without_llvm_it_falls_back_to_scalar_in_one_line(monkeypatch, capsys):
    monkeypatch.delenv("DRJIT_LIBLLVM_PATH", raising=False)
    monkeypatch.setattr(pbr, "LLVM_GLOBS", ())
    monkeypatch.setattr(pbr, "_CHOSEN", {})
    assert pbr.choose_variant() == "scalar_rgb"
    assert pbr.choose_variant() == "scalar_rgb"  # told once
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "falling back" not in err and "scalar_rgb" in err
    assert "libllvm19" in err
    assert pbr.choose_variant("scalar_rgb") == "scalar_rgb"


def test_unknown_variant_and_engine_are_refused():
    with pytest.raises(ValueError, match="variant must be one of llvm_ad_rgb, scalar_rgb"):
        pbr.check_variant("cuda_ad_rgb")
    with pytest.raises(ValueError, match="engine must be one of vtk, mitsuba"):
        pbr.check_engine("cycles")
    with pytest.raises(ValueError, match="spp must be an integer >= 1, got 0"):
        pbr.check_spp(0)


def test_missing_mitsuba_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "mitsuba", None)
    with pytest.raises(pbr.PbrError, match=r"pip install 'hairvtk\[pbr\]'"):
        pbr.require()
    from hairvtk.cli import main

    assert main(["render", "--engine", "mitsuba", "-o", "x.png"]) == 2


# ---------------------------------------------------------------- the command line


@pytest.mark.parametrize("argv, message", [
    (["--engine", "mitsuba", "--spp", "0"], "--spp must be an integer >= 1, got 0"),
    (["--engine", "mitsuba", "--spp", "2.5"], "--spp must be an integer, got '2.5'"),
    (["--engine", "mitsuba", "--variant", "cuda_ad_rgb"],
     "--variant must be one of llvm_ad_rgb, scalar_rgb, got 'cuda_ad_rgb'"),
    (["--engine", "mitsuba", "--melanin", "-1"], "--melanin must be a number >= 0, got '-1'"),
    (["--engine", "cycles"], "--engine must be one of vtk, mitsuba, got 'cycles'"),
    (["--spp", "4"], "--spp applies to --engine mitsuba, not --engine vtk"),
    (["--engine", "mitsuba", "--wireframe"], "--wireframe applies to --engine vtk"),
])
def test_bad_values_are_one_line_exit_2_and_no_file(argv, message, tmp_path, capsys):
    from hairvtk.cli import main

    out = tmp_path / "x.png"
    assert main(["render", "--clusters", "2", "--strands-per-cluster", "2", *argv,
                 "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not out.exists()


def test_sweep_spec_render_options_take_the_engine():
    from hairvtk.sweep.spec import SpecError, load_spec

    spec = {"params": {"preset": "fig11", "clusters": 2, "strands_per_cluster": 2}, "seeds": 1}
    ok = load_spec({**spec, "render": {"engine": "mitsuba", "spp": 2, "window_size": [64, 48]}})
    assert ok.render["engine"] == "mitsuba" and ok.render["spp"] == 2
    for render, message in [({"engine": "mitsuba", "spp": 0}, "render: spp must be"),
                            ({"engine": "mitsuba", "variant": "x"}, "render: variant must be"),
                            ({"engine": "mitsuba", "melanin": -2}, "render: melanin must be"),
                            ({"spp": 4}, "render: spp applies to engine 'mitsuba'")]:
        with pytest.raises(SpecError, match=message):
            load_spec({**spec, "render": render})


# ---------------------------------------------------------------- pictures (full run)


def _mask(image):
    return np.abs(image.astype(float) - 255.0).sum(axis=2) > 24


@pytest.mark.parametrize("lod, camera", [("full", None), ("auto", (30.0, 10.0, 1.2))])
def test_mitsuba_silhouette_matches_vtk(lod, camera):
    from hairvtk.view import render

    groom = grow(SMALL)
    common = dict(window_size=SIZE, show_base=False, color="black", lod=lod, camera=camera)
    vtk = render(groom, **common)
    traced = render(groom, engine="mitsuba", spp=4, variant="scalar_rgb", **common)
    assert traced.shape == vtk.shape == (SIZE[1], SIZE[0], 3)
    a, b = _mask(vtk), _mask(traced)
    iou = (a & b).sum() / (a | b).sum()
    assert iou >= 0.9, iou


def test_mitsuba_render_writes_the_png_with_its_settings(tmp_path):
    from hairvtk.io import read_png_metadata
    from hairvtk.view import render

    out = tmp_path / "pbr.png"
    image = render(grow(SMALL), out, window_size=SIZE, engine="mitsuba", spp=4,
                   variant="scalar_rgb", melanin=0.3, color="blonde")
    meta = read_png_metadata(out)
    assert meta["hairvtk:engine"] == "mitsuba" and meta["hairvtk:variant"] == "scalar_rgb"
    assert meta["hairvtk:spp"] == "4" and meta["hairvtk:melanin"] == "0.3"
    assert json.loads(meta["hairvtk:camera"])["view_angle"] == pytest.approx(30.0)
    # the base is drawn in its colour under the hair
    assert image.shape == (SIZE[1], SIZE[0], 3) and _mask(image).mean() > 0.2


def test_ctrl_c_or_a_failure_leaves_no_file(tmp_path, monkeypatch):
    import mitsuba as mi

    from hairvtk.view import render

    real, calls = mi.render, []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(mi, "render", interrupted)
    out = tmp_path / "x.png"
    with pytest.raises(KeyboardInterrupt):
        render(grow(SMALL), out, window_size=(64, 48), engine="mitsuba", spp=16,
               variant="scalar_rgb")
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_llvm_variant_where_it_works():
    from hairvtk.view import render

    library = pbr.llvm_library()
    if library is None:
        pytest.skip("no LLVM >= 16 here (Debian: apt-get install libllvm19)")
    # an LLVM found must work (stderr says why not): a backend that fails is not a skip
    assert pbr.choose_variant() == "llvm_ad_rgb", f"the LLVM backend did not start with {library}"
    groom = grow(SMALL)
    common = dict(window_size=SIZE, show_base=False, color="black")
    llvm = render(groom, engine="mitsuba", spp=4, variant="llvm_ad_rgb", **common)
    a, b = _mask(llvm), _mask(render(groom, **common))
    assert (a & b).sum() / (a | b).sum() >= 0.9


def test_render_and_figures_commands_with_mitsuba(tmp_path, capsys):
    from hairvtk.cli import main

    out = tmp_path / "r.png"
    assert main(["render", "--preset", "fig13", "--clusters", "10", "--strands-per-cluster", "5",
                 "--engine", "mitsuba", "--spp", "2", "--variant", "scalar_rgb",
                 "--camera", "20", "10", "1.1", "--window-size", "64", "48", "-o", str(out)]) == 0
    assert "mitsuba 2 spp" in capsys.readouterr().out and out.is_file()
    assert main(["figures", "--outdir", str(tmp_path / "f"), "--only", "fig03", "--engine",
                 "mitsuba", "--spp", "2", "--variant", "scalar_rgb", "--window-size", "64",
                 "48"]) == 0
    manifest = json.loads((tmp_path / "f" / "manifest.json").read_text())
    assert manifest["figures"]["fig03"]["engine"]["engine"] == "mitsuba"


def test_sweep_thumbnails_path_traced_on_the_cluster(local_client, tmp_path):
    from hairvtk.sweep import run

    spec = {"params": {"preset": "fig13", "clusters": 4, "strands_per_cluster": 5},
            "render": {"engine": "mitsuba", "spp": 2, "variant": "scalar_rgb",
                       "window_size": [64, 48]}}
    table = run(spec, tmp_path, client=local_client)
    assert len(table) == 1 and (table["status"] == "ok").all(), table["error"].tolist()
    assert all((tmp_path / t).is_file() for t in table["thumbnail"])
