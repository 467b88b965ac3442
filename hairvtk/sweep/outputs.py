"""What a sweep writes: the results table, the contact sheet, the plots.

Everything here is rebuilt from the finished rows (``DIR/rows/*.json``), so a
rerun or an interrupted sweep always writes tables that agree with them.
"""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np

#: Columns of the results table before the swept fields and statistics.
KEY_COLUMNS = ("key", "kind")
#: Columns after them.
TAIL_COLUMNS = ("seconds", "thumbnail", "worker")
#: Statistics that are labels, not numbers to plot.
LABELS = ("base", "style")
#: Most lines in one plot before the other swept fields are pooled.
MAX_LINES = 8


def table(spec, tasks, rows):
    """The results as a ``pandas.DataFrame``: one row per finished task, in the spec's order.

    Parameters
    ----------
    spec : hairvtk.sweep.spec.Spec
    tasks : list of hairvtk.sweep.spec.Task
    rows : dict
        Finished rows by key (see :func:`hairvtk.sweep.engine.run_task`).

    Returns
    -------
    pandas.DataFrame
        Columns ``key``, ``kind``, the swept fields, ``seed``, ``file``,
        ``status``, ``error``, every statistic of ``hairvtk stats --json``
        (a swept field of the same name keeps its own column), with a
        reference the scores against it (:func:`score_columns`), ``seconds``,
        ``thumbnail`` (relative to the sweep's folder) and ``worker``.
    """
    import pandas as pd

    from ..stats.summary import DESCRIPTIONS

    swept = spec.swept_fields
    scores = score_columns(spec)
    stat_names = list(DESCRIPTIONS)
    for task in tasks:
        row = rows.get(task.key)
        for name in (row or {}).get("stats", {}):
            if name not in stat_names:
                stat_names.append(name)
    stat_names = [name for name in stat_names if name not in swept]
    columns = [*KEY_COLUMNS, *swept, "seed", "file", "status", "error", *stat_names, *scores,
               *TAIL_COLUMNS]
    records = []
    for task in tasks:
        row = rows.get(task.key)
        if row is None:
            continue
        record = {"key": task.key, "kind": task.kind,
                  **{f: _cell(task.swept.get(f)) for f in swept},
                  "seed": task.seed, "file": task.file, "status": row.get("status"),
                  "error": row.get("error")}
        stats = row.get("stats") or {}
        record.update({name: stats.get(name) for name in stat_names})
        row_scores = (row.get("scores") or {}) if row.get("reference") == spec.reference else {}
        record.update({name: row_scores.get(name) for name in scores})
        record.update({name: row.get(name) for name in TAIL_COLUMNS})
        records.append(record)
    frame = pd.DataFrame.from_records(records, columns=columns)
    for name in stat_names + list(scores) + ["seconds"]:  # None -> NaN in numeric columns
        if name not in LABELS and name in frame:
            converted = pd.to_numeric(frame[name], errors="coerce")
            if converted.notna().sum() == frame[name].notna().sum():
                frame[name] = converted
    frame["seed"] = frame["seed"].astype("Int64")
    return frame


def score_columns(spec) -> dict:
    """``{column: description}`` of the scores against the spec's reference.

    The columns are ``precision_2mm_20deg``, ``recall_...``, ``f1_...`` and
    ``strand_consistency_...``; the dict is empty when the spec has no reference.

    Parameters
    ----------
    spec : hairvtk.sweep.spec.Spec
        The sweep's spec.

    Returns
    -------
    dict of str to str
        Each score column and what it holds.
    """
    from ..stats.matching import score_names

    if spec.reference is None:
        return {}
    reference = spec.reference
    what = (f"the file {Path(reference['file']).name}" if "file" in reference
            else "the reference groom")
    texts = {"precision": "share of the row's points matched by", "recall":
             "share of the points of", "f1": "F1 of precision and recall against",
             "strand_consistency": "strand consistency against"}
    suffix = {"recall": " matched by the row's"}
    return {name: f"{texts[metric]} {what}{suffix.get(metric, '')} at {d:g} mm, {a:g} deg"
            for name, metric, d, a in score_names(reference["thresholds"])}


def _cell(value):
    """A table cell: lists and dicts (a modifier stack) as JSON text."""
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value, sort_keys=True)
    return value


def write_tables(frame, outdir) -> None:
    """``results.parquet`` and ``results.csv`` in ``outdir``, each written atomically.

    Parameters
    ----------
    frame : pandas.DataFrame
        The results table.
    outdir : str or Path
        The sweep's folder.
    """
    from ..io import write_bytes_atomic, write_text_atomic

    buffer = io.BytesIO()
    frame.to_parquet(buffer, index=False)
    write_bytes_atomic(Path(outdir) / "results.parquet", buffer.getvalue())
    write_text_atomic(Path(outdir) / "results.csv", frame.to_csv(index=False))


def _value_text(value, *, width: int = 28) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    text = str(value)
    return text if len(text) <= width else text[:width - 3] + "..."


def row_label(record, swept) -> list[str]:
    """Text lines naming a row: ``field=value`` per swept field, then the seed (or the file).

    Parameters
    ----------
    record : dict
        A row of the results table.
    swept : sequence of str
        The swept fields.

    Returns
    -------
    list of str
        The label's lines.
    """
    if record.get("kind") == "file":
        return [Path(str(record["file"])).name]
    lines = [f"{name}={_value_text(record[name])}" for name in swept]
    lines.append(f"seed {record['seed']}")
    return lines


def contact_sheet(frame, spec, outdir, *, tile_width: int = 240):
    """``contact_sheet.png``: the thumbnails in the grid's order, each labelled.

    One line of tiles per grid combination when there are several seeds (up to
    12 seeds a line), else a square-ish sheet. Rows that failed, or have no
    thumbnail yet, are grey tiles saying so.

    Parameters
    ----------
    frame : pandas.DataFrame
        The results table.
    spec : hairvtk.sweep.spec.Spec
        The sweep's spec (its grid's order).
    outdir : str or Path
        The sweep's folder (``thumbnails/`` in, ``contact_sheet.png`` out).
    tile_width : int, default: 240
        Each tile's width in pixels.

    Returns
    -------
    (h, w, 3) uint8 ndarray or None
        The sheet (None when the table is empty).
    """
    from PIL import Image, ImageDraw, ImageFont

    from ..io import save_png

    if frame.empty:
        return None
    outdir = Path(outdir)
    swept = spec.swept_fields
    records = frame.to_dict("records")
    n_seeds = len(spec.seeds)
    n_columns = n_seeds if 1 < n_seeds <= 12 else max(1, math.ceil(math.sqrt(len(records))))
    size = spec.render["window_size"] if spec.render else (320, 240)
    thumb_height = round(tile_width * size[1] / size[0])
    font = ImageFont.load_default(size=13)
    line_height = 16
    n_lines = max(len(row_label(r, swept)) for r in records)
    tile_height = thumb_height + 6 + n_lines * line_height
    n_rows = math.ceil(len(records) / n_columns)
    gap = 6
    sheet = Image.new("RGB", (n_columns * (tile_width + gap) + gap,
                              n_rows * (tile_height + gap) + gap), "white")
    draw = ImageDraw.Draw(sheet)
    for i, record in enumerate(records):
        x = gap + (i % n_columns) * (tile_width + gap)
        y = gap + (i // n_columns) * (tile_height + gap)
        thumbnail = record.get("thumbnail")
        path = outdir / thumbnail if isinstance(thumbnail, str) else None
        if path is not None and path.is_file():
            with Image.open(path) as image:
                sheet.paste(image.convert("RGB").resize((tile_width, thumb_height),
                                                        Image.LANCZOS), (x, y))
        else:
            draw.rectangle((x, y, x + tile_width - 1, y + thumb_height - 1), fill=(205, 205, 205))
            text = "failed" if record.get("status") == "error" else "no thumbnail"
            draw.text((x + 8, y + 8), text, fill=(150, 0, 0), font=font)
        for j, line in enumerate(row_label(record, swept)):
            draw.text((x + 2, y + thumb_height + 4 + j * line_height), line, fill="black",
                      font=font)
    image = np.asarray(sheet)
    save_png(outdir / "contact_sheet.png", image)
    return image


def plotted_statistics(frame, spec) -> list[str]:
    """Numeric statistics that vary over the rows that succeeded (what :func:`plots` draws).

    Parameters
    ----------
    frame : pandas.DataFrame
        The results table.
    spec : hairvtk.sweep.spec.Spec
        The sweep's spec.

    Returns
    -------
    list of str
        The statistics' column names.
    """
    from pandas.api.types import is_numeric_dtype

    from ..stats.summary import DESCRIPTIONS, IMAGE_DESCRIPTIONS

    ok = frame[frame["status"] == "ok"]
    names = []
    for name in [*DESCRIPTIONS, *IMAGE_DESCRIPTIONS, *score_columns(spec)]:
        if name in LABELS or name not in ok or name in spec.swept_fields:
            continue
        values = ok[name].dropna()
        if values.size and is_numeric_dtype(values.dtype) and values.nunique() > 1:
            names.append(name)
    return names


def plots(frame, spec, outdir) -> list[Path]:
    """``plots/<statistic>_vs_<field>.png``: each statistic against each swept field.

    Points are the mean over seeds, bars the standard deviation; one line per
    combination of the other swept fields (pooled when there are more than
    :data:`MAX_LINES`).

    Parameters
    ----------
    frame : pandas.DataFrame
        The results table.
    spec : hairvtk.sweep.spec.Spec
        The sweep's spec (its swept fields).
    outdir : str or Path
        The sweep's folder (``plots/`` is written there).

    Returns
    -------
    list of Path
        The files written.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ..io import write_bytes_atomic
    from ..stats.summary import DESCRIPTIONS, IMAGE_DESCRIPTIONS

    descriptions = {**DESCRIPTIONS, **IMAGE_DESCRIPTIONS, **score_columns(spec)}

    ok = frame[(frame["status"] == "ok") & (frame["kind"] == "groom")]
    folder = Path(outdir) / "plots"
    written = []
    fields = [f for f in spec.swept_fields if ok[f].nunique() > 1] if not ok.empty else []
    if not fields:
        return written
    folder.mkdir(exist_ok=True)
    random_fields = set(spec.random[1]) if spec.random else set()
    for field in fields:
        others = [f for f in spec.swept_fields if f != field and f not in random_fields
                  and field not in random_fields]
        groups = list(ok.groupby(others, sort=False)) if others else [((), ok)]
        if len(groups) > MAX_LINES:
            groups = [((), ok)]
        categories = _categories(ok[field])
        for stat in plotted_statistics(frame, spec):
            figure = Figure(figsize=(5.6, 3.8), dpi=100)
            figure.subplots_adjust(left=0.15, right=0.97, top=0.86, bottom=0.14)
            FigureCanvasAgg(figure)
            axes = figure.add_subplot()
            for name, group in groups:
                summary = group.groupby(field, sort=True)[stat].agg(["mean", "std", "count"])
                x = summary.index.to_numpy()
                x = [categories.index(v) for v in x] if categories else x.astype(float)
                label = ", ".join(f"{k}={_value_text(v)}" for k, v in
                                  zip(others, name if isinstance(name, tuple) else (name,))) \
                    if name != () else None
                axes.errorbar(x, summary["mean"], yerr=summary["std"].fillna(0.0), marker="o",
                              markersize=4, capsize=3, linewidth=1.2,
                              linestyle="none" if field in random_fields else "-", label=label)
            if categories:
                axes.set_xticks(range(len(categories)), [str(c) for c in categories])
            axes.set_xlabel(field)
            axes.set_ylabel(stat)
            n_seeds = len(spec.seeds)
            axes.set_title(f"{descriptions.get(stat, stat)}\nmean and std over "
                           f"{n_seeds} seed{'s' if n_seeds != 1 else ''}", fontsize=9)
            axes.grid(alpha=0.3)
            if any(name != () for name, _ in groups):
                axes.legend(fontsize=7, loc="best")
            buffer = io.BytesIO()
            figure.savefig(buffer, format="png")
            path = folder / f"{stat}_vs_{field}.png"
            write_bytes_atomic(path, buffer.getvalue())
            written.append(path)
    return written


def _categories(values) -> list:
    """The sorted distinct values of a non-numeric column (empty for a numeric one)."""
    from pandas.api.types import is_numeric_dtype

    if is_numeric_dtype(values.dtype):
        return []
    return sorted(values.dropna().unique(), key=str)
