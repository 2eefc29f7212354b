"""``fapreview study report ID -o DIR``: a study's results as files a paper's supplement holds.

``answers.csv`` (one row per group, rater and trial: both phases' current answers), ``items.csv``
(one row per group and trial), ``reviewers.csv``, ``summary.json`` (every coefficient, per trial
the recognition rate, each group's part), ``report.html`` with a thumbnail of every face and its
PNG figures, and, once online runs were imported, ``excluded.csv`` (the runs that failed the
attention check) and ``groups.png`` (the lab panel and the online raters side by side). The
folder must be new or empty and is written whole or not at all (the export's way: a hidden folder
renamed into place). Nothing in it depends on when or on which engine it was made: no times of
day, rows in a fixed order, seeded bootstraps and reproducible PNGs, so the same answers give the
same bytes.

A report of an open study is interim, and says so on every page and file: the ``report`` column
of every CSV row, ``summary.json``'s ``report``, the page's title, heading and banner, the
figures' titles. Only its lead may make one (:meth:`~fapreview.review.study.api.Studies.report_data`);
once the lead closes the study its report is final and anyone's.

The ``shows`` column (and field of ``summary.json``, the HTML and the figures' labels) says what a
face is as people name it: ``12/1`` is candidate 12's first sample, counted from 1 as in the app,
the export's ``summary.csv`` and on the command line, so a reader can type it into ``review show``;
a control shows its library profile's name. The report is read by people; the store's own form
(``12/0``, :attr:`~fapreview.review.records.Target.key`) stays in the study's stored rows.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

from ...core.datafile import dumps
from ..errors import ExportError
from ..folder_write import check_folder, write_folder  # the export's atomic write, shared
from . import report_files as tables
from .plots import render_all, render_groups
from .records import ReportData
from .report_html import page, thumbnail_name
from .report_parts import parts as group_parts

FILES = ("answers.csv", "items.csv", "reviewers.csv", "summary.json", "report.html")


def report_status(data: ReportData) -> str:
    """``final`` once the study is closed, else ``interim``."""
    return "interim" if data.study.closed is None else "final"


def build_report(data: ReportData, figures: bool = True,
                 thumbnails: Mapping[int, bytes] | None = None) -> dict[str, bytes]:
    """File name -> bytes of the whole report (without the PNG figures when ``figures`` is
    False). ``thumbnails``: trial number -> a PNG of its face (the command line renders them;
    this layer draws no faces)."""
    parts = group_parts(data)
    status = report_status(data)
    faces = dict(thumbnails or {})
    files = {"answers.csv": tables.answers_csv(status, parts),
             "items.csv": tables.items_csv(status, parts),
             "reviewers.csv": tables.reviewers_csv(status, parts),
             "summary.json": dumps(tables.summary(data.study, status, parts, data.runs)).encode("utf-8")}
    if data.runs:
        files["excluded.csv"] = tables.excluded_csv(status, data.runs)
    if figures:
        first = next(p for p in parts if p.results is not None)
        note = (" (INTERIM)" if status == "interim" else "") + (
            "" if len(parts) == 1 else f" — {first.group}")
        assert first.results is not None
        files.update(render_all(first.results, note))
        if len(parts) > 1:
            files.update(render_groups(data.study, parts, note=" (INTERIM)" if status == "interim" else ""))
    files.update({thumbnail_name(n): png for n, png in faces.items()})
    files["report.html"] = page(data.study, status, parts, data.runs, figures, faces).encode("utf-8")
    return files


def write_report(files: Mapping[str, bytes], out_dir: str | os.PathLike[str]) -> Path:
    """Write ``files`` into ``out_dir``, which must be new or empty, whole or not at all."""
    out = Path(out_dir)
    check_folder(out)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise ExportError(f"{out} is not a new or empty folder; write the report into another -o")
    write_folder(out, files)
    return out
