"""The review store: generation requests, their candidates and samples, experts' verdicts and a
render cache, in one database. The one API that the command line and the Qt app both call, so that
no widget holds SQL and both agree on what "approved" means.

It takes and gives the core's typed objects (a :class:`Result` in; a :class:`CandidateDetail`
holding the core's :class:`Candidate`, or the :class:`Result` itself, out); every method is one
transaction of the engine underneath: an SQLite file (:mod:`fapreview.review.engine.sqlite`) or a
PostgreSQL server (:mod:`fapreview.review.engine.postgresql`), chosen by the target it opens, with
the same behaviour on both.
"""

from __future__ import annotations

import copy as copying
import os
import uuid as uuids
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any, TypeVar

from ..core.correction import Correction
from ..core.errors import UnknownTargetError
from ..core.generate import Result
from ..core.profile import Profile
from ..core.review_terms import (STATUSES, Status, Target, TargetLike, TargetStatus, Verdict,
                                 check_id)
from ..core.revision import draw_options
from ..core.ruleset import RuleSet
from ..core.sampling import DEFAULT_SIGMA_DIVISOR
from . import (changes, checking, columns, consistency, lead_views, memory, profile_revisions,
               queries, render_cache, revisions, rule_sets, same_request, sight, verdicts)
from .changes import ChangeMark, StatusChanges
from .db import default_target, utc_now
from .engine import open_database
from .engine.base import Engine, Rights, Tx
from .errors import StoreError
from .policies import parse_policy
from .policy import Policy
from .records import (CandidateDetail, CandidateRow, CheckReport, LeadViewRow, LineageRow,
                      ProfileRevisionRow, RequestRow, VerdictRow)
from .rule_sets import RuleSetRow
from .study.api import Studies
from .study.rows import COPIED_COLUMNS as STUDY_COLUMNS

#: The tables of the record, in the order their rows may be copied (each refers only to earlier
#: ones, but for the revision that made a candidate, which is checked at commit).
TABLES = ("reviewers", "requests", "candidates", "samples", "verdicts", "renders", "revisions",
          "profile_revisions", "lead_views", *STUDY_COLUMNS, "rule_sets")

T = TypeVar("T")


class Store:
    """The review database. Open one per window or process; every method is one transaction,
    which reads what :attr:`viewer` may see (:mod:`.sight`)."""

    def __init__(self, db: Engine, viewer: str | None = None) -> None:
        self._db = db
        self._names: dict[str, str] = {}  # a reviewer's name as given -> as stored
        self._viewer = viewer

    @classmethod
    def open(cls, target: str | os.PathLike[str] | None = None, *, readonly: bool = False,
             patience: float | None = None) -> Store:
        """Open the review at ``target``: a path (an SQLite file, created unless ``readonly``) or
        a ``postgresql://USER@HOST:PORT/DATABASE`` URL (a server that ``fapreview db init-server``
        prepared); default :func:`~fapreview.review.db.default_target` (``$FAPREVIEW_DB``, else
        ``db/fapreview.sqlite3``). Raises a :class:`~fapreview.review.errors.StoreError` with a
        one-line message for a foreign, truncated, read-only or newer file, an unreachable server,
        a URL holding a password, ..., and leaves the file or database untouched.
        ``patience``: seconds a write waits for another process (default :data:`db.PATIENCE`).
        Opened by a reviewer's role on a server, the store reads as that reviewer (the server
        would show them no more): :attr:`viewer` is their name."""
        extra = {} if patience is None else {"patience": patience}
        store = cls(open_database(default_target() if target is None else target,
                                  readonly=readonly, **extra))
        try:
            rights = store.rights
            if not rights.reads_all and rights.role is not None:
                store._viewer = store.reviewer_name(rights.role)
        except BaseException:
            store.close()
            raise
        return store

    @property
    def location(self) -> str:
        """Where the review is, to show: the SQLite file's path, or the server's URL (which never
        holds a password)."""
        return self._db.location

    @property
    def engine(self) -> str:
        """``"sqlite"`` or ``"postgresql"``."""
        return self._db.engine

    @property
    def path(self) -> Path | None:
        """The SQLite file (None on a server: see :attr:`location`)."""
        return self._db.path

    @property
    def role(self) -> str | None:
        """The server role this store connects as, whose name is the only one its verdicts may be
        recorded under unless it owns the database (None for an SQLite file)."""
        return self._db.role

    @property
    def rights(self) -> Rights:
        """What the server's rules let this connection do (a file: everything)."""
        return self._db.rights

    @property
    def viewer(self) -> str | None:
        """The reviewer whose sight every read of this store has (None: everything)."""
        return self._viewer

    def _read(self, fn: Callable[[Tx], T], doing: str = "reading") -> T:
        return sight.read(self._db, self._viewer, fn, doing)

    def _write(self, fn: Callable[[Tx], T], doing: str = "writing to") -> T:
        return sight.write(self._db, self._viewer, fn, doing)

    # -- readers: what one reviewer may see, and the lead's view --------------------------------

    def as_reviewer(self, name: str) -> Store:
        """This review as the reviewer ``name`` may see it (:mod:`.sight`: no peeking): others'
        verdicts, comments and tallies only on what ``name`` has judged, a study's intended words
        once they have answered it blind, the others' answers once they have finished it. The
        same connection as this store's (close one of them). On a server a reviewer's role reads
        as itself only; a lead may look as any reviewer would."""
        clean = self.reviewer_name(name)
        sight.check_reader(self.rights, self._viewer, clean)
        return self._seen_by(clean)

    def as_lead(self, name: str) -> Store:
        """Everything, as the lead sees it: every verdict, status and answer, also of what
        ``name`` has not judged; recorded first (:meth:`record_lead_view`), and refused on a
        server unless ``name`` is the connection's role and a lead. The same connection as this
        store's."""
        self.record_lead_view(name, True)
        return self._seen_by(None)

    def _seen_by(self, viewer: str | None) -> Store:
        view = copying.copy(self)
        view._viewer = viewer
        return view

    def record_lead_view(self, name: str, shown: bool, *,
                         uuid: str | uuids.UUID | None = None) -> LeadViewRow:
        """Record that the lead ``name`` turned the lead view on (``shown``) or off again: who and
        when, append-only (``uuid`` as for :meth:`record_verdict`). A server takes it from a
        lead's role, under its own name, only."""
        clean = self.reviewer_name(name)
        lead_views.check_rights(self.rights)
        uid = verdicts.check_uuid(uuid)
        return self._write(lambda tx: lead_views.add(tx, self.rights, clean, shown, uid,
                                                     utc_now()), doing="recording the lead view in")

    def lead_refusal(self, name: str) -> str | None:
        """Why ``name`` may not have the lead view, in one line (None: they lead this review: on a
        server a lead's role, on a file the reviewer who stored its first request)."""
        clean = self.reviewer_name(name)
        return self._read(lambda tx: lead_views.refusal(tx, self.rights, clean))

    def lead_views(self) -> list[LeadViewRow]:
        """Every time a lead turned the lead view on or off, oldest first."""
        return self._read(lead_views.rows)

    def revealed(self) -> frozenset[Target] | None:
        """The targets whose status and others' verdicts :attr:`viewer` may see (None: all)."""
        return self._read(lambda tx: None if tx.sight is None else tx.sight.targets)

    @property
    def db(self) -> Engine:
        """The engine's connection, for maintenance (schema version, backup)."""
        return self._db

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"<fapreview Store {self.engine} {self.location}>"

    @property
    def studies(self) -> Studies:
        """The recognition studies of this review (:class:`~fapreview.review.study.api.Studies`),
        as :attr:`viewer` may see them."""
        return Studies(self._db, self.reviewer_name, self._viewer)

    # -- reviewers ------------------------------------------------------------------------------

    def reviewers(self) -> list[str]:
        # sorted here, by code point, as SQLite's binary collation does, whatever the server's locale
        return sorted(self._read(lambda tx: [r[0] for r in tx.rows("SELECT name FROM reviewers")]))

    def ensure_reviewer(self, name: str) -> str:
        """Register a reviewer before their first verdict (the app's reviewer dialog); returns the
        name as stored (trimmed; a stored reviewer's spelling when it differs only by case).
        Recording a verdict registers its reviewer anyway."""
        clean = self.reviewer_name(name)
        self._write(lambda c: verdicts.reviewer_id(c, clean), doing="adding a reviewer to")
        return clean

    def reviewer_name(self, name: str) -> str:
        """``name`` as the store records it: trimmed, and compared without case, so that "alice"
        is the stored reviewer "Alice" (callers say so when the two differ); a new name as
        given. Every method that takes a reviewer's name goes through this."""
        clean = verdicts.check_name(name)
        known = self._names.get(clean)
        if known is None:
            known = self._read(lambda tx: verdicts.stored_name(tx, clean))
            if known is None:
                return clean  # a new reviewer: registered by its first write
            self._names[clean] = known
        return known

    # -- requests and candidates --------------------------------------------------------------

    def add_result(self, result: Result, reviewer: str) -> int:
        """Store a generation result with all its candidates and samples in one transaction;
        return the new request id. A result the tables cannot hold is refused whole."""
        return self._add(result, reviewer, once=False, remember=False)

    def add_result_once(self, result: Result, reviewer: str, *, remember: bool = False) -> int:
        """:meth:`add_result`, unless an identical request is stored already (same word or point,
        pair, options and rule set, lexicon and library: the same candidates and seeds): then
        :class:`~fapreview.review.errors.DuplicateRequestError` names it, and nothing is stored.
        ``remember``: the corrected profiles the panel approved for the same word, or a point
        near it, become candidates of the request too (:mod:`fapreview.core.memory`). The check
        and the insert are one transaction."""
        return self._add(result, reviewer, once=True, remember=remember)

    def _add(self, result: Result, reviewer: str, once: bool, remember: bool) -> int:
        columns.check_result(result)
        name = self.reviewer_name(reviewer)
        made_with = result.request.options.rules

        def write(tx: Tx) -> int:
            if once:
                same_request.refuse_duplicate(tx, result)
            if made_with is not None:  # the review keeps every set it generated with
                rule_sets.add(tx, made_with, name, utc_now())
            stored = memory.with_remembered(tx, result, parse_policy(None)) if remember else result
            return columns.insert_result(tx, stored, verdicts.reviewer_id(tx, name), utc_now())

        return self._write(write, doing="storing a result in")

    # -- rule sets (fapreview.review.rule_sets) -------------------------------------------------

    def add_rule_set(self, rule_set: RuleSet, reviewer: str) -> RuleSetRow:
        """Keep ``rule_set`` in the review (on a server: the lead), or give back the row that
        holds it already (the same name and digest)."""
        name = self.reviewer_name(reviewer)
        return self._write(lambda tx: rule_sets.add(tx, rule_set, name, utc_now()),
                           doing="storing a rule set in")

    def rule_sets(self) -> list[RuleSetRow]:
        """The rule sets the review keeps, oldest first."""
        return self._read(rule_sets.rows)

    def rule_set(self, name: str) -> RuleSetRow:
        """The latest set kept under ``name`` (or whose digest starts with it)."""
        return self._read(lambda tx: rule_sets.named(tx, name))

    def result(self, request_id: int) -> Result:
        """A stored request and its candidates back as the core's ``Result`` (to render or
        re-export), read in one snapshot."""
        check_id(request_id, "request")

        def read(tx: Tx) -> tuple[RequestRow, list[CandidateDetail]]:
            request = queries.request(tx, request_id)
            if request is None:
                raise UnknownTargetError(f"there is no request {request_id} in {self.location}")
            ids = [r[0] for r in tx.rows(
                "SELECT id FROM candidates WHERE request_id = ? ORDER BY id", (request_id,))]
            return request, queries.details(tx, parse_policy(None), ids)

        request, details = self._read(read)
        return Result(request.request, tuple(d.candidate for d in details), request.context,
                      request.lexicon_digest or "", request.library_digest or "")


    def candidates(self, status: Status | None = None, request_id: int | None = None,
                   policy: Policy | str | None = None, *, unjudged_by: str | None = None
                   ) -> list[CandidateRow]:
        """Candidates in id order with their review status under ``policy`` (default majority);
        ``status`` keeps only those with that status, ``unjudged_by`` only those on which that
        reviewer has no current verdict (neither on the candidate nor on a sample): their queue."""
        if status is not None and status not in STATUSES:
            raise StoreError(f"unknown status {status!r}; use one of {', '.join(STATUSES)}")
        rule = parse_policy(policy)
        if request_id is not None:
            check_id(request_id, "request")
        unjudged_by = None if unjudged_by is None else self.reviewer_name(unjudged_by)

        def read(tx: Tx) -> list[CandidateRow]:
            rows = queries.candidate_rows(tx, rule, request_id=request_id)
            if unjudged_by is not None:
                judged = queries.judged_by(tx, unjudged_by)
                rows = [r for r in rows if r.id not in judged]
            return rows

        rows = self._read(read)
        return rows if status is None else [r for r in rows if r.status == status]

    def candidate(self, candidate_id: int | str | Target,
                  policy: Policy | str | None = None) -> CandidateDetail:
        """Everything about one candidate (a sample target names its candidate, and must be one
        of its samples)."""
        target = Target.parse(candidate_id)
        details = self.candidate_details([target.candidate_id], policy)
        if not details:
            raise UnknownTargetError(f"there is no candidate {target.candidate_id} in {self.location}")
        detail = details[0]
        if target.is_sample and all(s.index != target.sample_index for s in detail.samples):
            raise verdicts.no_sample(target, len(detail.samples))
        return detail

    def candidate_details(self, ids: Iterable[int] | None = None,
                          policy: Policy | str | None = None, *,
                          unreadable: list[str] | None = None) -> list[CandidateDetail]:
        """Details of many candidates (all when ``ids`` is None) in one snapshot: the export's and
        the app's. A row that cannot be read raises its one-line :class:`StoreError`; given a
        list ``unreadable``, such candidates are left out instead and why is appended to it
        (the export skips them with a warning and writes the rest)."""
        rule = parse_policy(policy)
        wanted = None if ids is None else sorted({check_id(i) for i in ids})
        return self._read(lambda tx: queries.details(tx, rule, wanted, unreadable))

    # -- verdicts -------------------------------------------------------------------------------

    def record_verdict(self, reviewer: str, target: TargetLike, verdict: Verdict,
                       comment: str | None = None, seconds: float | None = None, *,
                       uuid: str | uuids.UUID | None = None) -> VerdictRow:
        """Append ``reviewer``'s verdict on a candidate or sample; it supersedes their earlier one.
        Returns the stored row: once this returns, the verdict is committed.

        ``uuid`` is the verdict's own id, made by the caller (``uuid.uuid4()``) once per verdict;
        when a call fails with :class:`~fapreview.review.errors.StoreUnavailableError`, calling
        again with the same ``uuid`` stores the verdict once, or returns the row the first call
        did store. None: the store makes one (fine when nobody will retry)."""
        verdicts.check_verdict(verdict, seconds, comment)
        where = Target.parse(target)
        name = self.reviewer_name(reviewer)
        args = verdicts.record_args(name, where, verdict, comment or None, seconds,
                                    verdicts.check_uuid(uuid))
        doing = "recording a verdict in"
        row = self._db.write_one(verdicts.RECORD_SQL, args, doing)  # the usual case, at once
        if row is not None:
            return verdicts.recorded(args, row)
        return self._write(lambda tx: verdicts.record(tx, args), doing)

    def undo(self, reviewer: str, *, uuid: str | uuids.UUID | None = None) -> VerdictRow | None:
        """Undo ``reviewer``'s latest verdict that is not undone yet, by appending a row that
        restores what it replaced; repeated undos walk back further. None if nothing is left.
        ``uuid`` as for :meth:`record_verdict`: an undo sent again with it undoes once."""
        name = self.reviewer_name(reviewer)
        uid = verdicts.check_uuid(uuid)
        return self._write(lambda tx: verdicts.undo(tx, name, uid), doing="undoing a verdict in")

    def next_undo(self, reviewer: str) -> VerdictRow | None:
        """The verdict :meth:`undo` would undo now (None: nothing is left), so that a window can
        say which before it does."""
        name = self.reviewer_name(reviewer)
        return self._read(lambda tx: verdicts.next_undo(tx, name))

    def history(self, target: TargetLike | None = None,
                reviewer: str | None = None) -> list[VerdictRow]:
        """The verdict log, oldest first, optionally of one target (a candidate target includes
        its samples' verdicts) and/or one reviewer. A target the store does not hold is refused
        as :meth:`record_verdict` refuses it."""
        where = None if target is None else Target.parse(target)
        name = None if reviewer is None else self.reviewer_name(reviewer)

        def read(tx: Tx) -> list[VerdictRow]:
            if where is not None:
                verdicts.resolve(tx, where)
            return queries.history(tx, where, name)

        return self._read(read)

    def data_version(self) -> int:
        """A number that changes whenever another connection (another window, process or machine)
        has committed since this one last looked; this store's own writes leave it alone. Never
        blocks: cheap enough to poll from a GUI timer. SQLite: the file's ``data_version``;
        PostgreSQL: the notifications heard (the server announces every new verdict and
        candidate), which arrive within milliseconds of the other's commit."""
        return self._db.data_version()

    def wait_for_change(self, timeout: float, since: int | None = None) -> bool:
        """Block up to ``timeout`` seconds until :meth:`data_version` differs from ``since``
        (default: its value now); True if it did. For a worker thread, not the GUI's."""
        return self._db.wait_for_change(timeout, self.data_version() if since is None else since)

    def statuses_since(self, mark: ChangeMark | None, reviewer: str | None = None,
                       policy: Policy | str | None = None) -> StatusChanges:
        """What changed since ``mark`` (the ``mark`` of the previous answer; None: everything),
        in one snapshot: the candidates added or judged since, with their rows and the status of
        each of their targets for ``reviewer``, the sample seeds of those added, and the mark
        to pass next time. A window refreshes only what one verdict touched
        (:mod:`~fapreview.review.changes`)."""
        rule = parse_policy(policy)
        name = None if reviewer is None else self.reviewer_name(reviewer)
        return self._read(lambda tx: changes.since(tx, mark, rule, name))

    def statuses(self, reviewer: str | None = None, policy: Policy | str | None = None
                 ) -> dict[Target, TargetStatus]:
        """Every candidate and sample -> (``reviewer``'s current verdict, status under ``policy``),
        in two queries: what a review window needs to colour its whole list."""
        rule = parse_policy(policy)
        name = None if reviewer is None else self.reviewer_name(reviewer)
        return self._read(lambda tx: queries.statuses(tx, rule, name))

    def status(self, target: TargetLike, policy: Policy | str | None = None) -> Status:
        """The review status of a candidate (as in :class:`CandidateRow`) or of a sample."""
        t = Target.parse(target)
        rule = parse_policy(policy)
        return self._read(lambda tx: queries.target_status(tx, rule, t, verdicts.resolve(tx, t)))

    # -- revisions (fapreview.review.revisions, profile_revisions) ----------------------------

    def add_revision(self, reviewer: str, target: TargetLike, correction: Correction, *,
                     samples: int = 4, seed: int | None = None,
                     sigma_divisor: float = DEFAULT_SIGMA_DIVISOR,
                     uuid: str | uuids.UUID | None = None) -> CandidateRow:
        """Store ``reviewer``'s correction of a candidate, or of the sample on screen (``12/1``,
        whose values the correction may edit), as a revision: a new candidate linked to its
        parent, with ``samples`` fresh Gaussian samples of the corrected ranges (from ``seed``,
        drawn when None, and recorded) after the edited sample when values were edited. All in one
        transaction; the parent stays as it was. The new candidate's row. ``uuid`` as for
        :meth:`record_verdict`: sent again with it, the revision is stored once."""
        name = self.reviewer_name(reviewer)
        where = Target.parse(target)
        draw = draw_options(samples, seed, sigma_divisor)
        uid = revisions.revision_uuid(uuid)
        return self._write(lambda tx: revisions.add(tx, name, where, correction, draw, uid,
                                                       utc_now()), doing="storing a revision in")

    def lineage(self, candidate_id: int | str | Target) -> list[LineageRow]:
        """Where a candidate comes from, root first: the rules' candidate, then each revision."""
        cid = Target.parse(candidate_id).candidate_id
        return self.lineages([cid])[cid]

    def lineages(self, ids: Iterable[int]) -> dict[int, list[LineageRow]]:
        """The lineage of each candidate of ``ids``, in one snapshot (the export's chains)."""
        wanted = sorted({int(i) for i in ids})
        return self._read(lambda tx: revisions.lineages(tx, wanted))

    def correct_archetype(self, reviewer: str, profile: Profile, correction: Correction, *,
                          uuid: str | uuids.UUID | None = None) -> ProfileRevisionRow:
        """Store ``reviewer``'s correction of a profile of the archetype library as a corrected
        profile (``sadness-0.r3``: "corrected by NAME from sadness-0: reason"); its row."""
        name = self.reviewer_name(reviewer)
        uid = revisions.revision_uuid(uuid)
        return self._write(lambda tx: profile_revisions.add(tx, name, profile, correction, uid,
                                                               utc_now()),
                              doing="storing a corrected profile in")

    def corrected_profiles(self) -> list[ProfileRevisionRow]:
        """Every corrected library profile, oldest first."""
        return self._read(profile_revisions.rows)

    # -- render cache ---------------------------------------------------------------------------

    def cache_render(self, sample: TargetLike, view: str, size: tuple[int, int],
                     head: str, png: bytes, options: Mapping[str, Any] | None = None) -> None:
        """Keep a rendered PNG of a sample for (view, size, head, options), replacing an older
        one. An int is a sample's database id (``SampleRow.id``); a target names it as ``12/1``
        (its first). On a server a reviewer's render is kept for them alone, a lead's for all."""
        render_cache.check_png(png)  # before the transaction: a refusal takes no lock
        key = render_cache.RenderKey(view, size, head, options or {})
        owner = render_cache.owner(self.rights)
        self._write(lambda tx: render_cache.store(tx, render_cache.sample_id(tx, sample), key,
                                                  owner, png), doing="caching a render in")

    def cached_render(self, sample: TargetLike, view: str, size: tuple[int, int],
                      head: str, options: Mapping[str, Any] | None = None) -> bytes | None:
        """The cached PNG for (sample, view, size, head, options), or None: only one made of the
        sample's values as stored now (its digest is checked), by this reader or a lead."""
        key = render_cache.RenderKey(view, size, head, options or {})
        owner = render_cache.owner(self.rights)
        return self._read(lambda tx: render_cache.load(tx, render_cache.sample_id(tx, sample), key,
                                                       owner))

    def clear_render_cache(self) -> int:
        """Drop every cached render this connection may (a reviewer on a server: their own);
        returns how many."""
        return self._write(render_cache.clear, doing="clearing the cache of")

    # -- maintenance ----------------------------------------------------------------------------

    def check(self) -> CheckReport:
        """Integrity (SQLite: the file; a server: the append-only triggers and row-level security),
        foreign keys, the derived tallies against the log, schema version and row counts."""
        return checking.report(self._db, TABLES, (("the revisions", revisions.problems),
                                                  *consistency.CHECKS))
