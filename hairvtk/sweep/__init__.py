"""Parameter studies of grooms on Dask: ``run(spec, outdir)`` and ``hairvtk sweep``.

A sweep grows one groom per row (the grid's combinations x random samples x
seeds), measures it with :func:`hairvtk.stats.summarize`, optionally renders
a thumbnail, and writes ``results.parquet``, ``results.csv``, ``spec.json``,
``contact_sheet.png`` and ``plots/`` (see :func:`run`). The tasks run on a
``distributed.LocalCluster`` by default, or on any Dask cluster through its
client. Needs ``pip install hairvtk[sweep]`` (dask[distributed], pandas, pyarrow).

The same clusters draw an animation's frames, one task a frame, resumed and
retried (:func:`render_animation`, :mod:`hairvtk.sweep.farm`), and one large
groom in chunks composited by depth (:func:`render_groom`,
:mod:`hairvtk.sweep.composite`), or path-traced with its samples split between
tasks (:func:`render_groom_samples`, :mod:`hairvtk.sweep.samples`).
"""

from .composite import ChunksLostError, CompositeReport, GroomRecipe, render_groom
from .engine import MissingExtraError, SweepError, connect, local_client, run
from .farm import (
    FarmError,
    FrameJob,
    FramesFailedError,
    FramesReport,
    make_job,
    render_animation,
    render_frames,
)
from .samples import render_groom_samples
from .spec import Spec, SpecError, Task, load_spec, validate_spec

__all__ = ["MissingExtraError", "Spec", "SpecError", "SweepError", "Task", "connect",
           "load_spec", "local_client", "run", "validate_spec",
           "ChunksLostError", "CompositeReport", "FarmError", "FrameJob", "FramesFailedError",
           "FramesReport", "GroomRecipe", "make_job", "render_animation", "render_frames",
           "render_groom", "render_groom_samples"]
