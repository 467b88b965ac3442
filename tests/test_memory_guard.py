"""The memory guard (issue 30, "too big is one line, before the work").

Every modifier states what it will allocate (``Modifier.memory``), the guard
adds the steps of the whole stack up before any modifier runs
(``hairvtk.groom.modifiers.stack_memory``) and counts what the command
makes: tubes for a mesh or a picture, curves (and the writer) for a curve
file. The estimates are checked against the peak of numpy's arrays
(``tracemalloc`` sees every numpy allocation); the fuzz gives random stacks
and counts a low limit, so each one either runs within it or is refused in
one line, and nothing large is ever allocated.
"""

import os
import resource
import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hairvtk import Groom, HairParams, MemoryLimitError, estimate_bytes, grow
from hairvtk.cli import main
from hairvtk.groom import memory
from hairvtk.groom.modifiers import MODIFIERS, modify, stack_memory
from hairvtk.groom.shapes import base_shape

try:  # numpy 2
    from numpy._core._exceptions import _ArrayMemoryError
except ImportError:  # numpy 1
    from numpy.core._exceptions import _ArrayMemoryError

MAP = str(Path(__file__).resolve().parents[1] / "data" / "density" / "gradient.png")
#: Issue 30's command: 2,500,000 children of 25,000 guides, curled at 1,000 points each.
FILM = ["export", "fig13", "--clusters", "250", "--strands-per-cluster", "100", "--parts", "15",
        "--modifier", "interpolate:count=2500000", "--modifier", "curl:radius=0.5,frequency=0.1",
        "-o", "film.usdc"]
#: A stack of each modifier, on a groom of the paper's sphere (800 strands).
ONE_EACH = {
    "interpolate": {"type": "interpolate", "count": 4000, "neighbors": 6, "keep_guides": True},
    "clump": {"type": "clump", "tightness": 0.9, "tip_spread": 5.0, "preserve_length": True},
    "curl": {"type": "curl", "radius": 2.0, "frequency": 0.1, "start": 0.3},
    "frizz": {"type": "frizz", "amplitude": 3.0, "frequency": 0.2},
    "cut": {"type": "cut", "fraction": 0.6, "random": 0.5},
    "gravity": {"type": "gravity", "strength": 2.0},
}


def traced_peak(make):
    """``(result, peak bytes of numpy's and Python's allocations while make() ran)``."""
    tracemalloc.start()
    try:
        result = make()
        return result, tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def one_line(text: str) -> bool:
    return text.count("\n") == 0 and "Traceback" not in text


def test_one_stack_of_each_modifier_above_all_kinds():
    assert set(ONE_EACH) == set(MODIFIERS)


@pytest.mark.filterwarnings("ignore:hair up to")
@pytest.mark.parametrize("kind", sorted(ONE_EACH))
@pytest.mark.parametrize("output", ["curves", "tubes"])
def test_every_modifier_states_what_it_allocates(kind, output):
    """The estimate of a groom with one modifier is above the peak of its arrays, and not
    far above it (3x and the blocks' working space)."""
    params = HairParams(base="sphere", clusters=40, strands_per_cluster=20, parts=10,
                        modifiers=[ONE_EACH[kind]])
    grow(params.replace(clusters=2, strands_per_cluster=2), output=output)  # imports, first calls
    estimate = estimate_bytes(params, output=output)
    _, peak = traced_peak(lambda: grow(params, output=output))
    assert peak <= estimate <= 3 * peak + 32 * 2**20, (peak, estimate)


def test_the_film_command_is_refused_in_one_line_before_the_work(tmp_path, monkeypatch, capsys):
    """Issue 30's command: one line naming the step, what to lower and how to raise the limit;
    exit status 2; no file; refused from the guides' sizes (what is allocated is theirs, not
    the 27.9 GiB of children numpy could not allocate before)."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(memory, "available_memory", lambda: 32 * 2**30)  # any machine: 16 GiB
    status, peak = traced_peak(lambda: main(FILM))
    err = capsys.readouterr().err
    assert status == 2 and one_line(err.strip()), err
    for part in ("hairvtk: error: the groom needs about", "GiB at",
                 "2500000 strands of 1000 points",
                 "over the memory limit of 16 GiB (half the available memory)",
                 "lower modifiers[0].count or modifiers[1].frequency", "--max-memory"):
        assert part in err, (part, err)
    assert not list(tmp_path.iterdir())
    assert peak < 256 * 2**20, peak  # the 25,000 guides and the parser, against 597 GiB


def test_the_stack_steps_name_interpolate_and_the_points_curl_asks_for():
    from hairvtk import load_preset
    from hairvtk.groom.growing import grow_guides

    params = load_preset("fig13").replace(
        clusters=250, strands_per_cluster=100, parts=15,
        modifiers=[{"type": "interpolate", "count": 2500000},
                   {"type": "curl", "radius": 0.5, "frequency": 0.1}])
    guides, shape = grow_guides(params)
    steps = stack_memory(guides, params, shape=shape, output="curves")
    assert [s.what.split(" (")[0] for s in steps] == [
        "resampling 25000 strands at 1000 points each", "modifiers[0]", "modifiers[1]",
        "the modified strands", "their curves"]
    assert "for modifiers[1].frequency" in steps[0].what
    # 2,500,000 children of 1,000 points: their float32 state alone is 37 GiB
    assert steps[1].n_bytes > 2500000 * 1000 * 4 * 4
    assert steps[1].lower == ("modifiers[0].count", "modifiers[1].frequency")
    with pytest.raises(MemoryLimitError, match="modifiers.0..count") as info:
        grow(params.replace(max_memory=2**30), output="curves")
    assert info.value.need == max(s.n_bytes for s in steps) and info.value.limit == 2**30


@pytest.mark.filterwarnings("ignore:hair up to")
def test_a_curve_file_counts_curves_and_its_writer_not_tubes(tmp_path, monkeypatch, capsys):
    """With a limit between the two, the curves go to a .hair file and the tubes to a mesh
    file are refused (issue 35: a curve export was refused for tubes it never makes)."""
    monkeypatch.chdir(tmp_path)
    params = HairParams(base="sphere", clusters=20, strands_per_cluster=20, parts=10,
                        modifiers=[{"type": "interpolate", "count": 20000}])
    curves, tubes = estimate_bytes(params, output=".hair"), estimate_bytes(params, output="tubes")
    assert estimate_bytes(params, output="curves") < curves < tubes / 4
    argv = ["--preset", "none", "--base", "sphere", "--clusters", "20", "--strands-per-cluster",
            "20", "--parts", "10", "--modifier", "interpolate:count=20000",
            "--max-memory", str(int((curves + tubes) / 2))]
    assert main(["export", *argv, "-o", "hair.hair"]) == 0
    assert Path("hair.hair").stat().st_size > 20000 * 11 * 12
    capsys.readouterr()
    assert main(["export", *argv, "-o", "hair.vtp"]) == 2
    err = capsys.readouterr().err
    assert one_line(err.strip()) and "at their tubes (20000 strands, 20x20 samples)" in err, err
    assert not Path("hair.vtp").exists()


def test_without_a_stack_a_curve_file_counts_curves_too(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    params = HairParams(clusters=100, strands_per_cluster=100, parts=10)
    curves, tubes = estimate_bytes(params, output=".hair"), estimate_bytes(params, output="tubes")
    assert curves < tubes / 4
    argv = ["--preset", "none", "--clusters", "100", "--strands-per-cluster", "100", "--parts",
            "10", "--max-memory", str(int((curves + tubes) / 2))]
    assert main(["export", *argv, "-o", "hair.hair"]) == 0
    assert main(["export", *argv, "-o", "hair.vtp"]) == 2
    err = capsys.readouterr().err
    assert one_line(err.strip()) and "makes the groom too large" in err, err


def test_a_hair_file_written_as_curves_counts_curves_and_the_writer(tmp_path, monkeypatch,
                                                                    capsys):
    """``export FILE.hair -o x.usdc``: the file's curves and the USD writer are counted, not
    tubes (a limit between the two writes it); under the writer's bytes, one line, no file."""
    from hairvtk.groom.memory import WRITERS, tube_bytes
    from hairvtk.io.hair import write_hair

    monkeypatch.chdir(tmp_path)
    n, k = 2000, 16
    points = np.cumsum(np.random.default_rng(0).normal(size=(n, k, 3)), axis=1)
    write_hair(tmp_path / "in.hair", points, thickness=0.2)
    writer = n * WRITERS[".usdc"][0] + n * k * WRITERS[".usdc"][1]
    tubes = tube_bytes(n, n * k, 20, 20)
    assert 3 * writer < tubes
    monkeypatch.setattr(memory, "available_memory", lambda: tubes)  # the limit: half the tubes
    assert main(["export", "in.hair", "-o", "out.usdc"]) == 0
    assert Path("out.usdc").stat().st_size > n * k * 12
    capsys.readouterr()
    assert main(["export", "in.hair", "--max-memory", str(writer // 2), "-o", "small.usdc"]) == 2
    err = capsys.readouterr().err
    assert one_line(err.strip()) and "at writing in.hair as .usdc (2000 strands, 32000 points)" \
        in err, err
    assert not Path("small.usdc").exists()
    assert main(["export", "in.hair", "-o", "out.vtp"]) == 2  # the tubes are over the limit
    err = capsys.readouterr().err
    assert one_line(err.strip()) and "as tubes" in err, err


def test_a_groom_made_for_its_curves_checks_its_tubes_when_they_are_made():
    params = HairParams(clusters=20, strands_per_cluster=20, parts=6)
    limit = (estimate_bytes(params, output="curves") + estimate_bytes(params)) / 2
    groom = grow(params.replace(max_memory=limit), output="curves")
    assert groom._points is None
    with pytest.raises(MemoryLimitError, match="as tubes"):
        groom.tessellate()
    with pytest.raises(ValueError, match="tessellate=True makes tubes"):
        grow(params, output="curves", tessellate=True)
    with pytest.raises(ValueError, match="output must be one of"):
        grow(params, output="mesh")


@pytest.mark.parametrize("error, words", [
    (_ArrayMemoryError((3, 2500000, 1000), np.dtype(np.float32)),
     "out of memory: numpy could not allocate 27.9 GiB for an array of shape (3, 2500000, 1000) "
     "(float32); make the groom smaller"),
    (MemoryError(), "out of memory; make the groom smaller"),
])
def test_an_allocation_that_fails_is_one_line(tmp_path, monkeypatch, capsys, error, words):
    """numpy's ArrayMemoryError (what the issue's command died of) anywhere: one line, status 2."""
    from hairvtk.groom.modifiers.interpolate import Interpolate

    def fail(*args, **kwargs):
        raise error

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(Interpolate, "_follow", fail)
    status = main(["export", "--clusters", "4", "--strands-per-cluster", "5", "--parts", "4",
                   "--modifier", "interpolate:count=50", "-o", "hair.hair"])
    err = capsys.readouterr().err
    assert status == 2 and one_line(err.strip()) and words in err, err
    assert not list(tmp_path.iterdir())


def test_a_real_allocation_failure_is_one_line(tmp_path):
    """The real command under an address-space limit of 2 GiB, the guard's limit raised past
    it: numpy cannot allocate, and the user reads one line, exit status 2, no file."""
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (2 * 2**30, 2 * 2**30))

    argv = [sys.executable, "-m", "hairvtk", "export", "fig13", "--clusters", "10000",
            "--strands-per-cluster", "10000", "--max-memory", "1000G", "-o", "film.usdc"]
    out = subprocess.run(argv, cwd=tmp_path, preexec_fn=limit, capture_output=True, text=True,
                         check=False,
                         env=dict(os.environ, PYTHONPATH=str(Path(__file__).parents[1])))
    assert out.returncode == 2, out.stderr[-2000:]
    assert one_line(out.stderr.strip()) and "hairvtk: error: out of memory: numpy could not " \
        "allocate" in out.stderr, out.stderr[-2000:]
    assert not list(tmp_path.iterdir())


# ---------------------------------------------------------------- the fuzz


@pytest.fixture(scope="module", autouse=True)
def warm():
    """Every modifier, output and base run once: what is imported or cached on a first call
    (modules, samplers) is not the groom's memory."""
    stack = [dict(d) for d in ONE_EACH.values()]
    stack[0]["count"] = 20
    stack[1]["tightness"] = {"map": MAP, "min": 0.0, "max": 1.0}
    for base in ("plane", "sphere", "torus"):
        for output in ("tubes", "curves"):
            grow(HairParams(base=base, clusters=2, strands_per_cluster=2, parts=3,
                            modifiers=stack), output=output)
    groom = Groom.from_curves(np.arange(24.0).reshape(8, 3), [4, 4], color=(0.5, 0.5, 0.5),
                              opacity=0.5, base=base_shape("plane", size=200.0))
    modify(groom, stack, output="curves")


def modifier_dicts():
    value = st.floats(0.0, 1.0)
    mapped = st.one_of(value, st.builds(lambda low, high: {"map": MAP, "min": low, "max": high},
                                        value, value))
    return st.one_of(
        st.builds(lambda count, k, keep: {"type": "interpolate", "count": count, "neighbors": k,
                                          "keep_guides": keep},
                  st.integers(1, 3000), st.integers(1, 8), st.booleans()),
        st.builds(lambda t, spread, stray, keep, shape: {
            "type": "clump", "tightness": t, "tip_spread": spread, "stray": stray,
            "preserve_length": keep, "shape": shape},
            mapped, st.floats(0.0, 50.0), value, st.booleans(), st.sampled_from(["tip", "root"])),
        st.builds(lambda r, f, start: {"type": "curl", "radius": r, "frequency": f, "start": start},
                  st.floats(0.0, 10.0), st.floats(0.005, 0.6), st.floats(0.0, 0.9)),
        st.builds(lambda a, f, shape: {"type": "frizz", "amplitude": a, "frequency": f,
                                       "shape": shape},
                  st.floats(0.0, 10.0), st.floats(0.01, 1.0), st.floats(0.0, 3.0)),
        st.builds(lambda f, r: {"type": "cut", "fraction": f, "random": r},
                  st.one_of(st.floats(0.05, 1.0), st.just({"map": MAP, "min": 0.2, "max": 1.0})),
                  st.floats(0.0, 0.95)),
        st.builds(lambda s, stiff: {"type": "gravity", "strength": s, "stiffness": stiff},
                  st.floats(0.0, 5.0), st.floats(0.0, 0.9)),
    )


def check_outcome(make, estimate, limit, *, inputs=0):
    """Runs within ``limit`` (and the estimate), or is refused in one line before the work:
    numpy's peak stays under the limit, a refusal's under the limit or what refusing takes
    (the :data:`~hairvtk.groom.memory.FLOOR`, and copies of the ``inputs`` bytes handed in:
    their control points and lengths)."""
    tracemalloc.start()
    try:
        make()
        outcome = "ran"
    except MemoryLimitError as error:
        assert one_line(str(error)) and "max_memory" in str(error), str(error)
        assert error.need > error.limit == limit
        outcome = "refused"
    except ValueError as error:  # more than MAX_POINTS points along a strand asked for
        assert one_line(str(error)) and "points along the longest strand" in str(error), str(error)
        outcome = "too many points"
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    if outcome == "ran":
        assert peak <= limit and peak <= estimate(), (peak, limit, estimate())
    else:
        assert peak <= max(limit, memory.FLOOR + 4 * inputs), (outcome, peak, limit, inputs)
    return outcome


@pytest.mark.filterwarnings("ignore:hair up to")
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stack=st.lists(modifier_dicts(), min_size=1, max_size=4),
       base=st.sampled_from(["plane", "sphere", "torus"]), clusters=st.integers(1, 20),
       per=st.integers(1, 20), parts=st.integers(1, 12),
       around=st.integers(3, 24), along=st.integers(3, 60),
       output=st.sampled_from(["tubes", "curves", ".hair", ".usdc"]),
       limit=st.integers(2**18, 48 * 2**20))
def test_fuzz_a_grown_stack_runs_within_the_limit_or_is_refused_in_one_line(
        stack, base, clusters, per, parts, around, along, output, limit):
    params = HairParams(base=base, clusters=clusters, strands_per_cluster=per, parts=parts,
                        samples_along=along, samples_around=around, modifiers=stack,
                        max_memory=float(limit))
    event(check_outcome(lambda: grow(params, output=output),
                        lambda: estimate_bytes(params, output=output), limit))


@pytest.mark.filterwarnings("ignore:hair up to")
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(stack=st.lists(modifier_dicts(), min_size=1, max_size=3), n=st.integers(1, 300),
       k=st.integers(2, 40), color=st.booleans(), opacity=st.booleans(),
       output=st.sampled_from(["tubes", "curves", ".usda"]), seed=st.integers(0, 2**16),
       limit=st.integers(2**18, 48 * 2**20))
def test_fuzz_a_loaded_groom_runs_within_the_limit_or_is_refused_in_one_line(
        stack, n, k, color, opacity, output, seed, limit):
    """A groom from curves (through its points, with its own colour and opacity, on a plane)."""
    rng = np.random.default_rng(seed)
    roots = np.c_[rng.uniform(-100, 100, n), np.zeros(n), rng.uniform(-100, 100, n)]
    steps = rng.normal(size=(n, k - 1, 3)) + [0.0, 3.0, 0.0]
    points = np.concatenate([roots[:, None], roots[:, None] + np.cumsum(steps, axis=1)], axis=1)
    groom = Groom.from_curves(points.reshape(-1, 3), np.full(n, k), radius=0.3,
                              base=base_shape("plane", size=200.0),
                              color=rng.random((n * k, 3)) if color else None,
                              opacity=rng.random(n) if opacity else None)

    def estimate():
        steps = stack_memory(groom.strands, modifiers=stack, shape=groom.shape,
                             through_points=True, samples_along=groom.samples_along,
                             samples_around=groom.samples_around, output=output)
        return max(step.n_bytes for step in steps)

    inputs = groom.strands.points.nbytes + groom.radius.nbytes
    event(check_outcome(lambda: modify(groom, stack, output=output, max_memory=float(limit)),
                        estimate, limit, inputs=inputs))
