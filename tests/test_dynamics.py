"""Hair that moves (hairvtk.groom.dynamics): every measured claim of issue 22, measured back."""

import numpy as np
import pytest

from hairvtk import Groom, HairParams, grow, simulate
from hairvtk.groom import Curves
from hairvtk.groom.dynamics import (
    Chains,
    GridCollider,
    SphereCollider,
    TorusCollider,
    default_gravity,
    rigidity_of,
)
from hairvtk.groom.errors import MemoryLimitError

SMALL = dict(clusters=3, strands_per_cluster=3, parts=6, seed=3)


def edge_lengths(animation):
    guides = animation.rig.chains
    frames = animation.guides.astype(float)
    d = np.linalg.norm(np.diff(frames, axis=1), axis=-1)  # (n_frames, n_points - 1)
    inside = np.ones(d.shape[1], bool)
    inside[guides.offsets[1:-1] - 1] = False  # from one strand's tip to the next root
    return d[:, inside]


@pytest.mark.parametrize("base", ["plane", "sphere", "torus"])
def test_every_segment_keeps_its_rest_length_within_0_1_percent(base):
    animation = simulate(HairParams(base=base, **SMALL), seconds=1.0, wind=(400.0, 0.0, 200.0),
                         turbulence=1.0, stiffness=0.05)
    lengths = edge_lengths(animation)
    assert np.abs(lengths / lengths[0] - 1).max() < 1e-3
    assert np.abs(animation.guides[-1] - animation.guides[0]).max() > 1.0  # it did move


def test_without_gravity_or_wind_it_stays_for_10_seconds():
    groom = grow(HairParams(base="sphere", **SMALL))
    animation = simulate(groom, seconds=10.0, fps=10, substeps=2, gravity=(0, 0, 0))
    size = np.ptp(animation.guides[0], axis=0).max()
    assert animation.n_frames == 101
    assert np.abs(animation.guides - animation.guides[0]).max() < 1e-6 * size


def test_under_gravity_alone_it_comes_to_rest():
    # a strand lying on the frictionless plane creeps (or with chains a hair's breadth off,
    # topples) for seconds before it settles: 1.8e-6 of the peak at 10 s, 1.4e-7 at 16 s
    animation = simulate(HairParams(base="plane", **SMALL), seconds=16.0, stiffness=0.1)
    energy = animation.kinetic_energy
    assert energy.max() > 0
    assert energy[-1] < 1e-6 * energy.max()


def droop(stiffness):
    params = HairParams(base="plane", clusters=2, strands_per_cluster=2, parts=6, seed=1,
                        rest_angle_range=80.0)
    animation = simulate(params, seconds=2.5, stiffness=stiffness, damping=4.0)
    return float((animation.guides[0, :, 1] - animation.guides[-1, :, 1]).mean())


def test_a_stiffer_groom_droops_less_monotonically():
    droops = [droop(s) for s in (0.02, 0.05, 0.1, 0.2, 0.5, 1.0)]
    assert droops[0] > 1.0
    assert all(a > b for a, b in zip(droops, droops[1:])), droops


def cantilever(rigidity, gravity=9.81, length=1.0, points=20):
    rest = np.zeros((1, points, 3))
    rest[0, :, 0] = np.linspace(0.0, length, points)
    chains = Chains(rest, [rigidity])
    h = 1 / 120
    for _ in range(400):  # 3.3 s, damped
        chains.step(h, np.array([0.0, -gravity, 0.0]).reshape(3, 1, 1), damping=6.0)
    return -chains.points(float)[0, -1, 1]


def test_cantilever_droop_agrees_with_euler_bernoulli_within_15_percent():
    """A straight horizontal strand, root clamped: tip deflection ``w L^4 / (8 EI)`` =
    ``g L^4 / (8 B)`` with ``B = EI / mu`` (the stiffness in its physical form)."""
    rigidity = 25.0  # a deflection of 5 % of the length (notebooks/dynamics.ipynb: 25 to 200)
    expected = 9.81 / (8 * rigidity)
    assert cantilever(rigidity) == pytest.approx(expected, rel=0.15)


def test_stiffness_maps_to_ei_per_unit_mass():
    assert rigidity_of(0.5, [2.0], 10.0) == pytest.approx([40.0])
    np.testing.assert_allclose(default_gravity(), [0.0, -980.665, 0.0])
    groom = grow(HairParams(**SMALL))
    groom.metadata["meters_per_unit"] = 1.0
    animation = simulate(groom, seconds=0.1)
    np.testing.assert_allclose(animation.settings["gravity"], [0.0, -9.80665, 0.0])


def exact_distance(base, points, shape):
    if base == "sphere":
        return SphereCollider(shape.origin, shape.size).distance(points)[0]
    if base == "torus":
        return TorusCollider(shape.origin, shape.axes[:, 2], shape.size,
                             0.4 * shape.size).distance(points)[0]
    return points[1] - shape.origin[1]


@pytest.mark.parametrize("base", ["sphere", "torus", "plane"])
def test_no_point_ends_deeper_than_1_percent_of_the_radius(base):
    params = HairParams(base=base, clusters=4, strands_per_cluster=3, parts=8, seed=2,
                        length_range=60.0, rest_angle_range=120.0)
    groom = grow(params, tessellate=False)
    animation = simulate(groom, seconds=1.5, stiffness=0.01, gravity=(0.0, -2000.0, 0.0),
                         wind=(0.0, 0.0, 1500.0), turbulence=1.0)
    guides = animation.rig.chains
    tips = np.ones(guides.n_points, bool)
    tips[guides.offsets[:-1]] = False  # every point but the roots
    points = animation.guides[:, tips].astype(float).transpose(2, 0, 1)
    depth = exact_distance(base, points, groom.shape)
    radius = guides.point_attribute_per_point("radius", 1.0)[tips]
    assert depth.min() < 3 * radius.max()  # the hair reached the base
    assert (depth >= -0.01 * radius).all(), depth.min()


def test_no_point_ends_inside_a_mesh_base(tmp_path):
    pv = pytest.importorskip("pyvista")
    path = tmp_path / "ball.vtp"
    pv.Sphere(radius=100.0, theta_resolution=32, phi_resolution=32).save(path)
    params = HairParams(base=str(path), clusters=4, strands_per_cluster=3, parts=8, seed=2,
                        length_range=60.0, rest_angle_range=120.0)
    groom = grow(params, tessellate=False)
    animation = simulate(groom, seconds=1.0, stiffness=0.01, gravity=(0.0, -2000.0, 0.0))
    guides = animation.rig.chains
    keep = np.ones(guides.n_points, bool)
    keep[guides.offsets[:-1]] = False
    points = pv.PolyData(animation.guides[:, keep].reshape(-1, 3).astype(float))
    mesh = pv.read(path)
    depth = np.asarray(points.compute_implicit_distance(mesh)["implicit_distance"])
    radius = guides.point_attribute_per_point("radius", 1.0)[keep].max()
    assert depth.min() < 3 * radius
    assert depth.min() >= -0.01 * radius


def test_the_grid_collider_is_the_distance_to_a_sphere():
    pytest.importorskip("pyvista")
    import pyvista as pv

    from hairvtk.mesh.sdf import signed_distance_grid

    grid = GridCollider(*signed_distance_grid(pv.Sphere(radius=10.0, theta_resolution=32,
                                                        phi_resolution=32), resolution=24))
    points = np.random.default_rng(5).normal(size=(3, 50, 4)) * 8
    d, g = grid.distance(points)
    r = np.linalg.norm(points, axis=0)
    near = np.isfinite(d) & (np.abs(r - 10.0) < 4.0)  # near the surface, where it matters
    np.testing.assert_allclose(d[near], (r - 10.0)[near], atol=0.3)
    np.testing.assert_allclose((g * points / r).sum(axis=0)[near & (r > 2)], 1.0, atol=0.05)


def test_same_seed_same_frames_and_another_seed_other_frames():
    params = HairParams(base="sphere", **SMALL)
    options = dict(seconds=0.5, wind=(300.0, 0.0, 0.0), turbulence=2.0)
    first = simulate(params, seed=7, **options)
    again = simulate(params, seed=7, **options)
    other = simulate(params, seed=8, **options)
    assert np.array_equal(first.guides, again.guides)
    assert not np.array_equal(first.guides, other.guides)


def test_a_strand_moves_the_same_alone_or_beside_others():
    """Element-wise numpy only (no BLAS): a strand's bits depend on its own data."""
    groom = grow(HairParams(base="sphere", **SMALL), tessellate=False)
    arrays = groom.strands.as_array()
    few = Groom.from_curves(arrays[:2].reshape(-1, 3), [arrays.shape[1]] * 2, through_points=False,
                            base=groom.shape)
    many = Groom.from_curves(arrays.reshape(-1, 3), [arrays.shape[1]] * len(arrays),
                             through_points=False, base=groom.shape)
    options = dict(seconds=0.4, wind=(200.0, 0.0, 0.0))
    a, b = simulate(few, **options), simulate(many, **options)
    assert np.array_equal(a.guides, b.guides[:, : a.guides.shape[1]])


def test_children_follow_the_guides_and_curls_stay_curls():
    params = HairParams(base="sphere", clusters=6, strands_per_cluster=1, parts=6, seed=4,
                        modifiers=({"type": "interpolate", "count": 40},
                                   {"type": "curl", "radius": 3.0, "frequency": 0.05}))
    animation = simulate(params, seconds=0.5, wind=(500.0, 0.0, 0.0))
    assert animation.rig.guides.n_curves == 6
    first, last = animation.frame(0), animation.frame(-1)
    assert first.n_strands == last.n_strands == 40
    assert np.array_equal(first.strands.offsets, last.strands.offsets)
    np.testing.assert_array_equal(first.roots, last.roots)
    assert np.abs(last.strands.points - first.strands.points).max() > 1.0
    # the curl's helix is redrawn on every frame: the same wiggle about the moved centreline
    def wiggle(groom):
        pts = groom.strands.as_array()
        smooth = (pts[:, :-2] + pts[:, 2:]) / 2
        return np.linalg.norm(pts[:, 1:-1] - smooth, axis=-1).mean()
    assert wiggle(last) == pytest.approx(wiggle(first), rel=0.2)
    assert animation.points.shape == (animation.n_frames, first.strands.n_points, 3)
    assert animation.points.dtype == np.float32


def test_animation_interface():
    animation = simulate(HairParams(**SMALL), seconds=0.5, fps=10)
    assert animation.n_frames == 6
    np.testing.assert_allclose(animation.times, np.arange(6) / 10)
    frame = animation.frame(2)
    assert isinstance(frame, Groom) and frame.n_strands == 9
    np.testing.assert_array_equal(animation.points[2], frame.strands.points.astype(np.float32))
    assert "6 frames" in repr(animation)


def test_points_are_memory_guarded():
    params = HairParams(**SMALL, modifiers=({"type": "interpolate", "count": 100},))
    animation = simulate(params, seconds=0.5, max_memory=20000)
    with pytest.raises(MemoryLimitError, match="Animation.points"):
        animation.points
    with pytest.raises(MemoryLimitError, match="frames"):
        simulate(HairParams(**SMALL), seconds=10.0, max_memory=1000)


@pytest.mark.parametrize("options, match", [
    (dict(seconds=0), "seconds must be > 0"),
    (dict(seconds=float("nan")), "seconds must be"),
    (dict(seconds=1, fps=-1), "fps must be > 0"),
    (dict(seconds=1, substeps=0), "substeps must be"),
    (dict(seconds=1, gravity=(0, 1)), "gravity must be 3 numbers"),
    (dict(seconds=1, wind="east"), "wind must be 3 numbers"),
    (dict(seconds=1, turbulence=-1), "turbulence must be >= 0"),
    (dict(seconds=1, stiffness=-0.1), "stiffness must be >= 0"),
    (dict(seconds=1, damping=float("inf")), "damping must be"),
])
def test_bad_settings_name_themselves(options, match):
    with pytest.raises((ValueError, TypeError), match=match):
        simulate(HairParams(**SMALL), **options)


def test_a_loaded_groom_of_mixed_counts_keeps_its_topology():
    rng = np.random.default_rng(0)
    counts = [5, 8, 3]
    points = np.concatenate([np.column_stack([np.full(k, 10.0 * i), np.linspace(0, 30, k),
                                              rng.normal(size=k)]) for i, k in enumerate(counts)])
    groom = Groom.from_curves(points, counts, radius=0.5)
    animation = simulate(groom, seconds=0.5)
    assert animation.frame(-1).strands.counts.tolist() == counts
    lengths = edge_lengths(animation)
    assert np.abs(lengths / lengths[0] - 1).max() < 1e-3
    roots = animation.guides[:, [0, 5, 13]]
    assert (roots == roots[:1]).all()


def test_curves_of_a_groom_layout():
    curves = Curves.from_counts(np.zeros((4, 3)), [2, 2])
    assert curves.n_curves == 2


def test_a_loaded_groom_with_its_own_stack_simulates_its_guides():
    groom = grow(HairParams(**SMALL), tessellate=False)
    loaded = Groom.from_curves(groom.strands.points, groom.strands.counts, radius=0.5,
                               base=groom.shape)
    animation = simulate(loaded, seconds=0.3, wind=(500.0, 0.0, 0.0),
                         modifiers=[{"type": "interpolate", "count": 30},
                                    {"type": "curl", "radius": 1.0, "frequency": 0.1}])
    assert animation.rig.guides.n_curves == 9 and animation.frame(-1).n_strands == 30
    assert np.array_equal(animation.frame(0).strands.offsets, animation.frame(-1).strands.offsets)


# ------------------------------------------------------------- issue 30: it starts from the groom

#: The issue's groom: its control polygons zig-zag, edges within a strand up to 22x apart.
ISSUE30 = dict(base="sphere", base_size=100.0, clusters=20, strands_per_cluster=5, parts=19,
               length_range=10.0, rest_angle_range=20.0, seed=3)


def mixed_counts_groom():
    """The issue's strands at 4, 7, 20 and 33 points through their centrelines, on its sphere."""
    groom = grow(HairParams(**ISSUE30), tessellate=False)
    counts = np.array([4, 7, 20, 33])[np.arange(groom.n_strands) % 4]
    lines = {k: groom.sample_centerlines(int(k)) for k in np.unique(counts)}
    points = np.concatenate([lines[k][i] for i, k in enumerate(counts)])
    return Groom.from_curves(points, counts, radius=0.4, base=groom.shape, through_points=True)


def loaded_groom(tmp_path):
    """A ``.hair`` file of the curly preset's ringlets, read back (no base: they fall freely)."""
    from hairvtk import load, load_preset

    params = load_preset("curly").replace(clusters=6, strands_per_cluster=2)
    path = tmp_path / "curly.hair"
    grow(params).save(path)
    return load(path)


def segment_drift(animation):
    """Largest relative change of any segment from frame 0's: the groom's own (every frame's
    points) and the solver's chains (``animation.guides``)."""
    worst = []
    for frames, curves in (([animation.frame(i).strands.points for i in range(animation.n_frames)],
                            animation.rest.strands),
                           (animation.guides.astype(float), animation.rig.chains)):
        d = np.linalg.norm(np.diff(np.asarray(frames, float), axis=1), axis=-1)
        inside = np.ones(d.shape[1], bool)
        inside[curves.offsets[1:-1] - 1] = False  # from one strand's tip to the next root
        d = d[:, inside]
        worst.append(float(np.abs(d / d[0] - 1).max()))
    return worst


def test_frame_0_is_the_groom_bit_for_bit():
    params = HairParams(**ISSUE30)
    groom = grow(params, tessellate=False)
    for source in (groom, params):
        animation = simulate(source, seconds=0.1)
        assert np.array_equal(animation.frame(0).strands.points, groom.strands.points)
        assert np.array_equal(animation.rest.strands.points, groom.strands.points)
        assert np.array_equal(animation.points[0], groom.strands.points.astype(np.float32))
    children = params.replace(clusters=12, strands_per_cluster=1, modifiers=(
        {"type": "interpolate", "count": 60}, {"type": "curl", "radius": 2.0, "frequency": 0.1}))
    animation = simulate(children, seconds=0.1)
    assert np.array_equal(animation.frame(0).strands.points, grow(children).strands.points)


def test_frame_0_of_a_mixed_groom_and_of_a_file_is_the_groom_bit_for_bit(tmp_path):
    for groom in (mixed_counts_groom(), loaded_groom(tmp_path)):
        animation = simulate(groom, seconds=0.1)
        assert np.array_equal(animation.frame(0).strands.points, groom.strands.points)
        assert np.array_equal(animation.frame(0).strands.counts, groom.strands.counts)


@pytest.mark.parametrize("base", ["sphere", "torus", "plane"])
def test_without_gravity_or_wind_every_frame_is_the_groom_bit_for_bit(base):
    groom = grow(HairParams(**{**ISSUE30, "base": base}), tessellate=False)
    animation = simulate(groom, seconds=2.0, fps=15, gravity=(0, 0, 0), turbulence=1.0)
    for i in range(animation.n_frames):
        assert np.array_equal(animation.frame(i).strands.points, groom.strands.points), i
    assert np.array_equal(animation.guides, np.broadcast_to(animation.guides[0],
                                                            animation.guides.shape))


def test_without_gravity_or_wind_a_mixed_groom_stays_bit_for_bit():
    groom = mixed_counts_groom()
    animation = simulate(groom, seconds=1.0, fps=10, gravity=(0, 0, 0))
    for i in range(animation.n_frames):
        assert np.array_equal(animation.frame(i).strands.points, groom.strands.points), i


def test_the_issue_groom_keeps_its_segment_lengths_within_0_1_percent():
    """Under the default gravity for 1 s at 30 frames/s (0.38 % before issue 30)."""
    animation = simulate(HairParams(**ISSUE30), seconds=1.0, fps=30)
    own, chains = segment_drift(animation)
    assert own < 1e-3 and chains < 1e-3, (own, chains)
    assert np.abs(animation.frame(-1).strands.points - animation.frame(0).strands.points).max() > 5


def test_a_mixed_groom_keeps_its_segment_lengths_within_0_1_percent():
    animation = simulate(mixed_counts_groom(), seconds=1.0, fps=30)
    own, chains = segment_drift(animation)
    assert own < 1e-3 and chains < 1e-3, (own, chains)
    assert np.abs(animation.frame(-1).strands.points - animation.frame(0).strands.points).max() > 5


def test_a_loaded_file_keeps_its_segment_lengths_within_0_1_percent(tmp_path):
    groom = loaded_groom(tmp_path)
    animation = simulate(groom, seconds=1.0, fps=30)
    own, chains = segment_drift(animation)
    assert own < 1e-3 and chains < 1e-3, (own, chains)
    assert np.abs(animation.frame(-1).strands.points - groom.strands.points).max() > 5


def test_the_groom_follows_its_chains_by_arc_length():
    """Every point of the groom stays where the chain is at its arc length, give or take what
    the groom itself lies off its chain at rest."""
    params = HairParams(**ISSUE30)
    animation = simulate(params, seconds=1.0, wind=(800.0, 0.0, 0.0), turbulence=0.5)
    rest, chains = animation.rig.guides, animation.rig.chains
    lengths = np.linalg.norm(np.diff(rest.as_array(), axis=1), axis=-1).sum(axis=1)
    def off(points, chain):  # each point's distance to its chain polyline, a fraction of its length
        p = points.reshape(rest.n_curves, -1, 3)
        c = chain.reshape(rest.n_curves, -1, 3)
        a, b = c[:, None, :-1], c[:, None, 1:]
        t = np.clip(((p[:, :, None] - a) * (b - a)).sum(-1) / ((b - a) ** 2).sum(-1), 0, 1)
        d = np.linalg.norm(p[:, :, None] - (a + t[..., None] * (b - a)), axis=-1).min(axis=2)
        return d / lengths[:, None]
    at_rest = off(rest.points, chains.points)
    moved = off(animation.frame(-1).strands.points, animation.guides[-1].astype(float))
    assert np.abs(animation.guides[-1] - animation.guides[0]).max() > 20  # it swung
    assert moved.max() < at_rest.max() + 0.02, (moved.max(), at_rest.max())
    tips = animation.frame(-1).strands.as_array()[:, -1]
    chain_tips = animation.guides[-1].reshape(rest.n_curves, -1, 3)[:, -1]
    assert (np.linalg.norm(tips - chain_tips, axis=-1) / lengths).max() < 0.03
