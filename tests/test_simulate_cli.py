"""``hairvtk simulate``: the files it writes, and the bad values it refuses in one line."""

import builtins
import json

import numpy as np
import pytest

from hairvtk.cli import main

GROOM = ["none", "--clusters", "2", "--strands-per-cluster", "2", "--parts", "4"]


def test_npz_holds_every_frame(tmp_path, capsys):
    out = tmp_path / "hair.npz"
    assert main(["simulate", *GROOM, "--seconds", "0.5", "--fps", "10", "--wind", "-200,0,0",
                 "-o", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    data = np.load(out)
    assert data["points"].shape == (6, 20, 3) and data["points"].dtype == np.float32
    assert data["counts"].tolist() == [5] * 4
    np.testing.assert_allclose(data["times"], np.arange(6) / 10)
    settings = json.loads(str(data["settings"]))
    assert settings["wind"] == [-200.0, 0.0, 0.0] and settings["substeps"] == 12
    assert not np.array_equal(data["points"][0], data["points"][-1])


def test_usd_is_time_sampled_basis_curves(tmp_path):
    pytest.importorskip("pxr")
    from pxr import Usd, UsdGeom

    out = tmp_path / "hair.usda"
    assert main(["simulate", *GROOM, "--seconds", "0.2", "-o", str(out)]) == 0
    stage = Usd.Stage.Open(str(out))
    curves = UsdGeom.BasisCurves(stage.GetPrimAtPath("/Groom/Hair/Strands"))
    assert curves.GetPointsAttr().GetTimeSamples() == [float(i) for i in range(7)]
    assert stage.GetTimeCodesPerSecond() == 30 and stage.GetEndTimeCode() == 6
    assert curves.GetWidthsAttr().Get() is not None
    assert stage.GetPrimAtPath("/Groom/Base").IsValid()
    assert UsdGeom.GetStageMetersPerUnit(stage) == pytest.approx(0.01)
    first = np.array(curves.GetPointsAttr().Get(0))
    last = np.array(curves.GetPointsAttr().Get(6))
    assert np.abs(first - last).max() > 0.1


def test_the_time_sampled_usd_passes_usd_core_validators(tmp_path):
    pytest.importorskip("pxr")
    from hairvtk.io.usd import check_compliance

    out = tmp_path / "hair.usdc"
    assert main(["simulate", *GROOM, "--seconds", "0.1", "-o", str(out)]) == 0
    assert check_compliance(out) == []  # usdchecker's rules


@pytest.mark.parametrize("options, message", [
    (["--seconds", "-1"], "--seconds must be > 0"),
    (["--seconds", "x"], "--seconds must be a number, got 'x'"),
    (["--seconds", "1", "--fps", "0"], "--fps must be > 0"),
    (["--seconds", "1", "--substeps", "2.5"], "--substeps must be an integer"),
    (["--seconds", "1", "--gravity", "0,-9"], "--gravity must be three numbers X,Y,Z"),
    (["--seconds", "1", "--wind", "1,nan,0"], "--wind must be three numbers"),
    (["--seconds", "1", "--turbulence", "-1"], "--turbulence must be >= 0"),
    (["--seconds", "1", "--stiffness", "-1"], "--stiffness must be >= 0"),
    (["--seconds", "1", "--damping", "inf"], "--damping must be"),
    (["--seconds", "1", "--stiffness", "1", "--rigidity", "2"], "give one"),
    (["--seconds", "1", "--workers", "2"], "--workers and --scheduler render video"),
    (["--seconds", "1", "--parts", "0"], "--parts must be"),
])
def test_bad_values_one_line_status_2_no_file(tmp_path, capsys, options, message):
    out = tmp_path / "hair.npz"
    assert main(["simulate", *GROOM, *options, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_a_bad_output_suffix_is_refused_first(tmp_path, capsys):
    assert main(["simulate", *GROOM, "--seconds", "1", "-o", str(tmp_path / "a.png")]) == 2
    assert "--output" in capsys.readouterr().err


def test_a_missing_video_extra_says_what_to_install(tmp_path, capsys, monkeypatch):
    real = builtins.__import__

    def no_imageio(name, *args, **kwargs):
        if name.startswith("imageio"):
            raise ImportError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_imageio)
    out = tmp_path / "hair.mp4"
    assert main(["simulate", *GROOM, "--seconds", "0.2", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "pip install 'hairvtk[video]'" in err and err.count("\n") == 1
    assert not out.exists()


def test_gif_frames_move(tmp_path):
    iio = pytest.importorskip("imageio.v3")
    out = tmp_path / "hair.gif"
    assert main(["simulate", *GROOM, "--seconds", "0.3", "--fps", "10", "--wind", "600,0,0",
                 "--window-size", "96", "72", "-o", str(out)]) == 0
    frames = iio.imread(out, index=None)
    assert frames.shape[0] == 4 and frames.shape[1:3] == (72, 96)
    assert np.abs(frames[0].astype(int) - frames[-1]).max() > 0


def test_mp4_rendered_on_the_dask_cluster(tmp_path, local_client):
    iio = pytest.importorskip("imageio.v3")
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "hair.mp4"
    assert main(["simulate", *GROOM, "--seconds", "0.3", "--fps", "10", "--window-size", "96",
                 "72", "--scheduler", local_client.scheduler.address, "-o", str(out)]) == 0
    frames = iio.imread(out, index=None, plugin="FFMPEG")
    assert frames.shape[0] == 4


def test_a_usd_file_says_its_unit_and_gravity_follows_it(tmp_path):
    pytest.importorskip("pxr")
    from hairvtk import HairParams, grow, load, simulate
    from hairvtk.io.usd_write import write_usd

    groom = grow(HairParams(clusters=2, strands_per_cluster=2, parts=4))
    path = tmp_path / "metres.usda"
    write_usd(path, groom.strands.points, groom.strands.counts, radius=0.01, meters_per_unit=1.0,
              up_axis="Z")
    loaded = load(path)
    assert loaded.metadata["meters_per_unit"] == 1.0 and loaded.metadata["up_axis"] == "Z"
    np.testing.assert_allclose(simulate(loaded, seconds=0.1).settings["gravity"], [0, 0, -9.80665])


def test_a_video_comes_out_at_the_size_the_help_gives(tmp_path, capsys):
    """One default (640 x 480) for --window-size, and ``simulate --help`` says it."""
    iio = pytest.importorskip("imageio.v3")
    assert main(["simulate", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--window-size W H video frame size in pixels (default: 640 480)" in text
    assert "1024 768" not in text and "1024 x 768" not in text
    out = tmp_path / "hair.gif"
    assert main(["simulate", *GROOM, "--seconds", "0.1", "--fps", "10", "-o", str(out)]) == 0
    frames = iio.imread(out, index=None)
    assert frames.shape[1:3] == (480, 640)


def test_npz_guides_and_their_counts_agree_for_a_file_of_long_strands(tmp_path):
    """A file's strands of more points than a chain has: ``guides`` are the chains' frames."""
    from hairvtk import Groom, simulate

    t = np.linspace(0.0, 1.0, 50)
    strand = np.column_stack([np.zeros_like(t), 40 * t, 3 * np.sin(12 * t)])
    groom = Groom.from_curves(np.concatenate([strand, strand + [10.0, 0, 0]]), [50, 50],
                              radius=0.3)
    out = tmp_path / "file.npz"
    simulate(groom, seconds=0.2).save(out)
    data = np.load(out)
    assert data["points"].shape[1] == 100 and data["counts"].tolist() == [50, 50]
    assert data["guides"].shape[1] == data["guide_counts"].sum() < 100
    np.testing.assert_array_equal(data["points"][0], groom.strands.points.astype(np.float32))
