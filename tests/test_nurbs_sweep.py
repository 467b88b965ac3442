"""Swept sections (hairvtk.nurbs.sweep): the factored evaluation equals the full tensor product."""

from unittest import mock

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hairvtk.nurbs import GridEvaluator, NurbsCurve, NurbsSurface, circle, clamped_uniform_knots
from hairvtk.nurbs.sweep import BLOCK, SweepEvaluator

SETTINGS = settings(max_examples=20, deadline=None)


def random_frames(n_u, n, seed, *, scale=1.0):
    """Arbitrary frames: f and g neither unit nor orthogonal, centres anywhere."""
    rng = np.random.default_rng(seed)
    frames = rng.normal(size=(n_u, 9, n))
    frames[:, 6:9] *= 10.0 * scale
    return frames


def full_grid(section, n_u, degree_u, u, v):
    knots_u = clamped_uniform_knots(n_u, degree_u)
    grid = GridEvaluator(knots_u, section.knots, degree_u, section.degree, u, v, n_u=n_u,
                         n_v=len(section.weights))
    return grid, np.tile(section.weights, (n_u, 1))


def evaluate_both(section, frames, degree_u, u, v, dtype=np.float64):
    n_u, _, n = frames.shape
    sweep = SweepEvaluator(section, clamped_uniform_knots(n_u, degree_u), degree_u, n_u, u, v)
    out = np.empty((n, len(u), len(v), 3), dtype=dtype)
    normals = np.empty_like(out)
    sweep.evaluate(frames, out=out, normals_out=normals)
    grid, weights = full_grid(section, n_u, degree_u, u, v)
    ref, ref_normals = np.empty((n, len(u), len(v), 3)), np.empty((n, len(u), len(v), 3))
    grid.evaluate(sweep.control_nets(frames), weights, out=ref, normals_out=ref_normals)
    return out, normals, ref, ref_normals, sweep


@SETTINGS
@given(n_u=st.integers(3, 12), degree_u=st.integers(1, 2), n=st.integers(1, 2 * BLOCK + 3),
       seed=st.integers(0, 2**16))
def test_sweep_equals_the_full_tensor_product_in_float64(n_u, degree_u, n, seed):
    u, v = np.linspace(0.0, 1.0, 11), np.linspace(0.0, 1.0, 13)
    out, normals, ref, ref_normals, _ = evaluate_both(circle(), random_frames(n_u, n, seed),
                                                      degree_u, u, v)
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-10)
    np.testing.assert_allclose(normals, ref_normals, rtol=0, atol=1e-7)


def test_sweep_agrees_with_nurbs_surface_for_a_non_circular_section():
    """Any planar NURBS section (here a rational open quadratic with uneven weights)."""
    section = NurbsCurve([[0, 0, 0], [1, 2, 0], [3, 1, 0], [4, -1, 0]], [1.0, 0.4, 2.5, 1.0],
                         [0, 0, 0, 0.3, 1, 1, 1], 2)
    u, v = np.linspace(0.0, 1.0, 9), np.linspace(0.0, 1.0, 7)
    frames = random_frames(5, 3, 7)
    out, normals, _, _, sweep = evaluate_both(section, frames, 2, u, v)
    nets = sweep.control_nets(frames)
    for k in range(3):
        surface = NurbsSurface(nets[k], np.tile(section.weights, (5, 1)),
                               clamped_uniform_knots(5, 2), section.knots, 2, 2)
        np.testing.assert_allclose(out[k], surface.evaluate(u, v), rtol=0, atol=1e-10)
        np.testing.assert_allclose(normals[k], surface.normals(u, v), rtol=0, atol=1e-8)


def test_float32_sweep_is_as_close_to_float64_as_the_general_path():
    u, v = np.linspace(0.0, 1.0, 20), np.linspace(0.0, 1.0, 20)
    frames = random_frames(11, 300, 3, scale=25.0)  # centres ~250 away, as on the sphere
    out, normals, ref, ref_normals, sweep = evaluate_both(circle(), frames, 2, u, v,
                                                          dtype=np.float32)
    grid, weights = full_grid(circle(), 11, 2, u, v)
    general, general_normals = np.empty_like(out), np.empty_like(out)
    grid.evaluate(sweep.control_nets(frames.astype(np.float32)), weights, out=general,
                  normals_out=general_normals)
    for ours, theirs, exact in ((out, general, ref), (normals, general_normals, ref_normals)):
        assert np.abs(ours - exact).max() <= 2 * np.abs(theirs - exact).max() + 1e-6
    np.testing.assert_allclose(np.linalg.norm(normals, axis=-1), 1.0, rtol=0, atol=1e-6)


def test_tube_normals_point_inward_as_s_u_cross_s_v():
    """A straight tube along z with the counter-clockwise circle: S_u x S_v = -radial."""
    n_u = 4
    frames = np.zeros((n_u, 9, 1))
    frames[:, 0], frames[:, 4] = 2.0, 2.0  # radius 2
    frames[:, 8, 0] = np.linspace(0.0, 6.0, n_u)
    u, v = np.linspace(0.0, 1.0, 5), np.linspace(0.0, 1.0, 17)
    out, normals, _, _, _ = evaluate_both(circle(), frames, 2, u, v)
    radial = out[..., :2] / np.linalg.norm(out[..., :2], axis=-1, keepdims=True)
    np.testing.assert_allclose(np.linalg.norm(out[..., :2], axis=-1), 2.0, rtol=1e-12)
    np.testing.assert_allclose(normals[..., :2], -radial, atol=1e-12)
    np.testing.assert_allclose(normals[..., 2], 0.0, atol=1e-12)


def test_degenerate_surfaces_take_the_general_paths_limit():
    """A strand of zero length (every centre the same): S_u = 0, so S_u x S_v vanishes."""
    frames = random_frames(6, 2 * BLOCK + 1, 11)
    frames[:, :, 5] = frames[0, :, 5]  # strand 5: one ring repeated
    u, v = np.linspace(0.0, 1.0, 8), np.linspace(0.0, 1.0, 8)
    from hairvtk.nurbs import sweep as sweep_module

    general = sweep_module.grid_normals
    with mock.patch.object(sweep_module, "grid_normals", side_effect=general) as spy:
        out, normals, ref, ref_normals, _ = evaluate_both(circle(), frames, 2, u, v)
    assert spy.call_count == 1  # the sweep's fallback, once, for strand 5 only
    homogeneous_nets = spy.call_args_list[0].args[0]
    assert homogeneous_nets.shape == (1, 6, 9, 4)
    np.testing.assert_allclose(homogeneous_nets[0, ..., :3] / homogeneous_nets[0, ..., 3:],
                               sweep_nets(frames, u, v)[5], rtol=1e-14, atol=1e-12)
    assert np.all(np.isfinite(normals))
    # strand 5 is its own limit (its S_u and S_uv vanish, so rounding picks the direction)
    np.testing.assert_array_equal(normals[5], general(*spy.call_args_list[0].args)[0])
    others = np.arange(len(normals)) != 5
    np.testing.assert_allclose(normals[others], ref_normals[others], rtol=0, atol=1e-7)
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-10)


def sweep_nets(frames, u, v):
    n_u = frames.shape[0]
    evaluator = SweepEvaluator(circle(), clamped_uniform_knots(n_u, 2), 2, n_u, u, v)
    return evaluator.control_nets(frames)


def test_points_only_and_non_contiguous_outputs():
    u, v = np.linspace(0.0, 1.0, 6), np.linspace(0.0, 1.0, 5)
    frames = random_frames(4, 7, 2)
    _, _, ref, ref_normals, sweep = evaluate_both(circle(), frames, 2, u, v)
    points = np.empty((7, 6, 5, 3))
    assert sweep.evaluate(frames, out=points) is points
    np.testing.assert_allclose(points, ref, rtol=0, atol=1e-10)
    strided = np.empty((7, 6, 5, 6))[..., ::2]
    strided_normals = np.empty((7, 6, 5, 6))[..., 1::2]
    sweep.evaluate(frames, out=strided, normals_out=strided_normals)
    np.testing.assert_allclose(strided, ref, rtol=0, atol=1e-10)
    np.testing.assert_allclose(strided_normals, ref_normals, rtol=0, atol=1e-7)


def test_sweep_reads_a_strided_view_of_the_frames():
    """tessellate_strands hands it frames[:, :, start:stop] of all strands' frames."""
    u, v = np.linspace(0.0, 1.0, 6), np.linspace(0.0, 1.0, 5)
    frames = random_frames(4, 10, 4)
    sweep = SweepEvaluator(circle(), clamped_uniform_knots(4, 2), 2, 4, u, v)
    whole, part = np.empty((10, 6, 5, 3)), np.empty((4, 6, 5, 3))
    sweep.evaluate(frames, out=whole)
    sweep.evaluate(frames[:, :, 3:7], out=part)
    np.testing.assert_array_equal(part, whole[3:7])


def sweep4():
    return SweepEvaluator(circle(), clamped_uniform_knots(4, 2), 2, 4, [0.0, 1.0], [0.0, 0.5])


@pytest.mark.parametrize("call, error, pattern", [
    (lambda: SweepEvaluator("circle", [0, 0, 0, 1, 1, 1], 2, 3, [0], [0]), TypeError,
     r"^section must be a NurbsCurve, got str"),
    (lambda: SweepEvaluator(circle(center=(0, 0, 1)), [0, 0, 0, 1, 1, 1], 2, 3, [0], [0]),
     ValueError, r"^section must be a curve in the z = 0 plane.*z in \[1, 1\]"),
    (lambda: SweepEvaluator(circle(), [0, 0, 0, 1, 1, 1], 2, 1, [0], [0]), ValueError, r"^n_u"),
    (lambda: SweepEvaluator(circle(), [0, 0, 0, 1, 1, 1], 2, 3, [2.0], [0]), ValueError, r"^u"),
    (lambda: SweepEvaluator(circle(), [0, 0, 0, 1, 1, 1], 2, 3, [0], [-1.0]), ValueError, r"^v"),
    (lambda: sweep4().evaluate(np.zeros((4, 8, 2)), out=np.empty((2, 2, 2, 3))), ValueError,
     r"^frames must have shape \(4, 9, n\), got \(4, 8, 2\)"),
    (lambda: sweep4().evaluate(np.zeros((4, 9, 2)), out=np.empty((2, 2, 3, 3))), ValueError,
     r"^out must have shape \(2, 2, 2, 3\), got \(2, 2, 3, 3\)"),
    (lambda: sweep4().evaluate(np.zeros((4, 9, 2)), out=np.empty((2, 2, 2, 3)),
                               normals_out=np.empty((1, 2, 2, 3))), ValueError,
     r"^normals_out must have shape \(2, 2, 2, 3\), got \(1, 2, 2, 3\)"),
], ids=["section-type", "section-plane", "n_u", "u-range", "v-range", "frames-shape",
        "out-shape", "normals-shape"])
def test_errors_name_the_argument_and_value(call, error, pattern):
    with pytest.raises(error, match=pattern):
        call()
