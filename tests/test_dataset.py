"""``hairvtk dataset``: the cameras read back from COLMAP's text files as COLMAP defines them,
the groom's points projected into the masks, the orientation maps against the projected
strand tangents, the depth of the base against the exact ray-sphere distance."""

import json
import math

import numpy as np
import pytest
from PIL import Image

from hairvtk import grow, load_preset
from hairvtk.cli import main
from hairvtk.io.colmap import quaternion_to_rotation, rotation_to_quaternion
from hairvtk.mesh.camera import View
from hairvtk.view.dataset import (
    angle_colors,
    decode_angles,
    image_angles,
    orientation_image,
    pinhole,
    project,
    sphere_views,
    write_dataset,
)

SIZE = (480, 360)  # not square: fx = fy, cx != cy
SPHERE = 250.0  # the paper's Figure 13 base


@pytest.fixture(scope="module")
def groom():
    """The paper's Figure 13 (messy hair on a sphere) with a fifth of its clusters."""
    return grow(load_preset("fig13"), clusters=20, base_resolution=120, tessellate=False)


@pytest.fixture(scope="module")
def dataset(groom, tmp_path_factory):
    folder = tmp_path_factory.mktemp("dataset") / "views"
    manifest = write_dataset(groom, folder, n_views=3, window_size=SIZE, seed=11, progress=False)
    return folder, manifest


# ---------------------------------------------------------------- reading it as COLMAP would


def read_colmap(folder):
    """cameras.txt and images.txt, parsed as COLMAP's documentation lays them out."""
    lines = [line for line in (folder / "sparse/0/cameras.txt").read_text().splitlines()
             if line and not line.startswith("#")]
    assert len(lines) == 1
    camera_id, model, width, height, fx, fy, cx, cy = lines[0].split()
    assert (camera_id, model) == ("1", "PINHOLE")
    K = np.array([[float(fx), 0, float(cx)], [0, float(fy), float(cy)], [0, 0, 1]])
    body = (folder / "sparse/0/images.txt").read_text().splitlines()
    body = [line for line in body if not line.startswith("#")]
    images = {}
    for image_line, points_line in zip(body[0::2], body[1::2]):
        fields = image_line.split()
        qw, qx, qy, qz, tx, ty, tz = map(float, fields[1:8])
        assert fields[8] == "1" and points_line == ""
        w, x, y, z = np.array([qw, qx, qy, qz]) / np.linalg.norm([qw, qx, qy, qz])
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                      [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                      [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        images[fields[9]] = (R, np.array([tx, ty, tz]))
    assert (folder / "sparse/0/points3D.txt").exists()
    return (int(width), int(height)), K, images


def colmap_project(points, K, R, t):
    camera = points @ R.T + t
    return (camera[:, :2] / camera[:, 2:]) @ K[:2, :2].T + K[:2, 2], camera[:, 2]


def views_of(folder):
    _, K, images = read_colmap(folder)
    for name, (R, t) in images.items():
        mask = np.asarray(Image.open(folder / "masks" / name)) > 127
        orientation = np.asarray(Image.open(folder / "orientation" / name)).astype(float)
        depth = np.load(folder / "depth" / name.replace(".png", ".npy"))
        yield name, K, R, t, mask, orientation / 180.0 * np.pi, depth


def groom_samples(folder, dense=4):
    """The groom's centrelines from groom.npz: a cubic spline through each strand's points (at
    even parameters, as they were sampled) evaluated ``dense`` times as often, its unit
    tangents, and the radius."""
    from scipy.interpolate import make_interp_spline

    with np.load(folder / "groom.npz") as archive:
        points, counts, radius = archive["points"], archive["counts"], archive["radius"]
    m = int(counts[0])
    assert np.all(counts == m)
    strands = points.reshape(-1, m, 3).astype(np.float64)
    spline = make_interp_spline(np.linspace(0, 1, m), strands, k=3, axis=1)
    u = np.linspace(0, 1, dense * (m - 1) + 1)
    tangents = spline.derivative()(u)
    tangents /= np.linalg.norm(tangents, axis=-1, keepdims=True)
    r = np.interp(u, np.linspace(0, 1, m), np.arange(m)).round().astype(int)  # nearest sample's
    radius = radius.reshape(-1, m)[:, r]
    return spline(u).reshape(-1, 3), tangents.reshape(-1, 3), radius.reshape(-1)


def visible(pixels, depth_of_points, radius, depth_map):
    """Points inside the image, in front of what the depth map saw there by at most a tube."""
    h, w = depth_map.shape
    col, row = np.floor(pixels[:, 0]).astype(int), np.floor(pixels[:, 1]).astype(int)
    inside = (col >= 0) & (col < w) & (row >= 0) & (row < h)
    seen = np.zeros(len(pixels), bool)
    d = depth_map[row[inside], col[inside]]
    seen[inside] = (d > 0) & (depth_of_points[inside] - d <= 2.0 * radius[inside]
                              + 1e-4 * depth_of_points[inside])
    return seen, row, col


# ---------------------------------------------------------------- the maths


def test_quaternions_round_trip_and_match_a_known_rotation():
    rng = np.random.default_rng(0)
    q = rng.normal(size=(500, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1
    R = quaternion_to_rotation(q)
    np.testing.assert_allclose(np.einsum("nij,nkj->nik", R, R), np.broadcast_to(np.eye(3), R.shape),
                               atol=1e-12)
    np.testing.assert_allclose(rotation_to_quaternion(R), q, atol=1e-12)
    half_turn = np.diag([1.0, -1.0, -1.0])  # 180 degrees about x: the w = 0 case
    np.testing.assert_allclose(rotation_to_quaternion(half_turn), [0, 1, 0, 0], atol=1e-15)


def test_pinhole_projects_as_the_view_does():
    """hairvtk's View.project (VTK's camera model, y up from the centre) and the pinhole camera
    (y down from the corner) put random points on the same pixels."""
    rng = np.random.default_rng(1)
    for view in sphere_views([1.0, -2.0, 3.0], 5.0, 6, rng=rng, window_size=SIZE):
        K, R, t = pinhole(view, SIZE)
        points = view.focal_point + rng.normal(scale=3.0, size=(50, 3))
        pixels, depth = project(points, K, R, t)
        vtk = view.project(points, SIZE)
        np.testing.assert_allclose(pixels[:, 0], vtk[:, 0] + SIZE[0] / 2, atol=1e-9)
        np.testing.assert_allclose(pixels[:, 1], SIZE[1] / 2 - vtk[:, 1], atol=1e-9)
        np.testing.assert_allclose(depth, view.depth(points), atol=1e-9)
        np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)


def test_views_are_on_a_sphere_looking_at_the_centre_and_seeded():
    center = np.array([3.0, 1.0, -2.0])
    views = sphere_views(center, 2.0, 200, rng=np.random.default_rng(5), window_size=SIZE)
    distances = [np.linalg.norm(v.position - center) for v in views]
    np.testing.assert_allclose(distances, distances[0])
    assert all(np.allclose(v.focal_point, center) for v in views)
    directions = np.array([(v.position - center) / distances[0] for v in views])
    assert np.abs(directions.mean(axis=0)).max() < 0.15  # spread over the sphere
    again = sphere_views(center, 2.0, 200, rng=np.random.default_rng(5), window_size=SIZE)
    assert all(np.array_equal(a.position, b.position) for a, b in zip(views, again))
    # the sphere fits the narrower (vertical) field of view
    half = math.radians(views[0].view_angle) / 2
    assert math.asin(2.0 / distances[0]) < half


def test_angles_encode_and_decode():
    angles = np.linspace(0, np.pi, 721)[:-1]
    mask, decoded = decode_angles(angle_colors(angles)[None])
    assert mask.all()
    error = np.abs(np.mod(decoded[0] - angles + np.pi / 2, np.pi) - np.pi / 2)
    assert error.max() < math.radians(0.5)
    bins = orientation_image(angles[None], np.ones((1, len(angles)), bool))[0]
    assert bins.max() == 179 and bins[0] == 0 and bins[360] == 90


def test_image_angles_follow_neuralhaircut_convention():
    """Vertical in the image is 0, horizontal pi/2; the direction is (sin, cos) in pixels."""
    view = View(np.array([0, 0, 10.0]), np.zeros(3), np.array([0, 1.0, 0]), 30.0)
    K, R, t = pinhole(view, SIZE)
    points = np.zeros((3, 3))
    tangents = np.array([[0, 1.0, 0], [1.0, 0, 0], [1.0, -1.0, 0]])  # up, right, right-down
    np.testing.assert_allclose(image_angles(points, tangents, K, R, t),
                               [0.0, np.pi / 2, np.pi / 4], atol=1e-12)


# ---------------------------------------------------------------- the dataset


def test_the_folder_holds_what_the_issue_names(dataset):
    folder, manifest = dataset
    names = [f"{i:03d}.png" for i in range(3)]
    for sub in ("images", "masks", "orientation"):
        assert sorted(p.name for p in (folder / sub).iterdir()) == names
    assert sorted(p.name for p in (folder / "depth").iterdir()) == [n[:-4] + ".npy" for n in names]
    assert json.loads((folder / "dataset.json").read_text()) == manifest
    image = Image.open(folder / "images" / names[0])
    assert image.size == SIZE and image.mode == "RGB"
    assert Image.open(folder / "masks" / names[0]).mode == "L"
    assert np.load(folder / "depth" / "000.npy").dtype == np.float32
    size, _, images = read_colmap(folder)
    assert size == SIZE and list(images) == names
    assert manifest["groom"]["meters_per_unit"] == 0.01 and manifest["seed"] == 11


def test_groom_points_land_inside_the_masks(dataset):
    """99 % or more of the visible points of the groom, projected with cameras.txt and
    images.txt, fall in the hair mask; and the mask is the hair: 99 % of its pixels lie within
    a tube's width of a visible point."""
    from scipy.spatial import cKDTree

    folder, _ = dataset
    points, _, radius = groom_samples(folder)
    for name, K, R, t, mask, _, depth in views_of(folder):
        pixels, z = colmap_project(points, K, R, t)
        seen, row, col = visible(pixels, z, radius, depth)
        assert seen.sum() > 2000
        inside = mask[row[seen], col[seen]].mean()
        assert inside >= 0.99, (name, inside)
        width = (radius * K[0, 0] / z)[seen].max()
        hair = np.column_stack(np.nonzero(mask))[:, ::-1] + 0.5  # (x, y) pixel centres
        near = cKDTree(pixels[seen]).query(hair, distance_upper_bound=width + 1.5)[0]
        assert np.isfinite(near).mean() >= 0.99, name


def test_orientation_maps_follow_the_projected_tangents(dataset):
    """On 95 % of the hair pixels a visible centreline sample lands on, the orientation map
    is within 10 degrees of that sample's tangent projected with the COLMAP camera."""
    folder, _ = dataset
    points, tangents, radius = groom_samples(folder)
    for name, K, R, t, mask, orientation, depth in views_of(folder):
        pixels, z = colmap_project(points, K, R, t)
        step, _ = colmap_project(points + 1e-3 * tangents, K, R, t)
        delta = step - pixels
        angle = np.mod(np.arctan2(delta[:, 0], delta[:, 1]), np.pi)
        seen, row, col = visible(pixels, z, radius, depth)
        seen &= mask[np.clip(row, 0, SIZE[1] - 1), np.clip(col, 0, SIZE[0] - 1)]
        pixel = row[seen] * SIZE[0] + col[seen]
        order = np.lexsort((z[seen], pixel))  # per pixel, the nearest sample first
        first = np.unique(pixel[order], return_index=True)[1]
        chosen = np.flatnonzero(seen)[order[first]]
        found = orientation[row[chosen], col[chosen]]
        error = np.abs(np.mod(found - angle[chosen] + np.pi / 2, np.pi) - np.pi / 2)
        assert len(chosen) > 1000
        assert (error <= math.radians(10)).mean() >= 0.95, name


def test_depth_is_the_camera_depth(groom, dataset):
    """Where the base sphere is seen (depth, no hair), the depth map is the exact ray-sphere
    distance along the camera's z, to a thousandth of it."""
    folder, _ = dataset
    for name, K, R, t, mask, _, depth in views_of(folder):
        rows, cols = np.nonzero((depth > 0) & ~mask)
        rays = np.column_stack([(cols + 0.5 - K[0, 2]) / K[0, 0], (rows + 0.5 - K[1, 2]) / K[1, 1],
                                np.ones(len(rows))])  # camera space, z = 1
        centre = R @ np.zeros(3) + t  # the sphere's centre (the origin) in the camera
        a = (rays * rays).sum(1)
        b = -2 * rays @ centre
        c = centre @ centre - SPHERE ** 2
        hit = b * b - 4 * a * c >= 0
        z = (-b[hit] - np.sqrt(b[hit] ** 2 - 4 * a[hit] * c)) / (2 * a[hit])
        assert hit.mean() > 0.99 and len(z) > 1000
        close = np.abs(depth[rows[hit], cols[hit]] - z) <= 1e-3 * z
        assert close.mean() > 0.98, name


def test_png_depth_with_its_scale_and_the_same_cameras(groom, dataset, tmp_path):
    folder, _ = dataset
    other = tmp_path / "png"
    second = write_dataset(groom, other, n_views=2, window_size=SIZE, seed=11, depth_format="png",
                           progress=False)
    scale = second["depth"]["scale"]
    counts = np.asarray(Image.open(other / "depth" / "000.png"))
    assert counts.dtype == np.uint16
    reference = np.load(folder / "depth" / "000.npy")
    seen = reference > 0
    np.testing.assert_array_equal(counts > 0, seen)
    np.testing.assert_allclose(counts[seen] * scale, reference[seen], atol=scale)
    first_lines = (folder / "sparse/0/images.txt").read_text().splitlines()[4]
    assert (other / "sparse/0/images.txt").read_text().splitlines()[4] == first_lines  # seeded
    np.testing.assert_array_equal(np.asarray(Image.open(other / "images" / "001.png")),
                                  np.asarray(Image.open(folder / "images" / "001.png")))


def test_an_interrupted_dataset_leaves_nothing(tmp_path, monkeypatch):
    from hairvtk.io import atomic

    calls = []
    real = atomic.save_png

    def failing(path, image, **kwargs):
        calls.append(path)
        if len(calls) == 5:
            raise KeyboardInterrupt
        return real(path, image, **kwargs)

    monkeypatch.setattr(atomic, "save_png", failing)
    with pytest.raises(KeyboardInterrupt):
        write_dataset(grow(clusters=2, strands_per_cluster=3, parts=3), tmp_path / "cut",
                      n_views=3, window_size=(64, 48), progress=False)
    assert list(tmp_path.iterdir()) == []


def test_cli_dataset_with_a_progress_bar(tmp_path, capsys):
    out = tmp_path / "d"
    assert main(["dataset", "--clusters", "3", "--strands-per-cluster", "4", "--parts", "3",
                 "-o", str(out), "--views", "2", "--window-size", "64", "48", "--seed", "4",
                 "--depth", "png"]) == 0
    captured = capsys.readouterr()
    assert "wrote" in captured.out and "2 views of 64x48" in captured.out
    manifest = json.loads((out / "dataset.json").read_text())
    assert manifest["views"] == 2 and manifest["depth"]["format"] == "png"
    assert manifest["groom"]["describe"]["clusters"] == 3
    assert manifest["seed"] == 4 and manifest["groom"]["describe"]["seed"] == 0  # cameras only
    import sys

    from hairvtk.view.dataset import write_dataset as write

    groom = grow(clusters=2, strands_per_cluster=2, parts=2)
    write(groom, tmp_path / "bar", n_views=3, window_size=(32, 32), progress=True)
    err = capsys.readouterr().err
    assert "views" in err and "3/3" in err
    assert sys.stderr is not None


@pytest.mark.parametrize("argv, match", [
    (["--views", "0"], "--views must be an integer from 1 to 10000, got 0"),
    (["--views", "many"], "--views"),
    (["--seed", "-1"], "--seed must be an integer >= 0, got -1"),
    (["--depth", "tiff"], "--depth"),
    (["--window-size", "8", "8"], "--window-size"),
    (["--window-size", "5000", "100"], "--window-size must be at most 4096 4096"),
    (["-o", "{full}"], "must be a new or empty folder"),
    (["-o", "{missing}/d"], "parent folder does not exist"),
    (["-o", "{file}"], "is a file, not a folder"),
    (["{tmp}/damaged.tfx"], "is not a valid .tfx file"),
])
def test_cli_errors_are_one_line_and_leave_nothing(tmp_path, capsys, argv, match):
    full = tmp_path / "full"
    full.mkdir()
    (full / "keep.txt").write_text("mine")
    (tmp_path / "file").write_text("x")
    (tmp_path / "damaged.tfx").write_bytes(bytes(50))
    values = {"full": full, "missing": tmp_path / "missing", "file": tmp_path / "file",
              "tmp": tmp_path}
    argv = [a.format(**values) for a in argv]
    base = ["dataset", "--clusters", "2", "--strands-per-cluster", "2", "--parts", "2"]
    if argv[0].endswith(".tfx"):
        base = ["dataset"]
    if "-o" not in argv:
        argv += ["-o", str(tmp_path / "out")]
    if "--views" not in argv:
        argv += ["--views", "2"]
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(base + argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("hairvtk: error: ") and err.count("\n") == 1 and match in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert [p.name for p in full.iterdir()] == ["keep.txt"]
