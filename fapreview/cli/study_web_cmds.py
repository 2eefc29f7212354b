"""``fapreview study export-web`` and ``study import``: a study for online raters, as a static
jsPsych experiment, and their data brought home (both the lead's: ``--all``, the lead's view of
:mod:`.blind_view`, recorded; on a server a lead's role).

The export renders every face (the still, or the clip in a clip study) and hands the bytes to
:func:`fapreview.review.study.web.bundle.build_bundle`; the import hands the files to
:meth:`Studies.import_runs`, which stores all of them or, with one line per bad file, none.
"""

from __future__ import annotations

import argparse
import secrets
import sys
import tempfile
from pathlib import Path

from ..review.study.online import ImportProblems
from ..review.study.protocol import StudyError
from ..review.study.records import Study
from ..review.study.report import write_report
from ..review.study.web.bundle import (DEFAULT_TITLE, Stimulus, build_bundle, find_node_modules,
                                       read_templates)
from .blind_view import add_all_option, reader, wants_lead_view
from .db_cmds import open_store, reviewer

#: The size of a face in the web bundle (pixels; the page shows it at 384).
WEB_SIZE = 512


def register(ssub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    """Add ``export-web`` and ``import`` to ``fapreview study``."""
    p = ssub.add_parser("export-web", parents=[common],
                        help="the study as a jsPsych experiment for online raters (the lead)")
    p.add_argument("id", type=int, metavar="ID")
    p.add_argument("-o", "--out", required=True, metavar="DIR", help="a new or empty folder")
    p.add_argument("--templates", metavar="DIR",
                   help="consent.html and/or instructions.html to use instead of the packaged ones")
    p.add_argument("--buttons", action="store_true",
                   help="answers by buttons (default: keys 1-9 and 0; ?responses=buttons in the "
                        "page's address picks either)")
    p.add_argument("--title", default=DEFAULT_TITLE,
                   help=f"the page's title (default {DEFAULT_TITLE!r}; never the study's name, "
                        "which may hold the words)")
    p.add_argument("--size", type=int, default=WEB_SIZE, metavar="PX", help="render size")
    p.add_argument("--mesh", metavar="DIR", help="another head directory")
    p.add_argument("--node-modules", metavar="DIR",
                   help="a node_modules folder holding jsPsych 8 (default: $FAPREVIEW_NODE_MODULES, "
                        "else tools/npm/node_modules)")
    add_all_option(p)  # the lead's view: the bundle holds the intended words, sealed
    p.set_defaults(func=cmd_export_web)

    p = ssub.add_parser("import", parents=[common],
                        help="jsPsych data (JSON or CSV) of the web bundle, as online raters' "
                             "answers (the lead)")
    p.add_argument("id", type=int, metavar="ID")
    p.add_argument("files", nargs="+", metavar="FILE")
    add_all_option(p)  # the lead's view: the runs are checked against the intended words
    p.set_defaults(func=cmd_import)


def render_stimuli(study: Study, size: int, mesh: str | None) -> dict[int, Stimulus]:
    """Trial number -> its face as the page shows it, every face rendered by one renderer."""
    from ..face.clip import render_clip, write_clip
    from ..face.render import RenderRequest, RenderService

    out: dict[int, Stimulus] = {}
    with RenderService(mesh) as service, tempfile.TemporaryDirectory() as tmp:
        for trial in study.trials:
            request = RenderRequest(values=tuple(trial.values.items()), size=size, mesh_dir=mesh)
            if study.settings.mode == "clip":
                path = write_clip(render_clip(service, request, study.settings.timing),
                                  Path(tmp) / f"{trial.number}.mp4")
                out[trial.number] = Stimulus(".mp4", path.read_bytes())
            else:
                out[trial.number] = Stimulus(".png", service.render(request).png(6))
    return out


def cmd_export_web(args: argparse.Namespace) -> int:
    with open_store(args, readonly=not wants_lead_view(args)) as store:
        study = reader(store, args).studies.lead_view(args.id)
    node_modules = find_node_modules(args.node_modules)
    templates = read_templates(args.templates)
    if not 64 <= args.size <= 2048:
        raise StudyError(f"--size is 64-2048 pixels, not {args.size}")
    files = build_bundle(study, render_stimuli(study, args.size, args.mesh), node_modules,
                         secrets.token_hex(16), templates=templates,
                         responses="buttons" if args.buttons else "keys", title=args.title)
    out = write_report(files, args.out)
    print(f"wrote study {study.id}'s web bundle to {out}: {len(study.trials)} faces "
          f"({study.settings.mode}), {len(files)} files; open {out / 'index.html'} in a browser, "
          f"or upload the folder to JATOS or Pavlovia; bring the data home with "
          f"`fapreview study import {study.id} FILE...`")
    return 0


def cmd_import(args: argparse.Namespace) -> int:
    with open_store(args) as store:
        try:
            runs = reader(store, args).studies.import_runs(args.id, reviewer(args, store),
                                                           args.files)
        except ImportProblems as problems:
            for line in problems.lines:
                print(f"fapreview: error: {line}", file=sys.stderr)
            return 2
    for run in runs:
        if run.counted:
            print(f"imported run {run.run} of participant {run.participant} from {run.source}")
        else:
            print(f"fapreview: warning: {run.source}: run {run.run} of participant "
                  f"{run.participant} failed the attention check: stored apart, never counted",
                  file=sys.stderr)
    counted = sum(1 for r in runs if r.counted)
    print(f"study {args.id}: {counted} run{'s' if counted != 1 else ''} counted, "
          f"{len(runs) - counted} kept apart")
    return 0
