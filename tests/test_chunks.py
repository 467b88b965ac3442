"""A groom grown and written in chunks: the same hair as the whole groom, memory by the chunk."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import hairvtk
from hairvtk import HairParams, grow
from hairvtk.cli import main
from hairvtk.groom.chunks import chunk_globals, chunk_memory, chunk_spans, grow_chunks
from hairvtk.groom.growing import grow_guides
from hairvtk.groom.memory import MemoryLimitError, check_steps
from hairvtk.groom.modifiers import clump, modifier_rng, stack_memory
from hairvtk.groom.modifiers.state import State, strand_random

STACK = [{"type": "clump", "tightness": 0.8, "stray": 0.2, "tip_spread": 2.0},
         {"type": "curl", "radius": 0.5, "frequency": 0.05},
         {"type": "cut", "random": 0.3}]


def params(count, stack=STACK, **changes):
    return HairParams(clusters=10, strands_per_cluster=10, parts=6,
                      modifiers=[{"type": "interpolate", "count": count}, *stack], **changes)


def joined(chunks):
    """The chunks' strands as one: points, every point and curve attribute."""
    grooms = [groom for _, groom in chunks]
    strands = [g.strands for g in grooms]
    out = {"points": np.concatenate([s.points for s in strands])}
    for key in strands[0].point_data:
        out[key] = np.concatenate([s.point_data[key] for s in strands])
    for key in strands[0].curve_data:
        out["curve " + key] = np.concatenate([s.curve_data[key] for s in strands])
    return out


def whole(p):
    strands = grow(p, output="curves").strands
    out = {"points": strands.points, **strands.point_data}
    out.update({"curve " + key: value for key, value in strands.curve_data.items()})
    return out


def assert_same(a, b):
    assert a.keys() == b.keys()
    for key in a:  # bit for bit
        assert a[key].dtype == b[key].dtype and np.array_equal(a[key], b[key]), key


@pytest.mark.parametrize("chunk", [1, 7, 250])
def test_chunks_are_the_whole_groom_bit_for_bit(chunk):
    p = params(250)
    assert_same(joined(grow_chunks(p, chunk=chunk)), whole(p))


def test_a_span_alone_is_its_part_of_the_whole_groom():
    """A worker of a groom split between workers grows only its share (its memory grows
    with it, not with the groom): the same strands as the whole groom's, bit for bit."""
    p = params(250)
    grown = whole(p)
    for span in [(0, 83), (83, 166), (166, 250), (101, 102)]:
        ((start, groom),) = grow_chunks(p, chunk=span[1] - span[0], span=span)
        assert start == span[0] and groom.n_strands == span[1] - span[0]
        sliced = {key: value[grown["points"].shape[0] // 250 * span[0]:
                             grown["points"].shape[0] // 250 * span[1]]
                  if not key.startswith("curve ") else value[span[0]:span[1]]
                  for key, value in grown.items()}
        assert_same(joined([(start, groom)]), sliced)
    with pytest.raises(ValueError, match=r"span must be .* got \(5, 5\)"):
        next(grow_chunks(p, chunk=1, span=(5, 5)))


def test_the_composites_workers_grow_their_chunk_alone(monkeypatch):
    """render GROOM --workers: a chunk task grows its own strands, not the groom to slice."""
    from hairvtk.sweep import chunk_tasks, composite

    p = params(120)
    recipe = composite.GroomRecipe(params=p.to_dict())
    monkeypatch.setattr(composite.GroomRecipe, "groom", lambda self: pytest.fail("grew all"))
    chunks = [chunk_tasks.make_chunk(recipe, k, 3) for k in range(3)]
    assert [(c["start"], c["stop"], c["n"]) for c in chunks] == [(0, 40, 120), (40, 80, 120),
                                                                   (80, 120, 120)]
    assert_same(joined([(c["start"], c["groom"]) for c in chunks]), whole(p))
    monkeypatch.undo()
    plain = composite.GroomRecipe(params=HairParams(clusters=4, strands_per_cluster=5,
                                                    parts=4).to_dict())
    assert chunk_tasks.make_chunk(plain, 1, 2)["groom"].n_strands == 10  # no stack: sliced


class Made:
    """Counts the children a stack makes and the root draws its samplers return.

    ``draws``: the rows of each draw of ``total`` points (the children's count).
    """

    def __init__(self, monkeypatch, total):
        from hairvtk.groom import samplers
        from hairvtk.groom.modifiers.interpolate import Interpolate

        self.children, self.draws = [], []
        follow = Interpolate._follow

        def counted_follow(modifier, state, count, *args):
            self.children.append(count)
            return follow(modifier, state, count, *args)
        monkeypatch.setattr(Interpolate, "_follow", counted_follow)
        for sampler in (samplers._PlaneSampler, samplers._NurbsSampler, samplers._MeshSampler):
            draw = sampler.draw

            def counted_draw(self_, n, rng, *args, _draw=draw, **kwargs):
                out = _draw(self_, n, rng, *args, **kwargs)
                if n == total:  # the children's, not the guides' growth
                    self.draws.append(len(out[0]))
                return out
            monkeypatch.setattr(sampler, "draw", counted_draw)


@pytest.mark.parametrize("base", ["plane", "sphere"])
def test_a_span_draws_its_own_roots_alone(monkeypatch, base):
    """A chunk holds its own children's root draws, none of the other children's."""
    p = params(250, stack=[{"type": "curl", "radius": 0.5, "frequency": 0.05}], base=base)
    grown = whole(p)
    made = Made(monkeypatch, 250)
    ((_, groom),) = grow_chunks(p, chunk=40, span=(100, 140))
    assert made.children == [40] and made.draws == [40]
    assert np.array_equal(groom.strands.curve_data["root"], grown["curve root"][100:140])
    assert np.array_equal(groom.strands.curve_data["root_uv"], grown["curve root_uv"][100:140])


def test_a_worker_with_the_shared_sums_grows_only_its_span(monkeypatch):
    """render GROOM --workers: the clump's sums are made once (one task, a chunk at a time)
    and handed to every chunk's task, which grows no child outside its span."""
    from hairvtk.sweep import chunk_tasks, composite

    monkeypatch.setattr(clump, "SUM_BLOCK", 8)  # the pass's chunks are the workers' (200)
    p = params(600)
    recipe = composite.GroomRecipe(params=p.to_dict())
    made = Made(monkeypatch, 600)
    shared = chunk_tasks.make_shared(recipe, 3)
    assert made.children == [200, 200, 200]  # the pass: a chunk at a time, once
    made.children.clear()
    made.draws.clear()
    chunks = [chunk_tasks.make_chunk(recipe, k, 3, shared) for k in range(3)]
    assert made.children == [200, 200, 200] and made.draws == [200, 200, 200]
    assert_same(joined([(c["start"], c["groom"]) for c in chunks]), whole(p))
    # the same sums whatever the pass's chunk
    other = chunk_tasks.make_shared(recipe, 7)
    assert shared.keys() == other.keys() == {"params", ("clump-means", 1)}
    for name, values in shared[("clump-means", 1)].items():
        assert np.array_equal(values, other[("clump-means", 1)][name]), name
    with pytest.raises(ValueError, match="needs the whole groom's cluster means"):
        chunk_tasks.make_chunk(recipe, 0, 3, {"params": shared["params"]})
    with pytest.raises(ValueError, match="shared: what the chunks share was made for other"):
        chunk_tasks.make_chunk(composite.GroomRecipe(params=params(600, seed=2).to_dict()), 0, 3,
                             shared)


def test_nothing_is_shared_without_a_clump_or_a_map(monkeypatch):
    from hairvtk.sweep import chunk_tasks, composite

    recipe = composite.GroomRecipe(params=params(90, stack=[{"type": "cut", "random": 0.3}])
                                   .to_dict())
    made = Made(monkeypatch, 90)
    assert chunk_tasks.make_shared(recipe, 3).keys() == {"params"} and made.children == []
    assert composite.GroomRecipe(path="groom.usdc").shared(3) is None


@pytest.mark.parametrize("base", ["plane", "sphere"])
def test_under_a_density_map_a_span_draws_its_own_blocks(tmp_path, monkeypatch, base):
    """Child i is the i-th candidate the map keeps: the counts a block of candidates keeps
    are made once; a span then draws only the blocks that hold its roots."""
    from skimage import io

    from hairvtk.groom.modifiers import interpolate

    image = np.full((32, 32), 255, np.uint8)
    image[:, :16] = 90  # a darker half
    io.imsave(tmp_path / "map.png", image, check_contrast=False)
    monkeypatch.setattr(interpolate, "CANDIDATE_BLOCK", 64)
    p = params(1000, density_map=str(tmp_path / "map.png"), base=base)
    grown = whole(p)
    shared = chunk_globals(p, chunk=300)
    made = Made(monkeypatch, 1000)
    for span in [(0, 1), (130, 470), (999, 1000)]:
        made.draws.clear()
        ((_, groom),) = grow_chunks(p, chunk=span[1] - span[0], span=span, shared=shared)
        assert made.children[-1] == span[1] - span[0]
        assert sum(made.draws) <= span[1] - span[0] + 2 * 64 * 255 / 90  # its blocks, no more
        sliced = {key: value[span[0]:span[1]] for key, value in grown.items()
                  if key.startswith("curve ")}
        assert_same({k: v for k, v in joined([(0, groom)]).items() if k.startswith("curve ")},
                    sliced)
    assert_same(joined(grow_chunks(p, chunk=300)), grown)


@pytest.mark.parametrize("kind", ["plane", "sphere", "mesh"])
def test_a_samplers_span_is_its_whole_draws_rows(kind):
    from hairvtk.groom import samplers
    from hairvtk.groom.shapes import Shape, plane_shape, sphere_shape

    if kind == "mesh":
        ball = sphere_shape(50.0)
        quads = ball.faces
        faces = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
        shape = Shape("mesh", ball.points, ball.normals, ball.uv, faces, ball.area)
    else:
        shape = plane_shape(10.0) if kind == "plane" else sphere_shape(10.0)
    sampler = samplers.base_sampler(shape)
    rng = np.random.default_rng(4)
    everything = sampler.draw(100, rng)
    after = rng.random()
    for span in [(0, 100), (0, 1), (37, 62), (99, 100), (50, 50)]:
        rng = np.random.default_rng(4)
        part = sampler.draw(100, rng, span=span)
        for a, b in zip(part, sampler.take(everything, slice(*span))):
            assert np.array_equal(a, b)
        assert rng.random() == after  # left where the whole draw leaves it


def test_the_clumps_sums_gathered_over_many_chunks(monkeypatch):
    """Sum blocks of 64 strands: the clumps' pass runs over 32 chunks, the groom's sums alike."""
    monkeypatch.setattr(clump, "SUM_BLOCK", 64)
    p = params(2000)
    assert_same(joined(grow_chunks(p, chunk=300)), whole(p))


def test_chunk_draws_are_the_whole_groom_draws():
    n, columns = 50, 3
    everything = modifier_rng(3, 1).random((n, columns))
    following = modifier_rng(3, 1).random(n * columns + 1)[-1]  # the draw after the groom's
    for start, stop in chunk_spans(n, 7):
        state = State(np.zeros((stop - start, 3)), np.zeros((3, stop - start, 2)),
                      np.zeros((stop - start, 2)), {})
        state.span = (start, n)
        rng = modifier_rng(3, 1)
        assert np.array_equal(strand_random(rng, state, columns), everything[start:stop])
        assert rng.random() == following  # the generator left where the whole draw leaves it


def test_the_guard_counts_a_chunk_not_the_groom():
    """9,000,000 children of Figure 13's 25,000 guides: the whole groom is refused, a chunk not."""
    p = hairvtk.load_preset("fig13").replace(
        clusters=250, strands_per_cluster=100, parts=15,
        modifiers=[{"type": "interpolate", "count": 9_000_000},
                   {"type": "clump", "tightness": 0.8}])
    guides, shape = grow_guides(p)
    limit = 8 * 10**9
    with pytest.raises(MemoryLimitError):
        check_steps(stack_memory(guides, p, shape=shape, output=".usdc"), limit=limit)
    steps = chunk_memory(p, 500_000, output=".usdc", guides=guides, shape=shape)
    assert check_steps(steps, limit=limit) < limit / 2
    bigger = chunk_memory(p, 1_000_000, output=".usdc", guides=guides, shape=shape)
    assert max(s.n_bytes for s in bigger) > 1.5 * max(s.n_bytes for s in steps)


@pytest.mark.parametrize("suffix", [".usdc", ".abc"])
def test_the_file_of_chunks_reads_as_one_groom(tmp_path, suffix, capsys):
    if suffix == ".abc":
        pytest.importorskip("alembic3d")
    from hairvtk.io import export
    from hairvtk.io.stream import write_chunked

    p = params(1000)
    export(grow(p, output="curves"), tmp_path / f"whole{suffix}")
    path, n, n_chunks = write_chunked(p, tmp_path / f"film{suffix}", chunk=300)
    assert (n, n_chunks) == (1000, 4)
    one, chunked = hairvtk.load(tmp_path / f"whole{suffix}"), hairvtk.load(path)
    assert np.array_equal(one.strands.points, chunked.strands.points)
    assert np.array_equal(one.strands.offsets, chunked.strands.offsets)
    for key in one.strands.curve_data:
        assert np.array_equal(one.strands.curve_data[key], chunked.strands.curve_data[key]), key
    for importer in ("unreal", "blender"):  # takes it whole
        assert main(["check", "--for", importer, str(path)]) == 0
    if suffix == ".usdc":
        from pxr import Usd, UsdGeom

        stage = Usd.Stage.Open(str(path))
        prims = [prim for prim in stage.Traverse() if prim.IsA(UsdGeom.BasisCurves)]
        assert [prim.GetName() for prim in prims] == ["Strands"] + [f"Strands_{i}"
                                                                   for i in range(1, 4)]
        assert {str(prim.GetParent().GetPath()) for prim in prims} == {"/Groom/Hair"}
        ids = np.concatenate([np.asarray(UsdGeom.PrimvarsAPI(prim).GetPrimvar("groom_id").Get())
                              for prim in prims])
        assert np.array_equal(ids, np.arange(1000))


def test_export_chunk_command(tmp_path, capsys):
    common = ["export", "fig13", "--clusters", "10", "--strands-per-cluster", "10", "--parts", "6",
              "--modifier", "interpolate:count=900", "--modifier", "clump:tightness=0.8"]
    out = tmp_path / "film.usdc"
    assert main([*common, "--chunk", "400", "-o", str(out)]) == 0
    assert "900 strands in 3 chunks of up to 400" in capsys.readouterr().out
    assert hairvtk.load(out).n_strands == 900
    for bad, words in ((["--chunk", "0"], "--chunk must be a whole number"),
                       (["--chunk", "many"], "got 'many'"),
                       (["--chunk", "100", "--modifier", "frizz"], "frizz cannot be grown in "
                                                                  "chunks"),
                       (["--chunk", "100", "--modifier", "interpolate:count=9,keep_guides=true"],
                        "the guides cannot be kept")):
        target = tmp_path / "bad.usdc"
        assert main([*common, *bad, "-o", str(target)]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and words in err, err
        assert not target.exists()
    assert main([*common, "--chunk", "100", "-o", str(tmp_path / "film.vtp")]) == 2
    assert "--chunk writes .usdc, .usd, .abc only" in capsys.readouterr().err
    assert main([*common[:-4], "--modifier", "clump", "--chunk", "9", "-o", str(target)]) == 2
    assert "its first modifier must be interpolate, got clump" in capsys.readouterr().err
    assert not target.exists()


def test_auto_chunks_when_the_guard_refuses_the_whole_groom(tmp_path, capsys, monkeypatch):
    from hairvtk.cli import export as export_command

    monkeypatch.setattr(export_command, "AUTO_CHUNK", 8192)
    monkeypatch.setattr(export_command, "MIN_CHUNK", 4096)
    p = params(20000, stack=[{"type": "clump", "tightness": 0.8}])
    guides, shape = grow_guides(p)
    whole_bytes = max(s.n_bytes for s in stack_memory(guides, p, shape=shape, output=".usdc"))
    chunk_bytes = max(s.n_bytes for s in chunk_memory(p, 8192, output=".usdc", guides=guides,
                                                       shape=shape))
    assert chunk_bytes < whole_bytes / 1.5
    limit = str(int((whole_bytes + chunk_bytes) / 2))
    common = ["export", "fig13", "--clusters", "10", "--strands-per-cluster", "10", "--parts", "6",
              "--modifier", "interpolate:count=20000", "--modifier", "clump:tightness=0.8",
              "--max-memory", limit]
    assert main([*common, "-o", str(tmp_path / "refused.usdc")]) == 2  # whole, without --chunk
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.endswith("or grow and write it in chunks "
                                                       "(--chunk auto)"), err
    assert main([*common, "--chunk", "auto", "-o", str(tmp_path / "a.usdc")]) == 0
    assert "20000 strands in 3 chunks of up to 8192" in capsys.readouterr().out
    assert main([*common[:-1], str(whole_bytes + 1), "--chunk", "auto",
                 "-o", str(tmp_path / "b.usdc")]) == 0
    assert "(20000 strands, " in capsys.readouterr().out  # it fits whole: written whole
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.usdc", "b.usdc"]


def test_a_file_too_big_for_its_disk_is_refused_before_any_child(tmp_path, monkeypatch):
    import shutil
    from collections import namedtuple

    from hairvtk.io.stream import write_chunked

    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage(10**6, 0, 10**6))
    with pytest.raises(ValueError, match=r"--output: 2000 strands of \d+ points take at least"):
        write_chunked(params(2000), tmp_path / "film.usdc", chunk=300)
    assert list(Path(tmp_path).iterdir()) == []
