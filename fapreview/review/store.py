"""The review store: generation requests, their candidates and samples, experts' verdicts and a
render cache, in one database. The one API that the command line and the Qt app both call, so that
no widget holds SQL and both agree on what "approved" means.

It takes and gives the core's typed objects (a :class:`Result` in; a :class:`CandidateDetail`
holding the core's :class:`Candidate`, or the :class:`Result` itself, out); every method is one
transaction of the engine underneath (:mod:`fapreview.review.engine.sqlite`).
"""

from __future__ import annotations

import os
import sqlite3
from collections.abc import Iterable
from pathlib import Path
from types import MappingProxyType

from ..core.generate import Result
from . import columns, queries, render_cache, verdicts
from .db import default_db_path, utc_now
from .engine.sqlite import Database
from .errors import StoreError, UnknownTargetError
from .policy import STATUSES, Policy, Status, parse_policy
from .records import (CandidateDetail, CandidateRow, CheckReport, RequestRow, Target,
                      TargetStatus, Verdict, VerdictRow)
from .schema import LATEST_VERSION

_TABLES = ("reviewers", "requests", "candidates", "samples", "verdicts", "renders")


class Store:
    """The review database. Open one per window or process; every method is one transaction."""

    def __init__(self, db: Database) -> None:
        self._db = db

    @classmethod
    def open(cls, path: str | os.PathLike[str] | None = None, *, readonly: bool = False,
             patience: float | None = None) -> Store:
        """Open (or, unless ``readonly``, create) the database at ``path`` (default:
        :func:`default_db_path`). Raises a :class:`~fapreview.review.errors.StoreError` with a
        clear message for a foreign, truncated, read-only or newer file, and leaves it untouched.
        ``patience``: seconds a write waits for another process (default :data:`db.PATIENCE`)."""
        extra = {} if patience is None else {"patience": patience}
        return cls(Database.open(default_db_path() if path is None else path, readonly=readonly,
                                 **extra))

    @property
    def path(self) -> Path:
        return self._db.path

    @property
    def db(self) -> Database:
        """The engine's connection, for maintenance (schema version, backup)."""
        return self._db

    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> Store:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- reviewers ------------------------------------------------------------------------------

    def reviewers(self) -> list[str]:
        return self._db.read(lambda c: [r[0] for r in c.execute("SELECT name FROM reviewers ORDER BY name")])

    def ensure_reviewer(self, name: str) -> str:
        """Register a reviewer before their first verdict (the app's reviewer dialog); returns the
        name as stored (trimmed). Recording a verdict registers its reviewer anyway."""
        clean = verdicts.check_name(name)
        self._db.write(lambda c: verdicts.reviewer_id(c, clean), doing="adding a reviewer to")
        return clean

    # -- requests and candidates --------------------------------------------------------------

    def add_result(self, result: Result, reviewer: str) -> int:
        """Store a generation result with all its candidates and samples in one transaction;
        return the new request id. A result the tables cannot hold is refused whole."""
        columns.check_result(result)
        name = verdicts.check_name(reviewer)

        def write(conn: sqlite3.Connection) -> int:
            return columns.insert_result(conn, result, verdicts.reviewer_id(conn, name), utc_now())

        return self._db.write(write, doing="storing a result in")

    def result(self, request_id: int) -> Result:
        """A stored request and its candidates back as the core's ``Result`` (to render or
        re-export), read in one snapshot."""
        def read(conn: sqlite3.Connection) -> tuple[RequestRow, list[CandidateDetail]]:
            request = queries.request(conn, request_id)
            if request is None:
                raise UnknownTargetError(f"there is no request {request_id} in {self.path}")
            ids = [r.id for r in queries.candidate_rows(conn, parse_policy(None), request_id=request_id)]
            return request, queries.details(conn, parse_policy(None), ids)

        request, details = self._db.read(read)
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

        def read(conn: sqlite3.Connection) -> list[CandidateRow]:
            rows = queries.candidate_rows(conn, rule, request_id=request_id)
            if unjudged_by is not None:
                judged = queries.judged_by(conn, unjudged_by)
                rows = [r for r in rows if r.id not in judged]
            return rows

        rows = self._db.read(read)
        return rows if status is None else [r for r in rows if r.status == status]

    def candidate(self, candidate_id: int | str | Target,
                  policy: Policy | str | None = None) -> CandidateDetail:
        """Everything about one candidate (a sample target names its candidate)."""
        target = Target.parse(candidate_id)
        details = self.candidate_details([target.candidate_id], policy)
        if not details:
            raise UnknownTargetError(f"there is no candidate {target.candidate_id} in {self.path}")
        return details[0]

    def candidate_details(self, ids: Iterable[int] | None = None,
                          policy: Policy | str | None = None) -> list[CandidateDetail]:
        """Details of many candidates (all when ``ids`` is None) in one snapshot: the export's and
        the app's list."""
        rule = parse_policy(policy)
        wanted = None if ids is None else sorted(set(ids))
        return self._db.read(lambda conn: queries.details(conn, rule, wanted))

    # -- verdicts -------------------------------------------------------------------------------

    def record_verdict(self, reviewer: str, target: Target | str | int, verdict: Verdict,
                       comment: str | None = None, seconds: float | None = None) -> VerdictRow:
        """Append ``reviewer``'s verdict on a candidate or sample; it supersedes their earlier one.
        Returns the stored row: once this returns, the verdict is on disk."""
        verdicts.check_verdict(verdict, seconds)
        where = Target.parse(target)
        name = verdicts.check_name(reviewer)
        return self._db.write(
            lambda conn: verdicts.record(conn, name, where, verdict, comment or None, seconds,
                                         self.path),
            doing="recording a verdict in")

    def undo(self, reviewer: str) -> VerdictRow | None:
        """Undo ``reviewer``'s latest verdict that is not undone yet, by appending a row that
        restores what it replaced; repeated undos walk back further. None if nothing is left."""
        name = verdicts.check_name(reviewer)
        return self._db.write(lambda conn: verdicts.undo(conn, name), doing="undoing a verdict in")

    def history(self, target: Target | str | int | None = None,
                reviewer: str | None = None) -> list[VerdictRow]:
        """The verdict log, oldest first, optionally of one target (a candidate target includes
        its samples' verdicts) and/or one reviewer."""
        where = None if target is None else Target.parse(target)
        return self._db.read(lambda conn: queries.history(conn, where, reviewer))

    def data_version(self) -> int:
        """A number that changes whenever another connection (another window or process) has
        committed to the database since this one last looked; this store's own writes leave it
        alone. Cheap enough to poll, so a window can notice a colleague's verdicts."""
        return self._db.data_version()

    def statuses(self, reviewer: str | None = None, policy: Policy | str | None = None
                 ) -> dict[Target, TargetStatus]:
        """Every candidate and sample -> (``reviewer``'s current verdict, status under ``policy``),
        in two queries: what a review window needs to colour its whole list."""
        rule = parse_policy(policy)
        return self._db.read(lambda conn: queries.statuses(conn, rule, reviewer))

    def status(self, target: Target | str | int, policy: Policy | str | None = None) -> Status:
        """The review status of a candidate (as in :class:`CandidateRow`) or of a sample."""
        t = Target.parse(target)
        detail = self.candidate(t.candidate_id, policy)
        if not t.is_sample:
            return detail.row.status
        for sample in detail.samples:
            if sample.index == t.sample_index:
                return sample.status
        raise UnknownTargetError(f"candidate {t.candidate_id} has no sample {t.sample_index}")

    # -- render cache ---------------------------------------------------------------------------

    def cache_render(self, sample: Target | str | int, view: str, size: tuple[int, int],
                     head: str, png: bytes) -> None:
        """Keep a rendered PNG of a sample for (view, size, head), replacing an older one. An int
        is a sample's database id (``SampleRow.id``); a target names it as ``12/0``."""
        if not png.startswith(render_cache.PNG_MAGIC):
            raise StoreError("the render cache holds PNG images only")
        self._db.write(
            lambda conn: render_cache.store(conn, render_cache.sample_id(conn, sample, self.path),
                                            view, size, head, png),
            doing="caching a render in")

    def cached_render(self, sample: Target | str | int, view: str, size: tuple[int, int],
                      head: str) -> bytes | None:
        """The cached PNG for (sample, view, size, head), or None."""
        return self._db.read(
            lambda conn: render_cache.load(conn, render_cache.sample_id(conn, sample, self.path),
                                           view, size, head))

    def clear_render_cache(self) -> int:
        """Drop every cached render (e.g. after the head changed); returns how many."""
        return self._db.write(render_cache.clear, doing="clearing the cache of")

    # -- maintenance ----------------------------------------------------------------------------

    def check(self) -> CheckReport:
        """Integrity, foreign keys, the derived tallies against the log, schema version and row
        counts."""
        problems = self._db.integrity_problems() + self._db.read(verdicts.derived_problems,
                                                                 doing="checking")
        counts = self._db.read(lambda conn: {
            t: int(conn.execute(f"SELECT count(*) FROM {t}").fetchone()[0]) for t in _TABLES})
        return CheckReport(self.path, self._db.schema_version, LATEST_VERSION, tuple(problems),
                           MappingProxyType(counts))

    def backup(self, out: str | os.PathLike[str]) -> Path:
        """An online copy of the database at ``out`` (see :meth:`Database.backup`)."""
        return self._db.backup(out)
