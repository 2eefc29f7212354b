"""``fapreview study ...``: recognition studies from the command line, over the same
:attr:`Store.studies` the app uses.

``create`` (the lead), ``list``, ``status``, ``next`` and ``answer`` (a panel member without a
display: ``next`` renders the face on demand into a cache folder and prints ``ITEM PATH``, never
the word during the blind phase), ``report`` (the files of a paper's supplement, interim and the
lead's until ``close``), ``close`` (the lead); ``export-web`` and ``import`` (the study for online
raters) are :mod:`.study_web_cmds`'.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import secrets
import sys
from pathlib import Path

from ..core.errors import FapreviewError
from ..review.study.protocol import (DISTRACTORS, MAX_SEED, check_distractors, control_specs,
                                     current_answers, default_distractors)
from ..review.study.records import Progress, Study, Trial
from ..review.study.report import build_report, write_report
from ..review.study.roles import own_items_line
from . import study_web_cmds
from .blind_view import add_all_option, reader, wants_lead_view
from .db_cmds import open_store, reviewer
from .common import add_source_options, check_out, sources_from_args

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
    p.add_argument("--distractors", metavar="N|WORD,...",
                   help=f"words offered besides the items' so that none is found by elimination: "
                        f"a number of the lexicon's words nearest the items' (default "
                        f"{DISTRACTORS}, fewer if the ten keys leave no room), or the words; 0: none")
    p.add_argument("--own-items", choices=("warn", "refuse"), default="warn",
                   help="when an item's creator or approver is on (or joins) the panel: warn "
                        "(default) or refuse")
    add_source_options(p)
    p.set_defaults(func=cmd_create)

    p = ssub.add_parser("close", parents=[common],
                        help="close a study (its lead): every answer final, the report final")
    p.add_argument("id", type=int, metavar="ID")
    add_all_option(p)  # the lead's view: a closed study's words and answers are everybody's
    p.set_defaults(func=cmd_close)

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

    p = ssub.add_parser("report", parents=[common], help="CSV, JSON, HTML and plots of a study "
                                                         "(interim and the lead's until closed)")
    p.add_argument("id", type=int, metavar="ID")
    p.add_argument("-o", "--out", required=True, metavar="DIR", help="a new or empty folder")
    p.add_argument("--no-thumbnails", action="store_true",
                   help="leave out the faces' thumbnails (nothing is rendered)")
    p.add_argument("--mesh", metavar="DIR", help="another head directory")
    add_all_option(p)
    p.set_defaults(func=cmd_report)
    study_web_cmds.register(ssub, common)


def _distractors(args: argparse.Namespace, store: object, words: set[str]) -> tuple[str, ...]:
    """--distractors as words: given, or the lexicon's nearest (a number, default 2)."""
    lexicon, _ = sources_from_args(args)
    given = (args.distractors or "").strip()
    if given and not given.isdigit():
        return check_distractors([w for w in given.split(",") if w.strip()], lexicon)
    wanted = DISTRACTORS if not given else int(given)
    return default_distractors(lexicon, words, args.controls, wanted)


def _item_words(store: object, items: list[str]) -> set[str]:
    """The words the items were made for (a refusal of a bad item comes from the study itself)."""
    from ..core.review_terms import Target

    words = set()
    for item in items:
        try:
            detail = store.candidate(Target.parse(item).candidate_id)  # type: ignore[attr-defined]
        except (FapreviewError, ValueError):
            continue
        if detail.request.request.term:
            words.add(detail.request.request.term)
    return words


def cmd_create(args: argparse.Namespace) -> int:
    seed = secrets.randbelow(MAX_SEED + 1) if args.seed is None else args.seed
    panel = [n for n in (args.panel or "").split(",") if n.strip()]
    controls, digest = [], None
    if args.controls:
        _, library = sources_from_args(args)
        controls, digest = control_specs(library), library.digest
    with open_store(args) as store:
        extra = _distractors(args, store, _item_words(store, args.items))
        sid = store.studies.create(args.name, reviewer(args, store), args.items, controls=controls,
                                   panel=panel, mode="clip" if args.clip else "still", seed=seed,
                                   library_digest=digest, distractors=extra,
                                   own_items=args.own_items)
        study = store.studies.get(sid)
        own = store.studies.own_items(sid)
    print(sid)
    print(f"study {sid} {study.name!r}: {len(study.items)} items, {len(study.controls)} controls, "
          f"panel {', '.join(study.panel) or 'open'}, {study.settings.mode}, seed {seed}; choices: "
          f"{', '.join(study.choices)}", file=sys.stderr)
    if own:
        print(f"fapreview: warning: {own_items_line(sid, own)}", file=sys.stderr)
    return 0


def cmd_close(args: argparse.Namespace) -> int:
    with open_store(args) as store:
        lead = reader(store, args).studies
        study = lead.close(args.id, reviewer(args, store))
        _, log, _ = lead.answers(args.id)
    assert study.closed is not None
    print(f"closed study {study.id} {study.name!r} ({len(log)} answers): every answer is final, "
          f"and its report is final")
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
    closed = ("" if study.closed is None else
              f"; closed on {study.closed.closed} by {study.closed.closed_by}")
    print(f"study {study.id} {study.name!r}: {len(study.items)} items, {len(study.controls)} "
          f"controls, {study.settings.mode}; panel {', '.join(study.panel) or 'open'}{closed}")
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
        mine = store.as_reviewer(name).studies
        progress = mine.start(args.id, name)
        if progress.session is not None and not progress.current and not progress.study.panel:
            own = mine.own_items(args.id, [progress.reviewer])  # joining an open panel
            if own:
                print(f"fapreview: warning: {own_items_line(args.id, own)}", file=sys.stderr)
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


def render_stills(trials: list[Trial], size: int, mesh: str | None = None) -> dict[int, bytes]:
    """Trial number -> a PNG of its face (the still), every face rendered by one renderer."""
    from ..face.render import RenderRequest, RenderService

    with RenderService(mesh) as service:
        return {t.number: service.render(RenderRequest(values=tuple(t.values.items()), size=size,
                                                       mesh_dir=mesh)).png(6) for t in trials}


#: The size of a face's thumbnail in report.html.
THUMBNAIL = 128


def cmd_report(args: argparse.Namespace) -> int:
    check_out(args.out, "folder")  # before the statistics, which take seconds
    with open_store(args, readonly=not wants_lead_view(args)) as store:
        data = reader(store, args).studies.report_data(args.id)
    if not data.log and not data.runs:  # refused before anything is rendered
        build_report(data, figures=False)
    faces = {} if args.no_thumbnails else render_stills(list(data.study.trials), THUMBNAIL, args.mesh)
    files = build_report(data, thumbnails=faces)
    out = write_report(files, args.out)
    summary = json.loads(files["summary.json"])

    def shown(x: float | None) -> str:
        return "n/a" if x is None else f"{x:.3f}"

    groups = []
    for name, part in summary["groups"].items():
        counted = f"{part['answers']} answers"
        if name == "lab":  # what answers.csv holds: a correction replaces its answer
            current = current_answers(data.log)
            rows = len({(who, number) for who, number, _ in current})
            replaced = len(data.log) - len(current)
            counted += (f" in {rows} rows of answers.csv (a row per reviewer and face)"
                        + (f", {replaced} corrected answers replaced" if replaced else ""))
        groups.append(f"{name}: {counted}; Fleiss' kappa {shown(part['fleiss_kappa'])}, "
                      f"Krippendorff's alpha (nominal) {shown(part['krippendorff_alpha_nominal'])}")
    print(f"wrote {len(files)} files to {out} ({summary['report']} report): " + "; ".join(groups))
    return 0
