"""Our USD grooms in a real Blender (the ``bpy`` wheel, in a venv of its own: it pins numpy < 2):
hair curves whose ``surface_uv_coordinate`` is the groom's ``root_uv``, attached to the base so
that Blender's own Snap to Surface moves no root, and an animation that plays its frames."""

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("pxr")

from hairvtk import HairParams, grow, load, simulate  # noqa: E402
from hairvtk.io import export  # noqa: E402
from hairvtk.io.hair import write_hair  # noqa: E402
from hairvtk.io.pipeline import groom_attributes, groom_size, strand_points  # noqa: E402

SCRIPT = Path(__file__).with_name("blender_usd.py")
CHILDREN = [{"type": "interpolate", "count": 120, "keep_guides": True, "neighbors": 4}]
#: How far a root may move when Blender snaps it to its surface, of the groom's size.
WITHIN = 1e-5


@pytest.fixture(scope="module")
def imported(blender_python, tmp_path_factory):
    folder = tmp_path_factory.mktemp("blender")
    grown = grow(HairParams(base="sphere", clusters=6, strands_per_cluster=4, parts=4, taper=0.4,
                            modifiers=CHILDREN))
    rng = np.random.default_rng(8)
    d = rng.normal(size=(90, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    roots = 30 * d * (1 + 0.005 * rng.normal(size=(90, 1)))  # a scan: a little off its sphere
    scan = write_hair(folder / "scan.hair", np.stack([roots + 3 * k * d for k in range(4)],
                                                     axis=1).reshape(-1, 3),
                      counts=np.full(90, 4), thickness=0.1)
    loaded = load(scan, base="sphere")
    animation = simulate(grow(HairParams(base="sphere", clusters=3, strands_per_cluster=3,
                                         parts=4, modifiers=CHILDREN)), seconds=0.2)
    files = [export(grown, folder / "grown.usdc"), export(loaded, folder / "loaded.usda"),
             animation.save(folder / "animation.usdc")]
    out = folder / "blender.npz"
    done = subprocess.run([str(blender_python), str(SCRIPT), str(out), *map(str, files)],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-2000:]
    with np.load(out) as saved:
        return {"grooms": [grown, loaded, animation.rest], "animation": animation,
                "saved": dict(saved)}


@pytest.mark.parametrize("index", [0, 1, 2], ids=["grown", "loaded", "animation"])
def test_blender_imports_hair_curves_with_the_groom_s_root_uv(imported, index):
    groom, saved = imported["grooms"][index], imported["saved"]
    values = groom_attributes(groom)
    objects = json.loads(str(saved[f"{index}:objects"]))
    kinds = {name: kind for name, kind, _ in objects}
    assert kinds["Strands"] == "CURVES" and kinds["Base"] == "MESH"
    assert "Guides" not in kinds  # purpose "guide": Blender's import leaves them out
    np.testing.assert_array_equal(np.diff(saved[f"{index}:curves"]), values["counts"])
    np.testing.assert_array_equal(saved[f"{index}:position"], values["points"])
    np.testing.assert_allclose(saved[f"{index}:surface_uv_coordinate"],
                               groom.root_uv.astype(np.float32), rtol=0, atol=1e-7)
    np.testing.assert_array_equal(saved[f"{index}:rest_position"], values["points"])
    widths = values["widths"]
    np.testing.assert_allclose(saved[f"{index}:radius"],
                               np.broadcast_to(widths.values / 2, (len(values["points"]),)),
                               rtol=1e-6)
    np.testing.assert_array_equal(saved[f"{index}:groom_id"], np.arange(groom.n_strands))
    assert saved[f"{index}:uv_maps"].tolist() == ["st"]


@pytest.mark.parametrize("index", [0, 1, 2], ids=["grown", "loaded", "animation"])
def test_snapping_to_the_surface_moves_no_root(imported, index):
    """Attached to the base, Blender's Snap to Deformed Surface (by surface_uv_coordinate) and
    Snap to Nearest Surface leave every root where it is."""
    groom, saved = imported["grooms"][index], imported["saved"]
    size = groom_size(groom)
    first = saved[f"{index}:curves"][:-1]
    before = saved[f"{index}:position"][first].astype(float)
    for mode in ("deform", "nearest"):
        after = saved[f"{index}:snap_{mode}"][first].astype(float)
        moved = np.linalg.norm(after - before, axis=1).max() / size
        assert moved <= WITHIN, (mode, moved)


def test_the_guides_are_told_apart(imported):
    groom, saved = imported["grooms"][0], imported["saved"]
    np.testing.assert_array_equal(saved["0:guide"], groom.strands.curve_data["guide"])
    assert saved["0:guide"][:24].tolist() == [1] * 24 and saved["0:guide"][24:].sum() == 0


def test_the_animation_plays_its_frames(imported):
    animation, saved = imported["animation"], imported["saved"]
    start, end = saved["2:frames"].tolist()
    assert end - start == animation.n_frames - 1
    for frame in (start, (start + end) // 2, end):
        points, _, _ = strand_points(animation.frame(frame - start))
        np.testing.assert_allclose(saved[f"2:position@{frame}"], points, rtol=0, atol=1e-4)
    assert np.abs(saved[f"2:position@{end}"] - saved[f"2:position@{start}"]).max() > 0.1
