"""``fapreview study ...``: recognition studies from the command line, over the same
:attr:`Store.studies` the app uses.

``create`` (the lead), ``list``, ``status``, ``next`` and ``answer`` (a panel member without a
display: ``next`` renders the face on demand into a cache folder and prints ``ITEM PATH``, never
the word during the blind phase), ``report`` (the files of a paper's supplement).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import secrets
import sys
from pathlib import Path

from ..review.study.protocol import MAX_SEED, control_specs
from ..review.study.records import Progress, Study, Trial
from ..review.study.report import build_report, write_report
from .blind_view import add_all_option, reader, wants_lead_view
from .db_cmds import open_store, reviewer
from .common import add_source_options, sources_from_args

#: Render size of a face shown by ``study next``.
SIZE = 512


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``study`` to the fapreview parser."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--db", metavar="PATH|URL", help="the review (default: $FAPREVIEW_DB or the file)")
    common.add_argument("--reviewer", metavar="NAME",
                        help="who (default: $FAPREVIEW_REVIEWER or the login name)")
    study = sub.add_parser("study", help="recognition studies: create, list, status, next, answer, "
                                         "report")
    ssub = study.add_subparsers(dest="study_command", metavar="ACTION", required=True)

    p = ssub.add_parser("create", parents=[common], help="a study of stored samples (the lead)")
    p.add_argument("name", metavar="NAME")
    p.add_argument("--items", nargs="+", required=True, metavar="ID[/S]",
                   help="candidates (every sample) or samples (12/1: its first), pending or "
                        "approved")
    p.add_argument("--controls", action="store_true",
                   help="mix in the archetypes' profiles and the neutral face as catch trials")
    p.add_argument("--panel", metavar="NAME,...", help="who answers (default: any reviewer)")
    p.add_argument("--clip", action="store_true", help="show the animated clip, not a still")
    p.add_argument("--seed", type=int, help="the seed of the numbering and of every reviewer's "
                                            "order (default: a new one, recorded)")
    add_source_options(p)
    p.set_defaults(func=cmd_create)

    p = ssub.add_parser("list", parents=[common], help="every study")
    add_all_option(p)
    p.set_defaults(func=cmd_list)
    p = ssub.add_parser("status", parents=[common], help="each reviewer's progress in a study")
    p.add_argument("id", type=int, metavar="ID")
    add_all_option(p)
    p.set_defaults(func=cmd_status)

    p = ssub.add_parser("next", parents=[common],
                        help="the reviewer's next item as 'ITEM PATH' (nothing when done)")
    p.add_argument("id", type=int, metavar="ID")
    p.add_argument("--cache", metavar="DIR", help="where renders go (default: "
                                                  "$XDG_CACHE_HOME/fapreview/studies)")
    p.add_argument("--mesh", metavar="DIR", help="another head directory")
    p.set_defaults(func=cmd_next)

    p = ssub.add_parser("answer", parents=[common], help="answer an item (blind, or informed)")
    p.add_argument("id", type=int, metavar="ID")
    p.add_argument("item", type=int, metavar="ITEM", help="the item's number in the study")
    p.add_argument("--label", metavar="WORD", help="the emotion seen, from the study's choices")
    p.add_argument("--intensity", type=int, metavar="N", help="1-5")
    p.add_argument("--confidence", type=int, metavar="N", help="1-5")
    p.add_argument("--similarity", type=int, metavar="N",
                   help="1-7, to the intended word (the informed phase)")
    p.add_argument("--seconds", type=float, metavar="S", help="time taken")
    p.add_argument("--correct", action="store_true", help="correct your earlier answer")
    p.set_defaults(func=cmd_answer)

    p = ssub.add_parser("report", parents=[common], help="CSV, JSON, HTML and plots of a study")
    p.add_argument("id", type=int, metavar="ID")
    p.add_argument("-o", "--out", required=True, metavar="DIR", help="a new or empty folder")
    add_all_option(p)
    p.set_defaults(func=cmd_report)


def cmd_create(args: argparse.Namespace) -> int:
    seed = secrets.randbelow(MAX_SEED + 1) if args.seed is None else args.seed
    panel = [n for n in (args.panel or "").split(",") if n.strip()]
    controls, digest = [], None
    if args.controls:
        _, library = sources_from_args(args)
        controls, digest = control_specs(library), library.digest
    with open_store(args) as store:
        sid = store.studies.create(args.name, reviewer(args, store), args.items, controls=controls,
                                   panel=panel, mode="clip" if args.clip else "still", seed=seed,
                                   library_digest=digest)
        study = store.studies.get(sid)
    print(sid)
    print(f"study {sid} {study.name!r}: {len(study.items)} items, {len(study.controls)} controls, "
          f"panel {', '.join(study.panel) or 'open'}, {study.settings.mode}, seed {seed}; choices: "
          f"{', '.join(study.choices)}", file=sys.stderr)
    return 0


def cmd_list(args: argparse.Namespace) -> int:
    with open_store(args, readonly=not wants_lead_view(args)) as store:
        rows = reader(store, args).studies.list()
    if not rows:
        print("no studies")
        return 0
    print(f"{'id':>4}  {'name':<20} {'mode':<5} {'items':>5} {'controls':>8} {'answers':>7}  panel")
    for r in rows:
        print(f"{r.id:>4}  {r.name:<20} {r.mode:<5} {r.items:>5} {r.controls:>8} {r.answers:>7}  "
              f"{', '.join(r.panel) or f'open ({r.reviewers} answered)'}")
    return 0


def _progress_line(p: Progress) -> str:
    where = "done" if p.finished else f"in the {p.phase} phase"
    started = "" if p.session is not None else " (not started)"
    return (f"  {p.reviewer:<16} blind {p.done('blind')}/{p.total('blind')}, informed "
            f"{p.done('informed')}/{p.total('informed')}: {where}{started}")


def cmd_status(args: argparse.Namespace) -> int:
    with open_store(args, readonly=not wants_lead_view(args)) as opened:
        studies = reader(opened, args).studies
        study = studies.get(args.id)
        people = studies.status(args.id)
    print(f"study {study.id} {study.name!r}: {len(study.items)} items, {len(study.controls)} "
          f"controls, {study.settings.mode}; panel {', '.join(study.panel) or 'open'}")
    print("\n".join(_progress_line(p) for p in people) if people else "  nobody has started")
    return 0


def cache_dir(args: argparse.Namespace) -> Path:
    if args.cache:
        return Path(args.cache)
    home = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(home) / "fapreview" / "studies"


def _render_name(study: Study, trial: Trial, mesh: str | None) -> str:
    """A file name made from what the picture shows (values, still or clip, timing, size, head),
    never from the word."""
    from ..face.mesh import resolve_mesh_dir

    t = study.settings.timing
    head = sorted((f.name, f.stat().st_size) for f in resolve_mesh_dir(mesh).iterdir() if f.is_file())
    key = repr((sorted(trial.values.items()), study.settings.mode, t, SIZE, head))
    suffix = ".mp4" if study.settings.mode == "clip" else ".png"
    return f"study{study.id}-{hashlib.sha256(key.encode()).hexdigest()[:16]}{suffix}"


def render_trial(study: Study, trial: Trial, folder: Path, mesh: str | None = None) -> Path:
    """The trial's face as a file in ``folder``, rendered unless it is there already: a PNG, or
    for a clip study the animated expression as an MP4."""
    from ..face.clip import render_clip, write_clip
    from ..face.render import RenderRequest, RenderService

    path = folder / _render_name(study, trial, mesh)
    if path.exists():
        return path
    folder.mkdir(parents=True, exist_ok=True)
    request = RenderRequest(values=tuple(trial.values.items()), size=SIZE, mesh_dir=mesh)
    with RenderService(mesh) as service:
        if study.settings.mode == "clip":
            write_clip(render_clip(service, request, study.settings.timing), path)
        else:
            part = path.with_name(f".{path.name}.{os.getpid()}")
            service.render(request).save(part)
            part.replace(path)
    return path


def cmd_next(args: argparse.Namespace) -> int:
    with open_store(args) as store:
        name = reviewer(args, store)
        progress = store.as_reviewer(name).studies.start(args.id, name)
    if progress.next is None:
        return 0  # this reviewer is done: nothing to print
    phase, trial = progress.next
    path = render_trial(progress.study, trial, cache_dir(args), args.mesh)
    # the informed phase shows the intended word (its point); the blind phase never does
    print(f"{trial.number} {path}" + (f" {trial.intended}" if phase == "informed" else ""))
    return 0


def cmd_answer(args: argparse.Namespace) -> int:
    with open_store(args) as store:
        name = reviewer(args, store)
        mine = store.as_reviewer(name).studies
        stored = mine.answer(args.id, args.item, name, label=args.label,
                             intensity=args.intensity, confidence=args.confidence,
                             similarity=args.similarity, seconds=args.seconds, correct=args.correct)
        progress = mine.progress(args.id, name)
    what = " and ".join(f"{a.phase} answer #{a.id}" + (f" (correcting #{a.supersedes})"
                                                        if a.supersedes else "") for a in stored)
    print(f"recorded {name}'s {what} to item {args.item} of study {args.id}; blind "
          f"{progress.done('blind')}/{progress.total('blind')}, informed "
          f"{progress.done('informed')}/{progress.total('informed')}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    with open_store(args, readonly=not wants_lead_view(args)) as store:
        study, log, sessions = reader(store, args).studies.answers(args.id)
    files = build_report(study, log, sessions)
    out = write_report(files, args.out)
    summary = json.loads(files["summary.json"])
    kappa, alpha = summary["fleiss_kappa"], summary["krippendorff_alpha_nominal"]

    def shown(x: float | None) -> str:
        return "n/a" if x is None else f"{x:.3f}"

    print(f"wrote {len(files)} files to {out}: {len(log)} answers, Fleiss' kappa {shown(kappa)}, "
          f"Krippendorff's alpha (nominal) {shown(alpha)}")
    return 0
