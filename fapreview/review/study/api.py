"""Recognition studies in the review store: what :attr:`Store.studies` gives the command line and
the app. Every method is one transaction, as the store's are.

* the lead creates a study from stored candidates' samples (pending or approved), with the
  archetypes' profiles and the neutral face as controls if asked, a panel and a seed;
* each reviewer starts it (their order is drawn from the seed and recorded), answers the blind
  phase (label, intensity, confidence) and then the informed phase (similarity to the intended
  word), every answer an append-only row committed before the next trial is shown;
* the figures of each tested target feed the approval policies and the export's provenance.
"""

from __future__ import annotations

import builtins  # a Studies method is named list, which hides the type in its class
import os
import uuid as uuids
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import TypeVar

from ...core.animation import Timing
from ...core.datafile import dumps
from ...core.errors import UnknownTargetError
from ...core.profile import centre_values
from ...core.review_terms import Status, Target, TargetLike
from ..db import utc_now
from ..engine.base import Engine, Tx
from .. import sight
from ..policies import parse_policy
from ..queries import details
from ..verdicts import check_name, check_uuid, no_sample, reviewer_id
from . import roles, rows
from .online import ImportProblems, already_there, store_runs
from .web.data import DataError, ParsedRun, parse_runs
from .web.draw import study_digest
from .protocol import (StudyError, TrialSpec, check_distractors, check_label, check_rating,
                       check_seconds, check_seed, check_study_name, choice_list, current_answers,
                       draw_session, next_step, numbering, phase_of)
from .records import (Answer, Figures, Group, Mode, OnlineRun, OwnItem, OwnItems, Phase,
                      Progress, ReportData, Session, Settings, Study, StudyRow, Trial)

T = TypeVar("T")


class Studies:
    """The studies of one review database (``store.studies``), as ``viewer`` may see them (None:
    everything; see :mod:`fapreview.review.sight`)."""

    def __init__(self, db: Engine, name: Callable[[str], str] = check_name,
                 viewer: str | None = None) -> None:
        self._db = db
        self._name = name  # a reviewer's name as stored (the store's reviewer_name: no case)
        self._viewer = viewer

    def _read(self, fn: Callable[[Tx], T], doing: str = "reading") -> T:
        return sight.read(self._db, self._viewer, fn, doing)

    def _write(self, fn: Callable[[Tx], T], doing: str) -> T:
        return sight.write(self._db, self._viewer, fn, doing)

    # -- the lead -------------------------------------------------------------------------------

    def create(self, name: str, lead: str, items: Iterable[TargetLike], *,
               controls: Sequence[TrialSpec] = (), panel: Iterable[str] = (),
               mode: Mode = "still", seed: int = 0, timing: Timing | None = None,
               library_digest: str | None = None, distractors: Sequence[str] = (),
               own_items: OwnItems = "warn") -> int:
        """Store a study and return its id (the first of a database is 1). ``items`` are targets:
        ``12`` takes every sample of candidate 12 (its range centres when it has none), ``12/1``
        its first sample (as ``(12, 0)`` does); each must be pending or approved and come from a
        word. ``controls``: the catch trials
        (:func:`~fapreview.review.study.protocol.control_specs`). ``distractors``: words offered
        besides the items' (:func:`~fapreview.review.study.protocol.default_distractors`).
        ``own_items="refuse"`` refuses a panel member who made or approved an item (now, and
        when they join an open panel); "warn" leaves the warning to the caller
        (:meth:`own_items`). Refused whole, with one line that says why, when anything is
        wrong."""
        title = check_study_name(name)
        who = self._name(lead)
        members = sorted({self._name(n) for n in panel})
        if mode not in ("still", "clip"):
            raise StudyError(f"a study shows a still or a clip, not {mode!r}")
        check_seed(seed)
        targets = [Target.parse(t) for t in items]
        if not targets:
            raise StudyError("a study needs at least one item: --items ID[/S] ...")
        if own_items not in ("warn", "refuse"):
            raise StudyError(f"own items are 'warn' or 'refuse', not {own_items!r}")
        extra = check_distractors(distractors)

        def write(tx: Tx) -> int:
            specs = _item_specs(tx, targets) + list(controls)
            words = {s.intended for s in specs if s.kind == "item"}
            settings = Settings(mode, choice_list(words, bool(controls), extra),
                                bool(controls), timing or Timing(), library_digest,
                                tuple(sorted(set(extra) - words)), own_items)
            sid = tx.insert("INSERT INTO studies (name, created, created_by, seed, settings)"
                            " VALUES (?, ?, ?, ?, ?)",
                            (title, utc_now(), reviewer_id(tx, who), seed, dumps(settings.as_dict(), None)))
            tx.executemany(
                "INSERT INTO study_trials (study_id, number, kind, candidate_id, sample_id, intended,"
                " fap_values, source) VALUES (?, ?, ?, ?, ?, ?, ?, ?)",
                [(sid, number, s.kind, None if s.target is None else s.target.candidate_id,
                  s.sample_row, s.intended, dumps({str(f): v for f, v in s.values.items()}, None),
                  dumps(dict(s.source), None))
                 for s, number in zip(specs, numbering(len(specs), seed), strict=True)])
            tx.executemany("INSERT INTO study_panel (study_id, name) VALUES (?, ?)",
                           [(sid, m) for m in members])
            if own_items == "refuse":
                found = roles.own_items(tx, rows.study(tx, sid))
                if found:
                    raise StudyError(roles.own_items_line(sid, found) + " (--own-items refuse)")
            return sid

        return self._write(write, doing="storing a study in")

    def close(self, study_id: int, lead: str) -> Study:
        """Close the study (its lead only, :mod:`.roles`; recorded under ``lead``): from then on
        every answer is final (the store refuses new ones, informed corrections too), the
        intended words and every answer are every reader's, and its report is final. The study as
        closed."""
        who = self._name(lead)

        def write(tx: Tx) -> Study:
            found = rows.study(tx, study_id, shown=False)
            if found.closed is not None:
                raise StudyError(f"study {study_id} was closed already, on {found.closed.closed} "
                                 f"by {found.closed.closed_by}")
            roles.require_lead(self._db.rights, tx, f"closing study {study_id}")
            tx.execute("INSERT INTO study_closures (study_id, closed, closed_by) VALUES (?, ?, ?)",
                       (study_id, utc_now(), reviewer_id(tx, who)))
            return rows.study(tx, study_id)

        return self._write(write, doing="closing a study in")

    def import_runs(self, study_id: int, lead: str,
                    files: Sequence[str | os.PathLike[str]]) -> list[OnlineRun]:
        """Read jsPsych's data ``files`` (JSON or CSV of the study's web bundle) and store their
        runs as online raters' answers (the lead only): all of them, or, when any file is bad (not
        whole, another study's, impossible ratings, edited, imported before, given twice), none,
        with one line per bad file (:class:`~.online.ImportProblems`). A run that failed the
        attention check is stored and kept apart (``OnlineRun.counted`` is False). The lead's
        (:mod:`.roles`), recorded under ``lead``. The runs stored."""
        name = self._name(lead)
        doing = f"importing online runs into study {study_id}"

        def read(tx: Tx) -> tuple[Study, dict[str, int]]:
            roles.require_lead(self._db.rights, tx, doing)
            return rows.study(tx, study_id), _digests(tx)

        study, others = self._read(read)
        problems: list[str] = []
        parsed: list[ParsedRun] = []
        seen: dict[str, str] = {}
        for path in map(Path, files):
            try:
                found = parse_runs(path, study, {d: i for d, i in others.items() if i != study.id})
            except OSError as err:
                problems.append(f"{path}: {err.strerror or err}")
                continue
            except DataError as err:
                problems.append(str(err))
                continue
            for run in found:
                if run.run in seen:
                    problems.append(f"{run.source}: run {run.run} is in {seen[run.run]} too (the "
                                    "same data twice); nothing was imported")
                    continue
                seen[run.run] = run.source
                parsed.append(run)
        problems += self._read(lambda tx: already_there(tx, study_id, parsed))
        if problems:
            raise ImportProblems(problems)

        def write(tx: Tx) -> list[OnlineRun]:
            roles.require_lead(self._db.rights, tx, doing)
            return store_runs(tx, rows.study(tx, study_id), name, parsed)

        return self._write(write, doing="importing online runs into")

    def own_items(self, study_id: int, names: Iterable[str] | None = None) -> list[OwnItem]:
        """Who on the panel (or among ``names``) made or approved one of the study's items."""
        wanted = None if names is None else {self._name(n) for n in names}
        return self._read(lambda tx: roles.own_items(tx, rows.study(tx, study_id, shown=False),
                                                        wanted))

    # -- reading --------------------------------------------------------------------------------

    def list(self) -> list[StudyRow]:
        return self._read(rows.listing)

    def get(self, study_id: int) -> Study:
        return self._read(lambda tx: rows.study(tx, study_id))

    def answers(self, study_id: int) -> tuple[Study, builtins.list[Answer], dict[str, Session]]:
        """The study, its whole answer log (oldest first) and every reviewer's session, in one
        snapshot: what the report reads. A reviewer who has not finished the study yet may not
        read the others' answers: refused."""
        def read(tx: Tx) -> tuple[Study, builtins.list[Answer], dict[str, Session]]:
            found = rows.study(tx, study_id)
            if tx.sight is not None and found.id not in tx.sight.finished:
                raise StudyError(f"the answers to study {found.id} are the lead's to read until "
                                 f"you ({tx.sight.name}) have finished it: every blind answer and "
                                 "every similarity")
            return found, rows.answers(tx, study_id), rows.sessions(tx, study_id)
        return self._read(read)

    def lead_view(self, study_id: int) -> Study:
        """The study with its intended words, for its lead only (:mod:`.roles`: the web bundle
        seals them)."""
        def read(tx: Tx) -> Study:
            roles.require_lead(self._db.rights, tx, f"exporting study {study_id} for online raters",
                               records=False)
            return rows.study(tx, study_id)
        return self._read(read)

    def report_data(self, study_id: int) -> ReportData:
        """Everything the report reads, in one snapshot: the lab panel's log and sessions, and the
        online runs with their answers. A closed study's report is final and every reader's (its
        words and answers are); an open one's is interim and the lead's only (:mod:`.roles`), as
        the panel must not see the others' answers or the intended words while some are still
        judging."""
        def read(tx: Tx) -> ReportData:
            found = rows.study(tx, study_id)
            why = None if found.closed is not None else roles.lead_refusal(
                self._db.rights, tx, f"study {study_id} is open: its interim report", records=False)
            if why is not None:
                raise StudyError(f"{why}; the report is every reader's once the lead closes the "
                                 f"study (`fapreview study close {study_id}`)")
            return ReportData(found, rows.answers(tx, study_id), rows.sessions(tx, study_id),
                              tuple(rows.online_runs(tx, study_id)),
                              tuple(rows.online_answers(tx, study_id)))
        return self._read(read)

    def progress(self, study_id: int, reviewer: str) -> Progress:
        """Where ``reviewer`` stands, without starting them (their order is shown as it will be
        drawn)."""
        name = self._name(reviewer)
        return self._read(lambda tx: _progress(tx, rows.study(tx, study_id), name, None))

    def status(self, study_id: int) -> builtins.list[Progress]:
        """Every panel member's (and any other reviewer's who started) progress, by name; a
        reviewer who has not finished the study, who may not read the others' answers, gets
        their own only."""
        def read(tx: Tx) -> list[Progress]:
            found = rows.study(tx, study_id)
            names = sorted(set(found.panel) | set(rows.sessions(tx, study_id)))
            if tx.sight is not None and found.id not in tx.sight.finished:
                names = [tx.sight.name]
            return [_progress(tx, found, n, None) for n in names]
        return self._read(read)

    def figures(self, candidate_ids: Sequence[int] | None = None,
                group: Group = "lab") -> dict[Target, Figures]:
        """Each tested target's figures from the latest study that tested it, from ``group``'s
        answers (the lab panel's, or the online raters' that passed the attention check), as the
        reader may see them."""
        return self._read(lambda tx: rows.figures(tx, candidate_ids, group))

    # -- a reviewer -----------------------------------------------------------------------------

    def start(self, study_id: int, reviewer: str) -> Progress:
        """Start ``reviewer`` on the study (draw and record their order, once) and say where they
        stand: the next trial, or done."""
        name = self._name(reviewer)

        def write(tx: Tx) -> Progress:
            found = rows.study(tx, study_id)
            _admit(tx, found, name)
            return _progress(tx, found, name, _session(tx, found, name))

        return self._write(write, doing="starting a study in")

    def answer(self, study_id: int, number: int, reviewer: str, *, label: str | None = None,
               intensity: int | None = None, confidence: int | None = None,
               similarity: int | None = None, seconds: float | None = None,
               correct: bool = False, uuid: str | uuids.UUID | None = None) -> builtins.list[Answer]:
        """Append ``reviewer``'s answer to trial ``number``: the blind one (label, intensity,
        confidence), the informed one (similarity), or both in that order. A second answer to a
        trial and phase is refused unless ``correct`` (then it supersedes the first); the
        informed phase begins once every blind answer is in, and from then on (the intended words
        may have been shown) the blind answers are final. ``uuid`` makes a call sent again store once. The
        rows stored, committed when this returns."""
        name = self._name(reviewer)
        blind, informed = phase_of(label, intensity, confidence, similarity)
        check_seconds(seconds)
        uid = check_uuid(uuid)

        def write(tx: Tx) -> list[Answer]:
            again = None if uuid is None else rows.answer_by_uuid(tx, uid)  # a new one is new
            if again is not None:
                return [again]
            found = rows.study(tx, study_id, shown=False)
            _admit(tx, found, name)
            trial = _trial(found, number)
            _session(tx, found, name)  # answering starts the reviewer, as `study next` does
            current = {(n, p): a for (r, n, p), a in
                       current_answers(rows.answers(tx, study_id, name)).items()}
            who = reviewer_id(tx, name)
            stored = []
            values: tuple[str | None, int | None, int | None, int | None]
            if blind:
                values = (check_label(found, str(label)), check_rating("intensity", intensity),
                          check_rating("confidence", confidence), None)
                _may_answer(found, trial.number, "blind", current, correct)
                stored.append(_insert(tx, found, trial.id, trial.number, name, who, "blind", values,
                                      seconds, current, uid))
                current[(trial.number, "blind")] = stored[-1]
            if informed:
                values = (None, None, None, check_rating("similarity", similarity))
                _may_answer(found, trial.number, "informed", current, correct)
                stored.append(_insert(tx, found, trial.id, trial.number, name, who, "informed",
                                      values, None if blind else seconds, current,
                                      str(uuids.uuid5(uuids.UUID(uid), "informed")) if blind else uid))
            return stored

        return self._write(write, doing=f"recording an answer of {name!r} in")


# --------------------------------------------------------------------------------- inside


def _item_specs(tx: Tx, targets: list[Target]) -> list[TrialSpec]:
    """The items ``targets`` name, checked: each exists, comes from a word, is pending or
    approved, and is named once."""
    wanted = sorted({t.candidate_id for t in targets})
    found = {d.row.id: d for d in details(tx, parse_policy(None), wanted)}
    specs: list[TrialSpec] = []
    seen: set[Target] = set()
    for target in targets:
        detail = found.get(target.candidate_id)
        if detail is None:
            raise UnknownTargetError(f"there is no candidate {target.candidate_id} in {tx.location}")
        word = detail.request.request.term
        if not word:
            raise StudyError(f"candidate {target.candidate_id} was made for the point "
                             f"{detail.row.label}, not a word: a study needs the word it shows")
        samples = [s for s in detail.samples
                   if target.sample_index is None or s.index == target.sample_index]
        if target.is_sample and not samples:
            raise no_sample(target, len(detail.samples))
        shown: list[tuple[Target, int | None, Mapping[int, int], Status, int | None]]
        shown = [(s.target, s.id, s.sample.values, s.status, s.sample.seed) for s in samples] or [
            (detail.row.target, None, centre_values(detail.candidate.faps),
             detail.row.status, None)]
        for where, sample_row, values, status, seed in shown:
            if where in seen:
                raise StudyError(f"item {where} is given twice")
            if status == "rejected":
                raise StudyError(f"item {where} is rejected (majority policy); a study tests "
                                 "pending or approved faces")
            seen.add(where)
            # the stored source names the item in the machine form (12/0, Target.key), as
            # study rows stored before people's numbering do
            specs.append(TrialSpec("item", word, dict(values), {
                "kind": "item", "target": where.key, "candidate": detail.row.id,
                "key": detail.row.key, "request": detail.request.id, "word": word,
                "sample_seed": seed, "status_when_chosen": status,
                "values": "the sample" if sample_row is not None else "range centres"},
                where, sample_row))
    return specs


def _digests(tx: Tx) -> dict[str, int]:
    """Every study's digest (what its web bundle's data carry) -> its id."""
    return {study_digest(rows.study(tx, int(sid))): int(sid)
            for (sid,) in tx.rows("SELECT id FROM studies ORDER BY id")}


def _admit(tx: Tx, study: Study, name: str) -> None:
    """Refuse a reviewer not on the panel, any answer to a closed study, and (when the study says
    so) a reviewer who made or approved one of its items joining its open panel."""
    if not study.admits(name):
        raise StudyError(f"{name} is not on the panel of study {study.id} "
                         f"({', '.join(study.panel)})")
    if study.closed is not None:
        raise StudyError(f"study {study.id} is closed (on {study.closed.closed} by "
                         f"{study.closed.closed_by}): its answers are final")
    if study.settings.own_items == "refuse" and not study.panel:
        found = roles.own_items(tx, study, {name})
        if found:
            raise StudyError(roles.own_items_line(study.id, found) + " (the study refuses them)")


def _trial(study: Study, number: int) -> Trial:
    try:
        return study.trial(int(number))
    except (KeyError, ValueError):
        raise StudyError(f"study {study.id} has no item {number} (its items are numbered "
                         f"1-{len(study.trials)})") from None


def _session(tx: Tx, study: Study, name: str) -> Session:
    """The reviewer's recorded order, drawn and stored on their first call."""
    found = rows.sessions(tx, study.id, name).get(name)
    if found is not None:
        return found
    drawn = draw_session(study, name, utc_now())
    tx.execute("INSERT INTO study_sessions (study_id, reviewer_id, seed, blind_order, informed_order,"
               " created) VALUES (?, ?, ?, ?, ?, ?) ON CONFLICT (study_id, reviewer_id) DO NOTHING",
               (study.id, reviewer_id(tx, name), drawn.seed, dumps(list(drawn.blind), None),
                dumps(list(drawn.informed), None), drawn.created))
    return rows.sessions(tx, study.id, name)[name]


def _progress(tx: Tx, study: Study, name: str, session: Session | None) -> Progress:
    session = session or rows.sessions(tx, study.id, name).get(name)
    current = {(n, p): a for (_, n, p), a in current_answers(rows.answers(tx, study.id, name)).items()}
    plan = session or draw_session(study, name, "")
    return Progress(study, name, session, current, next_step(study, plan, current))


def _may_answer(study: Study, number: int, phase: Phase, current: dict[tuple[int, Phase], Answer],
                correct: bool) -> None:
    """Refuse an answer the protocol does not allow (see :meth:`Studies.answer`)."""
    trial = study.trial(number)
    earlier = current.get((number, phase))
    if phase == "informed":
        left = sum(1 for t in study.trials if (t.number, "blind") not in current)
        if left:  # checked first: before it, what a number shows stays unsaid
            raise StudyError(f"similarity is the informed phase's rating: give it once all your "
                             f"blind answers are in ({left} of {len(study.trials)} left)")
        if not trial.is_item:
            raise StudyError(f"item {number} of study {study.id} is a control: it has no informed "
                             "phase (no similarity to give)")
    elif earlier is not None and all((t.number, "blind") in current for t in study.trials):
        raise StudyError(f"your blind answers to study {study.id} are final: they are all in, and "
                         "the informed phase that follows shows the intended words")
    if earlier is not None and not correct:
        raise StudyError(f"you have answered item {number} of study {study.id} in the {phase} phase "
                         f"already (answer #{earlier.id}); a correction is an answer marked as one "
                         "(`study answer --correct`; Backspace in the study mode)")
    if earlier is None and correct:
        raise StudyError(f"there is no {phase} answer of yours to item {number} to correct")


def _insert(tx: Tx, study: Study, trial_id: int, number: int, name: str, who: int, phase: Phase,
            values: tuple[str | None, int | None, int | None, int | None], seconds: float | None,
            current: dict[tuple[int, Phase], Answer], uid: str) -> Answer:
    earlier = current.get((number, phase))
    created = utc_now()
    supersedes = None if earlier is None else earlier.id
    new_id = tx.insert(
        "INSERT INTO study_answers (study_id, trial_id, reviewer_id, phase, label, intensity,"
        " confidence, similarity, seconds, created, supersedes, uuid)"
        " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        (study.id, trial_id, who, phase, *values, seconds, created, supersedes, uid))
    return Answer(new_id, study.id, number, name, phase, *values, seconds, created, supersedes, uid)
