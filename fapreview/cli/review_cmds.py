"""Sub-commands of the review layer: headless review (``review ...``), ``export`` and ``db ...``
(in :mod:`.db_cmds`).

Each command opens the store, does one thing through :class:`~fapreview.review.store.Store` (the
same API the app uses) and closes it; reading commands open the database read-only, so they also
work on a write-protected copy. ``--db`` takes a path (an SQLite file) or a ``postgresql://`` URL.
"""

from __future__ import annotations

import argparse
import sys

from ..core.faps import FAPS
from ..core.review_terms import STATUSES
from ..review.db import default_target
from ..review.export import export
from ..review.policies import parse_policy
from ..review.policy import POLICY_HELP
from ..review.records import CandidateDetail, CandidateRow, VerdictRow
from ..review.store import Store
from . import db_cmds, engine_cmds, revision_cmds, rules_cmds
from .blind_view import EVERYTHING, HIDDEN_TEXT, View, add_all_option, reader, wants_lead_view
from .rules_cmds import RULE_OPTIONS, in_review, stored_rules
from .db_cmds import REVIEWER_ENV, open_store, reviewer
from .common import (add_animation_options, add_player_option, add_request_options,
                     print_range_warnings, result_from_args)



def _common() -> argparse.ArgumentParser:
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--db", metavar="PATH|URL",
                        help="the review: an SQLite file or a postgresql://USER@HOST:PORT/DATABASE "
                             f"server (default: $FAPREVIEW_DB or {_shown_default()})")
    common.add_argument("--reviewer", metavar="NAME",
                        help=f"who is reviewing (default: ${REVIEWER_ENV} or the login name)")
    return common


def _shown_default() -> str:
    try:
        return str(default_target())
    except Exception:  # never let help text fail
        return "db/fapreview.sqlite3"


def _policy_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--policy", default="majority", metavar="POLICY", help=POLICY_HELP)


def _all_arg(p: argparse.ArgumentParser) -> None:
    add_all_option(p)


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``review``, ``export`` and ``db`` to the fapreview parser."""
    common = _common()
    _register_review(sub, common)
    revision_cmds.register_archetypes(sub, common)  # under the core's `archetypes`, made before
    p = sub.add_parser("export", parents=[common], help="write the approved profiles: .fap, JSON, CSV; "
                                                          "glTF, ARKit, FACS")
    p.add_argument("-o", "--out", required=True, metavar="DIR",
                   help="a new or empty folder, or an earlier export (replaced as a whole)")
    add_animation_options(p)
    add_player_option(p)
    engine_cmds.add_engine_options(p, engine_cmds.EXPORT_FORMATS)
    _policy_arg(p)
    _all_arg(p)
    p.set_defaults(func=cmd_export)
    db_cmds.register(sub, common)
    rules_cmds.register(sub, common)


def _register_review(sub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    review = sub.add_parser("review", help="review candidates headless: add, list, show, judge, undo")
    rsub = review.add_subparsers(dest="review_command", metavar="ACTION", required=True)

    p = rsub.add_parser("add", parents=[common], help="generate candidates and store them for review")
    add_request_options(p)
    p.add_argument("--no-memory", dest="memory", action="store_false",
                   help="offer only the rules' candidates, not also the corrected profiles the "
                        "panel approved for the same word or a point near it")
    p.set_defaults(func=cmd_add)

    p = rsub.add_parser("list", parents=[common], help="candidates with their review status")
    p.add_argument("--status", choices=STATUSES, help="only candidates with this status")
    p.add_argument("--request", type=int, metavar="ID", help="only the candidates of one request")
    p.add_argument("--todo", action="store_true", help="only those the reviewer has not judged yet")
    _policy_arg(p)
    _all_arg(p)
    p.set_defaults(func=cmd_list)

    p = rsub.add_parser("show", parents=[common], help="one candidate: ranges, trace, samples, verdicts")
    p.add_argument("id", metavar="ID", help="a candidate id (12) or a sample (12/1: its first)")
    _policy_arg(p)
    _all_arg(p)
    p.set_defaults(func=cmd_show)

    for verdict, help_text in (("approve", "approve a candidate or a sample"),
                               ("reject", "reject a candidate or a sample"),
                               ("skip", "pass on a candidate or a sample (counts neither way)")):
        p = rsub.add_parser(verdict, parents=[common], help=help_text)
        p.add_argument("id", metavar="ID", help="a candidate id (12) or a sample (12/1: its first)")
        p.add_argument("--comment", "-m", help="why (kept with the verdict)")
        p.add_argument("--seconds", type=float, help="time spent judging, in seconds")
        p.set_defaults(func=cmd_verdict, verdict=verdict)

    p = rsub.add_parser("undo", parents=[common], help="undo the reviewer's latest verdict (repeatable)")
    p.set_defaults(func=cmd_undo)

    p = rsub.add_parser("history", parents=[common], help="the verdict log, oldest first")
    p.add_argument("id", nargs="?", metavar="ID", help="only this candidate (12) or sample (12/1: its first)")
    p.add_argument("--mine", action="store_true", help="only the reviewer's own verdicts")
    _all_arg(p)
    p.set_defaults(func=cmd_history)
    revision_cmds.register_review(rsub, common)


# ------------------------------------------------------------------------------------ helpers


def _as_stored(store: Store, name: str) -> str:
    """The reviewer as the store records them, saying so when that differs from ``name`` by case
    (names are compared without case: "alice" is the stored "Alice")."""
    stored = store.reviewer_name(name)
    if stored != name.strip():
        print(f"fapreview: note: the reviewer {name.strip()!r} is the stored reviewer {stored!r} "
              "(names are compared without case); recorded as " + stored, file=sys.stderr)
    return stored


def _status_text(row: CandidateRow) -> str:
    text: str = row.status
    if row.n_samples and row.approved_samples:
        text += f" ({row.approved_samples}/{row.n_samples} samples approved)"
    return text


def _verdict_line(v: VerdictRow, superseded: set[int]) -> str:
    what: str = v.verdict or "no verdict"
    if v.action == "undo":
        what = f"undo #{v.undoes} -> {what}"
    extra = f" ({v.seconds:g} s)" if v.seconds is not None else ""
    note = f"  {v.comment!r}" if v.comment else ""
    old = "  [superseded]" if v.id in superseded else ""
    return f"  #{v.id:<5} {v.created}  {v.reviewer:<12} {str(v.target):<7} {what}{extra}{note}{old}"


# ----------------------------------------------------------------------------------- commands


def cmd_add(args: argparse.Namespace) -> int:
    # a request that needs no set of the review is checked before the review is opened
    result = None if in_review(args.rules) else result_from_args(args)  # with both digests
    with open_store(args) as store:
        if result is None:
            result = result_from_args(args, stored_rules(store, args.rules))
        print_range_warnings(result)
        request_id = store.add_result_once(result, _as_stored(store, reviewer(args, store)),
                                           remember=args.memory)
        rows = store.candidates(request_id=request_id)
        where = store.location
    print(f"request {request_id}: {result.request.label.text}, {len(rows)} candidates stored in "
          f"{where}" + (f" (rule set {result.request.options.rule_set.label})"
                        if result.request.options.rules is not None else ""))
    for row in rows:
        sources = " + ".join(f"{a} P({k})" for a, k in zip(row.pair, row.profiles, strict=False))
        memo = "  remembered: the panel's corrected profile" if ".mem" in row.key else ""
        print(f"  {row.id:>5}  {row.key:<22} {sources}, {row.n_samples} samples{memo}")
    return 0


def cmd_list(args: argparse.Namespace) -> int:
    policy = parse_policy(args.policy)
    with open_store(args, readonly=not wants_lead_view(args)) as opened:
        queue = reviewer(args, opened) if args.todo else None
        store = reader(opened, args, queue)
        view = View.of(store)
        rows = store.candidates(status=args.status if view.shown is None else None,
                                request_id=args.request, policy=policy, unjudged_by=queue)
    if view.shown is not None:  # a status filter must not show what the status of the rest is
        rows = [r for r in rows if args.status is None or (view.sees(r.target) and r.status == args.status)]
    if not rows:
        print("no candidates" + (f" with status {args.status}" if args.status else ""))
        return 0
    print(f"{'id':>5}  {'request':>7}  {'label':<14} {'candidate':<22} {'samples':>7}  "
          f"{'+':>3} {'-':>3} {'=':>3}  status ({policy.name})")
    for r in rows:
        counts = (f"{r.tally.approvals:>3} {r.tally.rejections:>3} {r.tally.skips:>3}  {_status_text(r)}"
                  if view.sees(r.target) else f"{'-':>3} {'-':>3} {'-':>3}  {HIDDEN_TEXT}")
        print(f"{r.id:>5}  {r.request_id:>7}  {r.label:<14} {r.key:<22} {r.n_samples:>7}  {counts}")
    return 0


def _show(detail: CandidateDetail, view: View = EVERYTHING) -> list[str]:
    row, req, cand = detail.row, detail.request, detail.candidate
    sources = " + ".join(f"{a} P({k})" for a, k in zip(row.pair, row.profiles, strict=False))
    options = req.request.options.as_dict()
    lines = [
        f"candidate {row.id} ({row.key}) of request {req.id}: {row.label}, {sources}",
        f"status: {_status_text(row)}; on the candidate itself {row.own_status} "
        f"({row.tally.approvals} approve, {row.tally.rejections} reject, {row.tally.skips} skip)"
        if view.sees(row.target) else f"status: {HIDDEN_TEXT}",
        f"request by {req.created_by} at {req.created}; lexicon {str(req.lexicon_digest)[:12]}, "
        f"library {str(req.library_digest)[:12]}; options "
        + ", ".join(f"{k}={v}" for k, v in sorted(options.items())
                    if "rules" not in options or k not in RULE_OPTIONS)
        + (f"; rule set {req.request.options.rule_set.label}" if "rules" in options else ""),
        *(f"note: {note}" for note in (*req.notes, *detail.notes)),
        "",
        f"{'FAP':>4} {'name':<22} {'rule':<13} {'range':>14}"
        + "".join(f" {'s' + str(s.index + 1):>6}" for s in detail.samples),  # from 1
    ]
    for fap in sorted(set(cand.faps) | set(cand.trace)):
        entry = cand.trace.get(fap)
        rng = cand.faps.get(fap)
        text = "dropped" if rng is None else f"[{rng[0]}, {rng[1]}]"
        name = FAPS[fap].name if fap in FAPS else "?"
        line = f"{fap:>4} {name:<22} {entry.rule if entry else '':<13} {text:>14}"
        line += "".join(f" {s.sample.values.get(fap, ''):>6}" for s in detail.samples)
        lines.append(line)
    return lines + _samples_and_verdicts(detail, view)


def _samples_and_verdicts(detail: CandidateDetail, view: View) -> list[str]:
    lines = []
    if detail.samples:
        lines.append("")
        for s in detail.samples:
            lines.append(f"sample {s.target}: seed {s.sample.seed}, " + (
                s.status + (f" (own verdicts: {s.tally.approvals} approve, {s.tally.rejections} reject)"
                            if s.tally.reviewers else "") if view.sees(s.target) else HIDDEN_TEXT))
    lines.append("")
    history = view.history(detail.history)
    if history:
        superseded = {v.supersedes for v in history if v.supersedes is not None}
        lines.append("verdicts (oldest first):")
        lines += [_verdict_line(v, superseded) for v in history]
    else:
        lines.append("no verdicts yet" if view.shown is None else "no verdicts of yours yet")
    unseen = [t for t in (detail.row.target, *(s.target for s in detail.samples)) if not view.sees(t)]
    if unseen:
        lines.append(f"others' verdicts on {', '.join(map(str, unseen))} stay hidden until you "
                     "judge them (--all: the lead's view)")
    return lines


def cmd_show(args: argparse.Namespace) -> int:
    with open_store(args, readonly=not wants_lead_view(args)) as opened:
        policy = parse_policy(args.policy)
        store = reader(opened, args)
        detail = store.candidate(args.id, policy)
        view = View.of(store)
        chain = store.lineage(detail.row.id)
    print("\n".join(_show(detail, view) + [""] * (len(chain) > 1)
                    + revision_cmds.lineage_lines(chain)))
    return 0


def cmd_verdict(args: argparse.Namespace) -> int:
    with open_store(args) as store:
        name = _as_stored(store, reviewer(args, store))
        row = store.record_verdict(name, args.id, args.verdict, args.comment, args.seconds)
        status = store.status(row.target)
    print(f"recorded #{row.id}: {name} {row.verdict}s {row.target}"
          + (f" (replacing #{row.supersedes})" if row.supersedes else "") + f"; now {status}")
    return 0


def cmd_undo(args: argparse.Namespace) -> int:
    with open_store(args) as store:
        name = _as_stored(store, reviewer(args, store))
        row = store.undo(name)
        mine = store.as_reviewer(name)
        status: str | None = mine.status(row.target) if row else None
        if row is not None and not View.of(mine).sees(row.target):
            status = HIDDEN_TEXT
    if row is None:
        print(f"{name} has nothing left to undo")
        return 1
    print(f"undid #{row.undoes}: {name}'s verdict on {row.target} is now "
          f"{row.verdict or 'none'}; {row.target} is {status}")
    return 0


def cmd_history(args: argparse.Namespace) -> int:
    with open_store(args, readonly=not wants_lead_view(args)) as opened:
        store = reader(opened, args)
        rows = store.history(args.id, reviewer(args, opened) if args.mine else None)
    if not rows:
        print("no verdicts")
        return 0
    superseded = {v.supersedes for v in rows if v.supersedes is not None}
    print("\n".join(_verdict_line(v, superseded) for v in rows))
    return 0


def cmd_export(args: argparse.Namespace) -> int:
    engines = engine_cmds.export_formats(args)
    with open_store(args, readonly=not wants_lead_view(args)) as opened:
        store = reader(opened, args)  # a reviewer's export holds only what they may see
        if engines:
            done = engine_cmds.cmd_export_engines(args, store)
            report, out_dir, extra = done.report, done.out_dir, list(done.engine_files)
        else:
            report = export(store, args.out, args.policy, args.animated, args.fps, args.onset,
                            args.apex, args.offset, args.player)
            out_dir, extra = report.out_dir, []
    target = "" if args.player == "generic" else f" for {args.player.capitalize()}"
    for warning in report.warnings:
        print(f"fapreview: warning: {warning}", file=sys.stderr)
    print(f"exported {report.profiles} approved profiles and {len(report.fap_files)} "
          f"{'animated' if args.animated else 'static'} .fap files{target} to {out_dir} "
          f"({report.policy} policy)" + (f"; with {', '.join(engines)}: {', '.join(extra)}" if extra else ""))
    return 0
