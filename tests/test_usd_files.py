"""USD files as a user meets them (issue 30): the up axis every writer states and a round
trip keeps, one-line errors on damaged stages, and time-sampled animations that hold
per-frame samples only for what changes and read back to the frames."""

import re

import numpy as np
import pytest

pxr = pytest.importorskip("pxr")
from pxr import Usd, UsdGeom  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

from hairvtk import HairParams, grow, load, simulate  # noqa: E402
from hairvtk.cli import main  # noqa: E402
from hairvtk.groom.dynamics import default_gravity  # noqa: E402
from hairvtk.io import HairFormatError, export, read_curves  # noqa: E402
from hairvtk.io.convert import curves_of_groom, save_curves  # noqa: E402
from hairvtk.io.hair import write_hair  # noqa: E402
from hairvtk.io.pipeline import strand_points  # noqa: E402
from hairvtk.io.usd import REASON_LENGTH, check_compliance, read_usd_curves  # noqa: E402
from hairvtk.io.usd_write import STRANDS_PATH, write_usd  # noqa: E402
from hairvtk.nurbs.cubic import evaluate_cubic, quadratic_to_cubic_bezier  # noqa: E402

SMALL = dict(clusters=2, strands_per_cluster=2, parts=4)


def up_of(path):
    stage = Usd.Stage.Open(str(path))
    return str(UsdGeom.GetStageUpAxis(stage)), UsdGeom.GetStageMetersPerUnit(stage)


# ---------------------------------------------------------------- the up axis


def test_convert_export_and_simulate_write_the_same_up_axis(tmp_path):
    """`convert X.hair Y.usda` wrote upAxis Z while export and simulate wrote Y."""
    groom = grow(HairParams(**SMALL))
    hair = write_hair(tmp_path / "g.hair", groom.strands.points, counts=groom.strands.counts)
    assert main(["convert", str(hair), str(tmp_path / "converted.usda")]) == 0
    assert main(["export", str(hair), "-o", str(tmp_path / "exported.usda")]) == 0
    assert main(["simulate", str(hair), "--seconds", "0.1", "-o",
                 str(tmp_path / "simulated.usda")]) == 0
    for name in ("converted", "exported", "simulated"):
        assert up_of(tmp_path / f"{name}.usda") == ("Y", pytest.approx(0.01)), name
    # read back, the converted file's gravity is the groom's: along -y
    np.testing.assert_allclose(default_gravity(load(tmp_path / "converted.usda")),
                               [0, -980.665, 0])


def zup_file(path):
    groom = grow(HairParams(**SMALL))
    points = groom.strands.points[:, [0, 2, 1]] * [1, -1, 1]  # y up -> z up
    return write_usd(path, points, groom.strands.counts, radius=0.05, up_axis="Z",
                     meters_per_unit=1.0)


@pytest.mark.parametrize("via", ["", ".npz", ".vtp"])
def test_a_z_up_file_stays_z_up_through_every_writer(tmp_path, via):
    source = zup_file(tmp_path / "zup.usda")
    if via:  # through a format that is not USD and back
        source = save_curves(read_curves(source), tmp_path / f"zup{via}")
    save_curves(read_curves(source), tmp_path / "converted.usdc")
    export(load(source), tmp_path / "exported.usda")
    simulate(load(source), seconds=0.05).save(tmp_path / "simulated.usdc")
    for name in ("converted.usdc", "exported.usda", "simulated.usdc"):
        assert up_of(tmp_path / name) == ("Z", pytest.approx(1.0)), (via, name)
    np.testing.assert_allclose(default_gravity(load(tmp_path / "converted.usdc")),
                               [0, 0, -9.80665])


def test_write_usd_needs_the_up_axis_said():
    groom = grow(HairParams(**SMALL))
    with pytest.raises(TypeError, match="up_axis"):
        write_usd("x.usda", groom.strands.points, groom.strands.counts, radius=1.0,
                  meters_per_unit=0.01)
    with pytest.raises(ValueError, match="up_axis must be 'Y' or 'Z', got 'X'"):
        write_usd("x.usda", groom.strands.points, groom.strands.counts, radius=1.0,
                  up_axis="X", meters_per_unit=0.01)


# ---------------------------------------------------------------- errors on damaged files

GOOD = """#usda 1.0
(
    upAxis = "Y"
)

def Xform "Groom"
{
    def BasisCurves "Hair"
    {
        int[] curveVertexCounts = [3, 3]
        point3f[] points = [(0, 0, 0), (0, 1, 0), (0, 2, 1), (1, 0, 0), (1, 1, 0), (1, 2, 1)]
        uniform token type = "linear"
        uniform token wrap = "nonperiodic"
    }
}
"""

DAMAGED = {  # the file's text, and the whole reason hairvtk gives
    "a word in the counts": (GOOD.replace("[3, 3]", "[3, three]"),
                             "line 10, column 35: element 1 of an array cannot be read, at "
                             "'[3, three]', in /Groom/Hair.curveVertexCounts"),
    "cut in the points": (GOOD[:GOOD.index("(0, 2, 1)") + 5],
                          "line 11, column 56: expected ')' closing a tuple, at the end of the "
                          "text, in /Groom/Hair.points"),
    "a brace missing": (GOOD.replace('"Groom"\n{', '"Groom"\n'),
                        "line 6, column 1: expected the end of the file, at 'def Xform "
                        "\"Groom\"', in /Groom"),
    "a quote not closed": (GOOD.replace('"linear"', '"linear'),
                           "line 12, column 37: expected '\"', at the end of the text, in "
                           "/Groom/Hair.type"),
    "two numbers for a point": (GOOD.replace("(0, 1, 0)", "(0, 1)"),
                                "Tuple dimensions error for attribute of type point3f[], at "
                                "', (0, 2, 1), (1, 0, 0), ...', in /Groom/Hair.points"),
    "not USD at all": ("hair, but not USD\n", "it is not a USD file (a text layer starts with "
                                              "'#usda 1.0')"),
    "a sideways up axis": (GOOD.replace('"Y"', '"Q"'), "upAxis must be \"Y\" or \"Z\", got 'Q'"),
}


@pytest.mark.parametrize("case", list(DAMAGED))
def test_a_damaged_usda_is_one_line_naming_the_file_line_column_and_reason(tmp_path, case):
    text, reason = DAMAGED[case]
    path = tmp_path / "damaged.usda"
    path.write_text(text)
    with pytest.raises(HairFormatError) as info:
        read_curves(path)
    assert str(info.value) == f"{str(path)!r} is not a valid hair USD file: {reason}"


def assert_plain(message, path):
    """One line naming the file, none of usd-core's C++ (namespaces, source files, functions)."""
    assert str(path) in message and "\n" not in message
    assert not re.search(r"pxrInternal|Error in '|\.cpp|\.h\b|::|_RaiseError", message), message
    reason = message.split(" is not a valid hair USD file: ", 1)[1]
    assert len(reason) <= REASON_LENGTH + len(" ...")


def test_the_command_line_says_the_same_in_one_line(tmp_path, capsys):
    text, reason = DAMAGED["a word in the counts"]
    path = tmp_path / "damaged.usda"
    path.write_text(text)
    assert main(["convert", str(path), str(tmp_path / "out.npz")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"hairvtk: error: {str(path)!r} is not a valid hair USD file: {reason}"
    assert not (tmp_path / "out.npz").exists()


def test_random_damage_of_usda_reads_in_words(tmp_path):
    data = save_curves(curves_of_groom(grow(HairParams(**SMALL))), tmp_path / "h.usda").read_bytes()
    rng = np.random.default_rng(30)
    path = tmp_path / "damaged.usda"
    positions = 0
    for trial in range(120):
        damaged = bytearray(data)
        if trial % 2:
            damaged = damaged[:rng.integers(len(data))]
        else:
            for offset in rng.integers(0, len(data), size=rng.integers(1, 4)):
                damaged[offset] = rng.integers(32, 127)
        path.write_bytes(bytes(damaged))
        try:
            read_usd_curves(path, isolate=False)
        except HairFormatError as error:
            assert_plain(str(error), path)
            positions += bool(re.search(r": line \d+, column \d+: ", str(error)))
    assert positions > 60  # most parse errors say where


@pytest.mark.subprocess
def test_damaged_crate_files_read_in_words_through_the_child(tmp_path):
    data = save_curves(curves_of_groom(grow(HairParams(**SMALL))), tmp_path / "h.usdc").read_bytes()
    rng = np.random.default_rng(31)
    path = tmp_path / "damaged.usdc"
    for trial in range(8):
        damaged = bytearray(data)
        if trial % 2:
            damaged = damaged[:rng.integers(len(data))]
        else:
            for offset in rng.integers(0, len(data), size=3):
                damaged[offset] = rng.integers(256)
        path.write_bytes(bytes(damaged))
        try:
            read_curves(path)
        except HairFormatError as error:
            assert_plain(str(error), path)


# ---------------------------------------------------------------- time-sampled animations


def sample(points, counts, basis):
    """The file's curves as dense polylines, one array per curve."""
    dense, dense_counts, _ = evaluate_cubic(points, counts, basis=basis, wrap="nonperiodic",
                                            samples_per_segment=16)
    return np.split(dense, np.cumsum(dense_counts)[:-1])


def exact(groom):
    bezier, counts = quadratic_to_cubic_bezier(groom.control_points, groom.strands.counts)
    return sample(bezier, counts, "bezier")


def to_polyline(points, line):
    """Each point's distance to the polyline ``line`` (to the segments beside its nearest vertex:
    the polylines are dense and smooth)."""
    _, nearest = cKDTree(line).query(points)
    out = np.full(len(points), np.inf)
    for step in (-1, 0):  # the segment before the nearest vertex and the one after
        first = np.clip(nearest + step, 0, len(line) - 2)
        a, b = line[first], line[first + 1]
        t = np.clip(np.einsum("ij,ij->i", points - a, b - a) / np.einsum("ij,ij->i", b - a, b - a),
                    0, 1)
        out = np.minimum(out, np.linalg.norm(points - (a + t[:, None] * (b - a)), axis=1))
    return out


def hausdorff(a, b):
    """Both ways, each curve's points against the other as a polyline."""
    return max(to_polyline(a, b).max(), to_polyline(b, a).max())


@pytest.fixture(scope="module")
def curly_animation():
    """A curly groom (many control points: the fit pays) under gravity for a few frames."""
    params = HairParams(base="sphere", clusters=4, strands_per_cluster=4, parts=6,
                        length_range=22.0, thickness=0.7, taper=0.5, seed=3,
                        modifiers=[{"type": "curl", "radius": 3.5, "frequency": 0.07},
                                   {"type": "frizz", "amplitude": 0.6, "frequency": 0.3}])
    return simulate(grow(params), seconds=0.2)


#: How far an animation's linear curves stray from the exact NURBS centrelines, of the strand's
#: largest radius. They are the tube's own samples along the strand (what hairvtk draws: one ring
#: a point), measured 0.66 on this curled and frizzed groom's worst strand and frame.
LINEAR_ERROR = 1.0


@pytest.mark.parametrize("suffix", [".usdc", ".usda"])
def test_an_animation_samples_only_what_changes_and_reads_back_to_its_frames(
        tmp_path, curly_animation, suffix):
    animation = curly_animation
    path = animation.save(tmp_path / f"a{suffix}")
    stage = Usd.Stage.Open(str(path))
    curves = UsdGeom.BasisCurves(stage.GetPrimAtPath(STRANDS_PATH))
    frames = [float(i) for i in range(animation.n_frames)]
    # what Unreal makes a groom cache of: points at whole time codes, one count layout
    assert curves.GetPointsAttr().GetTimeSamples() == frames
    assert curves.GetExtentAttr().GetTimeSamples() == frames
    assert stage.GetTimeCodesPerSecond() == animation.fps
    sampled = [a.GetName() for a in curves.GetPrim().GetAttributes() if a.GetNumTimeSamples()]
    assert sorted(sampled) == ["extent", "points"]  # widths, counts, ids: one value each
    assert curves.GetTypeAttr().Get() == "linear"  # Unreal reads points as vertices
    assert check_compliance(path) == []
    counts = np.asarray(curves.GetCurveVertexCountsAttr().Get())
    radius = np.asarray(animation.rest.radius).reshape(-1)
    n_control = animation.rest.strands.counts
    largest = np.maximum.reduceat(radius, np.concatenate([[0], np.cumsum(n_control)[:-1]]))
    worst = 0.0
    for i in range(animation.n_frames):  # each frame read back is that frame's hair
        frame = animation.frame(i)
        points, frame_counts, _ = strand_points(frame)
        np.testing.assert_array_equal(counts, frame_counts)
        read = np.asarray(curves.GetPointsAttr().Get(i), dtype=np.float32)
        np.testing.assert_array_equal(read, points)
        lines = np.split(read.astype(float), np.cumsum(counts)[:-1])
        for strand, (mine, theirs) in enumerate(zip(lines, exact(frame))):
            worst = max(worst, hausdorff(mine, theirs) / largest[strand])
    assert worst <= LINEAR_ERROR
    # and the last frame is not the first
    assert np.abs(np.asarray(curves.GetPointsAttr().Get(animation.n_frames - 1))
                  - np.asarray(curves.GetPointsAttr().Get(0))).max() > 0.1


def test_widths_are_time_sampled_only_once_they_change(tmp_path):
    groom = grow(HairParams(**SMALL))
    points, counts = groom.strands.points, groom.strands.counts
    radius = np.full(len(points), 0.1)
    moved = [(points + i, None) for i in range(5)]
    still = write_usd(tmp_path / "still.usdc", points, counts, radius=radius, up_axis="Y",
                      meters_per_unit=0.01, frames=moved, fps=10)
    thicker = [(p, None if i < 3 else radius * 2) for i, (p, _) in enumerate(moved)]
    grows = write_usd(tmp_path / "grows.usdc", points, counts, radius=radius, up_axis="Y",
                      meters_per_unit=0.01, frames=thicker, fps=10)
    stage = Usd.Stage.Open(str(still))  # kept: its prims live as long as it does
    widths = UsdGeom.BasisCurves(stage.GetPrimAtPath(STRANDS_PATH)).GetWidthsAttr()
    assert widths.GetNumTimeSamples() == 0
    stage = Usd.Stage.Open(str(grows))
    widths = UsdGeom.BasisCurves(stage.GetPrimAtPath(STRANDS_PATH)).GetWidthsAttr()
    assert widths.GetTimeSamples() == [0.0, 1.0, 2.0, 3.0, 4.0]
    for i, want in enumerate([0.2, 0.2, 0.2, 0.4, 0.4]):
        np.testing.assert_allclose(widths.Get(i), want, rtol=1e-6)


def test_frames_that_do_not_move_cost_no_more_file(tmp_path):
    """A crate file keeps one copy of equal samples: still frames are nearly free."""
    groom = grow(HairParams(**SMALL, modifiers=[{"type": "interpolate", "count": 400}]))
    points, counts = groom.strands.points, groom.strands.counts
    one = write_usd(tmp_path / "one.usdc", points, counts, radius=0.1, up_axis="Y",
                    meters_per_unit=0.01, frames=[(points, None)], fps=10)
    still = write_usd(tmp_path / "still.usdc", points, counts, radius=0.1, up_axis="Y",
                      meters_per_unit=0.01, frames=[(points, None)] * 30, fps=10)
    moving = write_usd(tmp_path / "moving.usdc", points, counts, radius=0.1, up_axis="Y",
                       meters_per_unit=0.01, frames=[(points + i, None) for i in range(30)],
                       fps=10)
    assert still.stat().st_size < 1.1 * one.stat().st_size
    assert moving.stat().st_size > 10 * one.stat().st_size
    stage = Usd.Stage.Open(str(still))
    points_attr = UsdGeom.BasisCurves(stage.GetPrimAtPath(STRANDS_PATH)).GetPointsAttr()
    assert points_attr.GetNumTimeSamples() == 30
    np.testing.assert_array_equal(np.asarray(points_attr.Get(29)), points.astype(np.float32))


@pytest.mark.parametrize("suffix", [".usdc", ".usda"])
def test_frames_go_to_the_file_as_they_are_made(tmp_path, suffix):
    """The write holds a few frames: the crate file grows on disk while frames are made."""
    groom = grow(HairParams(**SMALL, modifiers=[{"type": "interpolate", "count": 2000}]))
    points, counts = groom.strands.points, groom.strands.counts
    sizes = []

    def frames():
        for i in range(24):
            crates = list(tmp_path.glob(".*.hairvtk-*.tmp.usdc"))
            sizes.append(crates[0].stat().st_size if crates else 0)
            yield points + i, None

    path = write_usd(tmp_path / f"hair{suffix}", points, counts, radius=0.1, up_axis="Y",
                     meters_per_unit=0.01, frames=frames(), fps=10)
    frame_bytes = points.size * 4
    assert sizes[-1] > 16 * frame_bytes  # 20 of the 24 frames already in the file
    assert not list(tmp_path.glob(".*.tmp*"))  # and nothing left beside the file
    stage = Usd.Stage.Open(str(path))
    attr = UsdGeom.BasisCurves(stage.GetPrimAtPath(STRANDS_PATH)).GetPointsAttr()
    np.testing.assert_allclose(np.asarray(attr.Get(23)), points + 23, rtol=1e-6)
