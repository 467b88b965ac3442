"""Every validation error of hairvtk.nurbs: its type and a message naming argument and value."""

import re

import numpy as np
import pytest

from hairvtk._checks import check_array, check_choice, check_float, check_int
from hairvtk.nurbs import (
    GridEvaluator,
    NurbsCurve,
    NurbsSurface,
    basis_matrix,
    circle,
    clamped_uniform_knots,
    evaluate_surfaces,
    validate_knots,
)

# A valid quadratic curve, a valid 4 x 9 surface and a valid batch of 2 of them.
CURVE_POINTS = np.array([[0, 0, 0], [1, 1, 0], [2, 0, 0], [3, 1, 0.0]])
CURVE_WEIGHTS = np.ones(4)
CURVE_KNOTS = np.array([-1, -1, -1, 1, 3, 3, 3.0])
NET = np.stack([circle().control_points + [0, 0, z] for z in range(4)])
WEIGHTS = np.tile(circle().weights, (4, 1))
KNOTS_U = clamped_uniform_knots(4, 2)
KNOTS_V = circle().knots
NETS = np.stack([NET, NET + 1.0])
GRID = np.linspace(0.0, 1.0, 5)


def curve(**changes):
    args = dict(control_points=CURVE_POINTS, weights=CURVE_WEIGHTS, knots=CURVE_KNOTS, degree=2)
    args.update(changes)
    return NurbsCurve(args["control_points"], args["weights"], args["knots"], args["degree"])


def surface(**changes):
    args = dict(control_points=NET, weights=WEIGHTS, knots_u=KNOTS_U, knots_v=KNOTS_V,
                degree_u=2, degree_v=2)
    args.update(changes)
    return NurbsSurface(*args.values())


def surfaces(**changes):
    args = dict(control_points=NETS, weights=WEIGHTS, knots_u=KNOTS_U, knots_v=KNOTS_V,
                degree_u=2, degree_v=2, u=GRID, v=GRID)
    options = {k: changes.pop(k) for k in ("out", "dtype", "normals") if k in changes}
    args.update(changes)
    return evaluate_surfaces(*args.values(), **options)


def grid(**changes):
    args = dict(knots_u=KNOTS_U, knots_v=KNOTS_V, degree_u=2, degree_v=2, u=GRID, v=GRID,
                n_u=4, n_v=9)
    args.update(changes)
    n_u, n_v = args.pop("n_u"), args.pop("n_v")
    return GridEvaluator(*args.values(), n_u=n_u, n_v=n_v)


def grid_evaluate(**changes):
    args = dict(control_points=NETS, weights=WEIGHTS, out=np.empty((2, 5, 5, 3)),
                normals_out=None)
    args.update(changes)
    return grid().evaluate(args["control_points"], args["weights"], out=args["out"],
                           normals_out=args["normals_out"])


def with_value(array, index, value):
    array = np.array(array, dtype=float)
    array[index] = value
    return array


nan, inf = float("nan"), float("inf")

# (id, call, exception, pattern): the pattern names the argument and shows the value.
CASES = [
    # -- control points: shape and values
    ("curve-points-1d", lambda: curve(control_points=[1.0, 2.0, 3.0]), ValueError,
     r"control_points must have 2 dimension\(s\), got shape \(3,\)"),
    ("curve-one-point", lambda: curve(control_points=[[0.0, 0.0, 0.0]], weights=[1.0]),
     ValueError, r"control_points must hold at least 2 points, got 1"),
    ("curve-points-nan", lambda: curve(control_points=with_value(CURVE_POINTS, (1, 2), nan)),
     ValueError, r"control_points must be finite \(no NaN or inf\), got nan"),
    ("curve-points-text", lambda: curve(control_points=[["a", "b"], ["c", "d"]]), TypeError,
     r"control_points must be an array of numbers, got \[\['a', 'b'\]"),
    ("surface-points-2d", lambda: surface(control_points=NET[:, :, :2]), ValueError,
     r"control_points must have shape \(any, any, 3\), got \(4, 9, 2\)"),
    ("surface-points-one-row", lambda: surface(control_points=NET[:1], weights=WEIGHTS[:1]),
     ValueError, r"control_points must be at least 2 x 2, got 1 x 9"),
    ("surface-points-inf", lambda: surface(control_points=with_value(NET, (2, 3, 0), inf)),
     ValueError, r"control_points must be finite \(no NaN or inf\), got inf"),
    ("surface-points-minus-inf", lambda: surface(control_points=with_value(NET, (0, 0, 1), -inf)),
     ValueError, r"control_points must be finite \(no NaN or inf\), got -inf"),
    ("surfaces-points-3d", lambda: surfaces(control_points=NET), ValueError,
     r"control_points must have shape \(any, any, any, 3\), got \(4, 9, 3\)"),
    ("surfaces-points-nan", lambda: surfaces(control_points=with_value(NETS, (1, 0, 0, 0), nan)),
     ValueError, r"control_points must be finite \(no NaN or inf\), got nan"),
    ("surfaces-points-one-column",
     lambda: surfaces(control_points=NETS[:, :, :1], weights=WEIGHTS[:, :1]), ValueError,
     r"control_points must be at least 2 x 2 per surface, got 4 x 1"),
    # -- weights
    ("curve-weights-shape", lambda: curve(weights=[1.0, 1.0, 1.0]), ValueError,
     r"weights must have shape \(4\), got \(3,\)"),
    ("curve-weights-zero", lambda: curve(weights=[1.0, 0.0, 1.0, 1.0]), ValueError,
     r"weights must be > 0, got 0\.0"),
    ("curve-weights-negative", lambda: curve(weights=[1.0, 1.0, -0.5, 1.0]), ValueError,
     r"weights must be > 0, got -0\.5"),
    ("curve-weights-nan", lambda: curve(weights=[1.0, nan, 1.0, 1.0]), ValueError,
     r"weights must be finite \(no NaN or inf\), got nan"),
    ("surface-weights-shape", lambda: surface(weights=WEIGHTS.T), ValueError,
     r"weights must have shape \(4, 9\), got \(9, 4\)"),
    ("surface-weights-inf", lambda: surface(weights=with_value(WEIGHTS, (1, 1), inf)),
     ValueError, r"weights must be finite \(no NaN or inf\), got inf"),
    ("surface-weights-negative", lambda: surface(weights=with_value(WEIGHTS, (3, 8), -2.0)),
     ValueError, r"weights must be > 0, got -2\.0"),
    ("surfaces-weights-count", lambda: surfaces(weights=np.stack([WEIGHTS] * 3)), ValueError,
     r"weights must have shape \(2, 4, 9\), got \(3, 4, 9\)"),
    ("surfaces-weights-1d", lambda: surfaces(weights=np.ones(9)), ValueError,
     r"weights must have shape \(4, 9\), got \(9,\)"),
    ("surfaces-weights-zero", lambda: surfaces(weights=with_value(np.stack([WEIGHTS] * 2),
                                                                  (1, 2, 3), 0.0)),
     ValueError, r"weights must be > 0, got 0\.0"),
    ("surfaces-weights-nan", lambda: surfaces(weights=with_value(WEIGHTS, (0, 0), nan)),
     ValueError, r"weights must be finite \(no NaN or inf\), got nan"),
    ("surfaces-weights-text", lambda: surfaces(weights="heavy"), TypeError,
     r"weights must be an array of numbers, got 'heavy'"),
    # -- degrees
    ("curve-degree-zero", lambda: curve(degree=0), ValueError,
     r"degree must be an integer >= 1, got 0"),
    ("curve-degree-negative", lambda: curve(degree=-2), ValueError,
     r"degree must be an integer >= 1, got -2"),
    ("curve-degree-too-high", lambda: curve(degree=4), ValueError,
     r"degree must be <= number of control points - 1 = 3, got 4"),
    ("curve-degree-fraction", lambda: curve(degree=2.5), TypeError,
     r"degree must be an integer, got 2\.5"),
    ("curve-degree-text", lambda: curve(degree="2"), TypeError,
     r"degree must be an integer, got '2'"),
    ("surface-degree-u-too-high", lambda: surface(degree_u=4), ValueError,
     r"degree_u must be <= number of control points - 1 = 3, got 4"),
    ("surface-degree-v-zero", lambda: surface(degree_v=0), ValueError,
     r"degree_v must be an integer >= 1, got 0"),
    ("surfaces-degree-v-too-high", lambda: surfaces(degree_v=9), ValueError,
     r"degree_v must be <= number of control points - 1 = 8, got 9"),
    ("grid-n-u-small", lambda: grid(n_u=1), ValueError, r"n_u must be an integer >= 2, got 1"),
    ("grid-n-v-text", lambda: grid(n_v="9"), TypeError, r"n_v must be an integer, got '9'"),
    # -- knot vectors
    ("curve-knots-short", lambda: curve(knots=CURVE_KNOTS[:-1]), ValueError,
     r"knots must have n_control \+ degree \+ 1 = 7 values, got 6"),
    ("curve-knots-long", lambda: curve(knots=np.append(CURVE_KNOTS, 3.0)), ValueError,
     r"knots must have n_control \+ degree \+ 1 = 7 values, got 8"),
    ("curve-knots-decreasing", lambda: curve(knots=[-1, -1, -1, 2, 1, 3, 3]), ValueError,
     r"knots must be non-decreasing, got 2\.0 before 1\.0 at index 4"),
    ("curve-knots-2d", lambda: curve(knots=CURVE_KNOTS[None]), ValueError,
     r"knots must have 1 dimension\(s\), got shape \(1, 7\)"),
    ("curve-knots-nan", lambda: curve(knots=with_value(CURVE_KNOTS, 3, nan)), ValueError,
     r"knots must be finite \(no NaN or inf\), got nan"),
    ("curve-knots-inf", lambda: curve(knots=with_value(CURVE_KNOTS, 6, inf)), ValueError,
     r"knots must be finite \(no NaN or inf\), got inf"),
    ("curve-knots-repeated", lambda: curve(knots=[-1, -1, -1, 1, 1, 1, 1]), ValueError,
     r"knots repeats the knot 1\.0 4 times, more than degree \+ 1 = 3"),
    ("curve-knots-repeated-start", lambda: curve(knots=[0, 0, 0, 0, 1, 1, 1], degree=2),
     ValueError, r"knots repeats the knot 0\.0 4 times"),
    ("curve-knots-empty-domain", lambda: curve(degree=1, knots=[0, 1, 1, 1, 1, 2]), ValueError,
     r"knots has an empty domain \[1\.0, 1\.0\]"),
    ("surface-knots-u-short", lambda: surface(knots_u=KNOTS_U[1:]), ValueError,
     r"knots_u must have n_control \+ degree \+ 1 = 7 values, got 6"),
    ("surface-knots-v-decreasing", lambda: surface(knots_v=KNOTS_V[::-1]), ValueError,
     r"knots_v must be non-decreasing, got 1\.0 before 0\.75 at index 3"),
    ("surface-knots-v-nan", lambda: surface(knots_v=with_value(KNOTS_V, 5, nan)), ValueError,
     r"knots_v must be finite \(no NaN or inf\), got nan"),
    ("surfaces-knots-u-long", lambda: surfaces(knots_u=np.append(KNOTS_U, 1.0)), ValueError,
     r"knots_u must have n_control \+ degree \+ 1 = 7 values, got 8"),
    ("surfaces-knots-u-text", lambda: surfaces(knots_u="uniform"), TypeError,
     r"knots_u must be an array of numbers, got 'uniform'"),
    # -- parameters
    ("curve-t-above", lambda: curve().evaluate([0.0, 3.5]), ValueError,
     r"t must lie in the knot domain \[-1\.0, 3\.0\], got 3\.5"),
    ("curve-t-below", lambda: curve().derivative([-1.25]), ValueError,
     r"t must lie in the knot domain \[-1\.0, 3\.0\], got -1\.25"),
    ("curve-t-nan", lambda: curve().evaluate([0.0, nan]), ValueError,
     r"t must be finite \(no NaN or inf\), got nan"),
    ("curve-t-2d", lambda: curve().evaluate([[0.0, 1.0]]), ValueError,
     r"t must be 1-D, got shape \(1, 2\)"),
    ("surface-u-above", lambda: surface().evaluate([1.5], GRID), ValueError,
     r"u must lie in the knot domain \[0\.0, 1\.0\], got 1\.5"),
    ("surface-v-below", lambda: surface().normals(GRID, [-0.1]), ValueError,
     r"v must lie in the knot domain \[0\.0, 1\.0\], got -0\.1"),
    ("surface-v-inf", lambda: surface().derivatives(GRID, [inf]), ValueError,
     r"v must be finite \(no NaN or inf\), got inf"),
    ("surface-sample-lengths", lambda: surface().sample([0.1, 0.2], [0.3]), ValueError,
     r"u and v must have the same length, got 2 and 1"),
    ("surfaces-u-above", lambda: surfaces(u=[0.0, 2.0]), ValueError,
     r"u must lie in the knot domain \[0\.0, 1\.0\], got 2\.0"),
    ("surfaces-v-nan", lambda: surfaces(v=[nan]), ValueError,
     r"v must be finite \(no NaN or inf\), got nan"),
    ("basis-derivative-order", lambda: basis_matrix(KNOTS_U, 2, GRID, derivative=2), ValueError,
     r"derivative must be 0 or 1, got 2"),
    # -- out and dtype
    ("surfaces-out-shape", lambda: surfaces(out=np.empty((2, 5, 4, 3))), ValueError,
     r"out must have shape \(2, 5, 5, 3\), got \(2, 5, 4, 3\)"),
    ("surfaces-out-int", lambda: surfaces(out=np.empty((2, 5, 5, 3), dtype=np.int64)), TypeError,
     r"out must have a float dtype, got int64"),
    ("surfaces-out-list", lambda: surfaces(out=[[0.0]]), TypeError,
     r"out must be a numpy array, got list"),
    ("surfaces-out-read-only",
     lambda: surfaces(out=np.broadcast_to(np.zeros(3), (2, 5, 5, 3))), ValueError,
     r"out must be writeable, got a read-only array of shape \(2, 5, 5, 3\)"),
    ("surfaces-out-dtype-mismatch",
     lambda: surfaces(out=np.empty((2, 5, 5, 3)), dtype=np.float32), ValueError,
     r"dtype must match out.dtype = float64, got float32"),
    ("surfaces-dtype-int", lambda: surfaces(dtype=np.int32), TypeError,
     r"dtype must be a float dtype, got int32"),
    ("surfaces-dtype-garbage", lambda: surfaces(dtype="not-a-dtype"), TypeError,
     r"dtype must be a float dtype, got 'not-a-dtype'"),
    ("grid-out-shape", lambda: grid_evaluate(out=np.empty((2, 5, 5, 4))), ValueError,
     r"out must have shape \(2, 5, 5, 3\), got \(2, 5, 5, 4\)"),
    ("grid-normals-out-shape",
     lambda: grid_evaluate(normals_out=np.empty((1, 5, 5, 3))), ValueError,
     r"normals_out must have shape \(2, 5, 5, 3\), got \(1, 5, 5, 3\)"),
    ("grid-points-shape", lambda: grid_evaluate(control_points=NETS[:, :3]), ValueError,
     r"control_points must have shape \(n, 4, 9, 3\), got \(2, 3, 9, 3\)"),
    ("grid-weights-shape", lambda: grid_evaluate(weights=WEIGHTS[:, :8]), ValueError,
     r"weights must have shape \(4, 9\) or \(2, 4, 9\), got \(4, 8\)"),
    # -- factories
    ("circle-radius-zero", lambda: circle(0.0), ValueError, r"radius must be > 0\.0, got 0\.0"),
    ("circle-radius-negative", lambda: circle(-1.0), ValueError,
     r"radius must be > 0\.0, got -1\.0"),
    ("circle-radius-nan", lambda: circle(nan), ValueError, r"radius must be finite, got nan"),
    ("circle-radius-text", lambda: circle("1"), TypeError, r"radius must be a number, got '1'"),
    ("circle-center-shape", lambda: circle(1.0, center=(0.0, 0.0)), ValueError,
     r"center must have shape \(3\), got \(2,\)"),
    ("circle-center-inf", lambda: circle(1.0, center=(0.0, inf, 0.0)), ValueError,
     r"center must be finite \(no NaN or inf\), got inf"),
    ("knots-n-control-small", lambda: clamped_uniform_knots(2, 2), ValueError,
     r"n_control must be an integer >= 3, got 2"),
    ("knots-degree-zero", lambda: clamped_uniform_knots(4, 0), ValueError,
     r"degree must be an integer >= 1, got 0"),
    ("knots-domain-decreasing", lambda: clamped_uniform_knots(4, 2, domain=(1.0, 0.0)),
     ValueError, r"domain must be increasing, got \(1\.0, 0\.0\)"),
    ("knots-domain-nan", lambda: clamped_uniform_knots(4, 2, domain=(0.0, nan)), ValueError,
     r"domain\[1\] must be finite, got nan"),
    ("validate-knots-length", lambda: validate_knots([0, 0, 1, 1], 2, 3), ValueError,
     r"knots must have n_control \+ degree \+ 1 = 6 values, got 4"),
    # -- the shared checks themselves
    ("check-int-bool", lambda: check_int(True, "parts"), TypeError,
     r"parts must be an integer, got True"),
    ("check-int-max", lambda: check_int(7, "parts", maximum=5), ValueError,
     r"parts must be an integer <= 5, got 7"),
    ("check-float-max", lambda: check_float(2.0, "taper", maximum=1.0, strict_maximum=True),
     ValueError, r"taper must be < 1\.0, got 2\.0"),
    ("check-float-min", lambda: check_float(-1.0, "length", minimum=0.0), ValueError,
     r"length must be >= 0\.0, got -1\.0"),
    ("check-choice", lambda: check_choice("wavy", "style", ("messy", "combed")), ValueError,
     r"style must be one of 'messy', 'combed', got 'wavy'"),
    ("check-array-long-value", lambda: check_array("x" * 100, "thing"), TypeError,
     r"thing must be an array of numbers, got 'x{56}\.\.\.$"),
]


@pytest.mark.parametrize("call, error, pattern", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_error_names_argument_and_value(call, error, pattern):
    with pytest.raises(error, match=pattern) as info:
        call()
    message = str(info.value)
    assert "\n" not in message  # one line, fit for the command line's stderr


def test_case_ids_are_unique():
    ids = [c[0] for c in CASES]
    assert len(ids) == len(set(ids))


@pytest.mark.parametrize("pattern", [c[3] for c in CASES], ids=[c[0] for c in CASES])
def test_every_pattern_starts_with_an_argument_name(pattern):
    plain = pattern.replace("\\", "")
    assert re.match(r"[a-z_]+(\[\d\])?( and v)? (must|repeats|has) ", plain), pattern


def test_parameters_within_rounding_of_the_domain_are_accepted():
    c = curve()
    np.testing.assert_allclose(c.evaluate([3.0 + 1e-13]), c.evaluate([3.0]), rtol=0, atol=0)
    domain_error = r"t must lie in the knot domain \[-1\.0, 3\.0\], got 3\.0"
    with pytest.raises(ValueError, match=domain_error):
        c.evaluate([3.0 + 1e-9])
