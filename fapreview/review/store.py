"""The review store: generation requests, their candidates and samples, experts' verdicts and a
render cache, in one SQLite file. The one API that the command line and the Qt app both call, so
that no widget holds SQL and both agree on what "approved" means.

Verdicts are append-only (see ``migrations/0001_initial.sql``): recording or undoing adds a row,
and a reviewer's current verdict on a target is the latest row of that reviewer on it.
"""

from __future__ import annotations

import json
import os
import re
import sqlite3
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any, Literal, NamedTuple, get_args

from ..core.errors import FapreviewError
from ..core.profile import Profile
from .db import default_db_path, utc_now
from .engine.sqlite import Database
from .errors import StoreError, UnknownTargetError
from .policy import (
    STATUSES,
    Policy,
    Status,
    Tally,
    effective_sample_status,
    parse_policy,
    profile_status,
)
from .schema import LATEST_VERSION

Verdict = Literal["approve", "reject", "skip"]
VERDICTS: tuple[Verdict, ...] = get_args(Verdict)
Action = Literal["verdict", "undo"]

_NAME = re.compile(r"^[^\x00-\x1f\x7f]{1,64}$")


def canonical_json(obj: Any) -> str:
    """Sorted keys, no spaces: one text per value, so stored JSON compares and exports exactly."""
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


# ---------------------------------------------------------------------------------- records


class Target(NamedTuple):
    """What a verdict judges: candidate ``12`` as a whole, or its sample ``12/1``. A named tuple,
    so ``(12, 1)`` names the same target and a window can key its list by either."""

    candidate_id: int
    sample_index: int | None = None

    @classmethod
    def parse(cls, text: str | int | tuple[int, int | None]) -> Target:
        """``"12"`` or ``12`` (a candidate), ``"12/1"`` or ``(12, 1)`` (its sample of index 1)."""
        if isinstance(text, Target):
            return text
        if isinstance(text, tuple) and len(text) == 2:  # (candidate id, sample index or None)
            return cls(int(text[0]), None if text[1] is None else int(text[1]))
        if isinstance(text, int) and not isinstance(text, bool):
            return cls(text)
        match = re.fullmatch(r"\s*c?(\d+)\s*(?:[/:]\s*s?(\d+)\s*)?", str(text))
        if not match:
            raise UnknownTargetError(
                f"{text!r} is not a candidate or sample id: write 12 for candidate 12, "
                "12/0 for its first sample"
            )
        return cls(int(match[1]), None if match[2] is None else int(match[2]))

    @property
    def is_sample(self) -> bool:
        return self.sample_index is not None

    def __str__(self) -> str:
        return str(self.candidate_id) if self.sample_index is None else f"{self.candidate_id}/{self.sample_index}"


@dataclass(frozen=True)
class RequestRow:
    """One stored generation request, with the digests that say which lexicon and library made it."""

    id: int
    created: str
    created_by: str
    term: str | None
    activation: float | None
    evaluation: float | None
    pair: tuple[str, str] | None
    options: Mapping[str, Any]
    lexicon_sha256: str | None
    library_sha256: str | None
    request: Mapping[str, Any]
    context: Mapping[str, Any]

    @property
    def label(self) -> str:
        return request_label(self.term, self.activation, self.evaluation, self.id)


def request_label(term: str | None, a: float | None, e: float | None, request_id: int) -> str:
    """How lists name a request: its term, or its point (a, e) when it gave no term."""
    if term:
        return term
    if a is not None and e is not None:
        return f"({a:g}, {e:g})"
    return f"request {request_id}"


class CandidateRow(NamedTuple):
    """A candidate as a list shows it: who it is and where its review stands under a policy.

    ``own_status`` is the policy over verdicts on the candidate itself; ``status`` also counts its
    samples (an undecided candidate with an approved sample is approved, see
    :func:`~fapreview.review.policy.profile_status`), and is what export and ``--status`` use.
    A named tuple, not a dataclass: a list of 10,000 is built in a few milliseconds.
    """

    id: int
    request_id: int
    key: str
    label: str
    pair: tuple[str, ...]
    profiles: tuple[int, ...]
    n_samples: int
    tally: Tally
    own_status: Status
    approved_samples: int
    status: Status

    @property
    def target(self) -> Target:
        return Target(self.id)


class TargetStatus(NamedTuple):
    """One reviewer's current verdict on a target (None: none yet) and the target's status."""

    mine: Verdict | None
    status: Status


@dataclass(frozen=True)
class SampleRow:
    """A sample of a candidate; ``status`` is its own decision if any, else the candidate's."""

    id: int
    candidate_id: int
    index: int
    seed: int
    values: Mapping[int, int]
    tally: Tally
    own_status: Status
    status: Status

    @property
    def target(self) -> Target:
        return Target(self.candidate_id, self.index)


@dataclass(frozen=True)
class VerdictRow:
    """One row of the append-only verdict log; ``verdict`` is the reviewer's verdict on the target
    after this act (None after undoing a first verdict)."""

    id: int
    reviewer: str
    target: Target
    action: Action
    verdict: Verdict | None
    comment: str | None
    seconds: float | None
    created: str
    supersedes: int | None
    undoes: int | None


@dataclass(frozen=True)
class CandidateDetail:
    """Everything about one candidate: ranges, trace, samples, and the whole verdict history."""

    row: CandidateRow
    request: RequestRow
    name: str | None
    faps: Mapping[int, tuple[int, int]]
    trace: Mapping[str, Any]
    provenance: Mapping[str, Any]
    samples: tuple[SampleRow, ...]
    history: tuple[VerdictRow, ...]

    def to_dict(self) -> dict[str, Any]:
        """The candidate in :mod:`fapreview.core.jsonio`'s shape (``candidate_from_dict`` reads it)."""
        return {
            "id": self.row.key,
            "name": self.name,
            "pair": list(self.row.pair),
            "profiles": list(self.row.profiles),
            "faps": {str(k): [lo, hi] for k, (lo, hi) in self.faps.items()},
            "provenance": dict(self.provenance),
            "trace": dict(self.trace),
            "samples": [{"seed": s.seed, "values": {str(k): v for k, v in s.values.items()}}
                        for s in self.samples],
        }

    @property
    def current(self) -> tuple[VerdictRow, ...]:
        """Each reviewer's latest verdict on the candidate and on each sample (not undone to none)."""
        latest: dict[tuple[str, Target], VerdictRow] = {}
        for row in self.history:
            latest[(row.reviewer, row.target)] = row
        return tuple(sorted((r for r in latest.values() if r.verdict), key=lambda r: r.id))


@dataclass(frozen=True)
class CheckReport:
    """What ``fapreview db check`` prints."""

    path: Path
    schema_version: int
    latest_version: int
    problems: tuple[str, ...]
    counts: Mapping[str, int] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return not self.problems and self.schema_version == self.latest_version


# ------------------------------------------------------------------------------------- store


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
    def readonly(self) -> bool:
        return self._db.readonly

    @property
    def db(self) -> Database:
        """The underlying connection wrapper (for maintenance commands and tests)."""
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
        clean = _check_name(name)
        self._db.write(lambda c: _reviewer_id(c, clean), doing="adding a reviewer to")
        return clean

    # -- requests and candidates --------------------------------------------------------------

    def add_result(self, result: Any, reviewer: str, *, lexicon_digest: str | None = None,
                   library_digest: str | None = None) -> int:
        """Store a generation result (a core ``Result`` or its ``result_to_dict`` form) with all its
        candidates and samples in one transaction; return the new request id."""
        data = _result_dict(result)
        request = data.get("request")
        candidates = data.get("candidates")
        if not isinstance(request, Mapping) or not isinstance(candidates, list):
            raise StoreError("the result to store needs a 'request' object and a 'candidates' list")
        fields = _request_fields(request)
        lexicon_digest = lexicon_digest or _digest(data, "lexicon") or _digest(request, "lexicon")
        library_digest = library_digest or _digest(data, "library") or _digest(request, "library")
        context = data.get("context") or {}
        if fields["activation"] is None and isinstance(context, Mapping):
            # a word's point comes from the lexicon: record the point actually used
            for axis in ("activation", "evaluation"):
                value = context.get(axis)
                fields[axis] = float(value) if isinstance(value, (int, float)) else None
        rows = [_candidate_fields(c, i) for i, c in enumerate(candidates)]
        name = _check_name(reviewer)

        def write(conn: sqlite3.Connection) -> int:
            reviewer_id = _reviewer_id(conn, name)
            cur = conn.execute(
                "INSERT INTO requests (created, created_by, term, activation, evaluation, pair_a1,"
                " pair_a2, options, lexicon_sha256, library_sha256, request, context)"
                " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                (utc_now(), reviewer_id, fields["term"], fields["activation"], fields["evaluation"],
                 fields["pair_a1"], fields["pair_a2"], canonical_json(fields["options"]),
                 lexicon_digest, library_digest, canonical_json(request), canonical_json(context)),
            )
            request_id = int(cur.lastrowid or 0)
            for cand in rows:
                cur = conn.execute(
                    "INSERT INTO candidates (request_id, key, name, pair_a1, pair_a2, k, l, faps,"
                    " trace, provenance, n_samples) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                    (request_id, cand["key"], cand["name"], *cand["pair"], *cand["profiles"],
                     canonical_json(cand["faps"]), canonical_json(cand["trace"]),
                     canonical_json(cand["provenance"]), len(cand["samples"])),
                )
                candidate_id = cur.lastrowid
                conn.executemany(
                    "INSERT INTO samples (candidate_id, idx, seed, fap_values) VALUES (?, ?, ?, ?)",
                    [(candidate_id, i, seed, canonical_json(values))
                     for i, (seed, values) in enumerate(cand["samples"])],
                )
            return request_id

        return self._db.write(write, doing="storing a result in")

    def result(self, request_id: int) -> Any:
        """A stored request and its candidates back as a core ``Result`` (to render or re-export)."""
        from ..core.jsonio import result_from_dict

        request = self.request(request_id)
        details = self.candidate_details([r.id for r in self.candidates(request_id=request_id)])
        return result_from_dict({
            "request": dict(request.request), "context": dict(request.context),
            "lexicon_digest": request.lexicon_sha256 or "", "library_digest": request.library_sha256 or "",
            "candidates": [d.to_dict() for d in details],
        }, f"{self.path}: request {request_id}")

    def requests(self) -> list[RequestRow]:
        return self._db.read(lambda c: [_request_row(r) for r in c.execute(_REQUEST_SQL + " ORDER BY q.id")])

    def request(self, request_id: int) -> RequestRow:
        def read(conn: sqlite3.Connection) -> RequestRow:
            row = conn.execute(_REQUEST_SQL + " WHERE q.id = ?", (request_id,)).fetchone()
            if row is None:
                raise UnknownTargetError(f"there is no request {request_id} in {self.path}")
            return _request_row(row)

        return self._db.read(read)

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
            rows = _candidate_rows(conn, rule, request_id=request_id)
            if unjudged_by is not None:
                judged = _judged_by(conn, unjudged_by)
                rows = [r for r in rows if r.id not in judged]
            return rows

        rows = self._db.read(read)
        return rows if status is None else [r for r in rows if r.status == status]

    def candidate(self, candidate_id: int | str | Target, policy: Policy | str | None = None) -> CandidateDetail:
        """Everything about one candidate (a sample target names its candidate)."""
        target = Target.parse(candidate_id)
        details = self.candidate_details([target.candidate_id], policy)
        if not details:
            raise UnknownTargetError(f"there is no candidate {target.candidate_id} in {self.path}")
        return details[0]

    def candidate_details(self, ids: Iterable[int] | None = None,
                          policy: Policy | str | None = None) -> list[CandidateDetail]:
        """Details of many candidates (all when ``ids`` is None) in one snapshot, for export."""
        rule = parse_policy(policy)
        wanted = None if ids is None else sorted(set(ids))
        return self._db.read(lambda conn: _details(conn, rule, wanted))

    # -- verdicts -------------------------------------------------------------------------------

    def record_verdict(self, reviewer: str, target: Target | str | int, verdict: Verdict,
                       comment: str | None = None, seconds: float | None = None) -> VerdictRow:
        """Append ``reviewer``'s verdict on a candidate or sample; it supersedes their earlier one.
        Returns the stored row: once this returns, the verdict is on disk."""
        if verdict not in VERDICTS:
            raise StoreError(f"unknown verdict {verdict!r}; use approve, reject or skip")
        if seconds is not None and not (seconds >= 0):
            raise StoreError(f"time spent must be 0 seconds or more, not {seconds}")
        where = Target.parse(target)
        name = _check_name(reviewer)
        comment = comment if comment else None

        def write(conn: sqlite3.Connection) -> VerdictRow:
            reviewer_id = _reviewer_id(conn, name)
            sample_id = _resolve(conn, where, self.path)
            previous = _latest(conn, reviewer_id, where.candidate_id, sample_id)
            created = utc_now()
            cur = conn.execute(
                "INSERT INTO verdicts (reviewer_id, candidate_id, sample_id, action, verdict, comment,"
                " seconds, created, supersedes) VALUES (?, ?, ?, 'verdict', ?, ?, ?, ?, ?)",
                (reviewer_id, where.candidate_id, sample_id, verdict, comment, seconds, created,
                 previous[0] if previous else None),
            )
            return VerdictRow(int(cur.lastrowid or 0), name, where, "verdict", verdict, comment,
                              seconds, created, previous[0] if previous else None, None)

        return self._db.write(write, doing="recording a verdict in")

    def undo(self, reviewer: str) -> VerdictRow | None:
        """Undo ``reviewer``'s latest verdict that is not undone yet, by appending a row that
        restores what it replaced; repeated undos walk back further. None if nothing is left."""
        name = _check_name(reviewer)

        def write(conn: sqlite3.Connection) -> VerdictRow | None:
            row = conn.execute("SELECT id FROM reviewers WHERE name = ?", (name,)).fetchone()
            if row is None:
                return None
            reviewer_id = row[0]
            last = conn.execute(
                "SELECT v.id, v.candidate_id, v.sample_id FROM verdicts v"
                " WHERE v.reviewer_id = ? AND v.action = 'verdict'"
                " AND NOT EXISTS (SELECT 1 FROM verdicts u WHERE u.undoes = v.id)"
                " ORDER BY v.id DESC LIMIT 1",
                (reviewer_id,),
            ).fetchone()
            if last is None:
                return None
            undone_id, candidate_id, sample_id = last
            before = conn.execute(
                "SELECT verdict FROM verdicts WHERE reviewer_id = ? AND candidate_id = ?"
                " AND sample_id IS ? AND id < ? ORDER BY id DESC LIMIT 1",
                (reviewer_id, candidate_id, sample_id, undone_id),
            ).fetchone()
            restored = before[0] if before else None
            current = _latest(conn, reviewer_id, candidate_id, sample_id)
            created = utc_now()
            cur = conn.execute(
                "INSERT INTO verdicts (reviewer_id, candidate_id, sample_id, action, verdict,"
                " created, supersedes, undoes) VALUES (?, ?, ?, 'undo', ?, ?, ?, ?)",
                (reviewer_id, candidate_id, sample_id, restored, created,
                 current[0] if current else None, undone_id),
            )
            target = Target(candidate_id, _sample_index(conn, sample_id))
            return VerdictRow(int(cur.lastrowid or 0), name, target, "undo", restored, None, None,
                              created, current[0] if current else None, undone_id)

        return self._db.write(write, doing="undoing a verdict in")

    def history(self, target: Target | str | int | None = None,
                reviewer: str | None = None) -> list[VerdictRow]:
        """The verdict log, oldest first, optionally of one target (a candidate target includes
        its samples' verdicts) and/or one reviewer."""
        where: list[str] = []
        args: list[Any] = []
        if target is not None:
            t = Target.parse(target)
            where.append("v.candidate_id = ?")
            args.append(t.candidate_id)
            if t.is_sample:
                where.append("s.idx = ?")
                args.append(t.sample_index)
        if reviewer is not None:
            where.append("p.name = ?")
            args.append(reviewer)
        sql = _HISTORY_SQL + (" WHERE " + " AND ".join(where) if where else "") + " ORDER BY v.id"
        return self._db.read(lambda c: [_verdict_row(r) for r in c.execute(sql, args)])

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

        def read(conn: sqlite3.Connection) -> dict[Target, TargetStatus]:
            mine: dict[tuple[int, int], Verdict] = {}
            if reviewer is not None:
                mine = {(c, s): v for c, s, v in conn.execute(
                    "SELECT v.candidate_id, v.sample_id, v.verdict FROM current_verdicts v"
                    " JOIN reviewers p ON p.id = v.reviewer_id WHERE p.name = ? AND v.verdict IS NOT NULL",
                    (reviewer,))}
            rows = _candidate_rows(conn, rule)
            own = {r.id: r.own_status for r in rows}
            out = {r.target: TargetStatus(mine.get((r.id, 0)), r.status) for r in rows}
            tallies = _sample_tallies(conn)
            decided = {sid: rule.status(t) for sid, t in tallies.items()}
            for sid, cid, idx in conn.execute("SELECT id, candidate_id, idx FROM samples ORDER BY id"):
                st = effective_sample_status(decided.get(sid, "pending"), own[cid])
                out[Target(cid, idx)] = TargetStatus(mine.get((cid, sid)), st)
            return out

        return self._db.read(read)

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
        if not png.startswith(b"\x89PNG\r\n\x1a\n"):
            raise StoreError("the render cache holds PNG images only")
        width, height = (int(v) for v in size)

        def write(conn: sqlite3.Connection) -> None:
            sample_id = self._sample_id(conn, sample)
            conn.execute(
                "INSERT INTO renders (sample_id, view, width, height, head, png, created)"
                " VALUES (?, ?, ?, ?, ?, ?, ?) ON CONFLICT (sample_id, view, width, height, head)"
                " DO UPDATE SET png = excluded.png, created = excluded.created",
                (sample_id, view, width, height, head, sqlite3.Binary(png), utc_now()),
            )

        self._db.write(write, doing="caching a render in")

    def cached_render(self, sample: Target | str | int, view: str, size: tuple[int, int],
                      head: str) -> bytes | None:
        """The cached PNG for (sample, view, size, head), or None."""
        width, height = (int(v) for v in size)

        def read(conn: sqlite3.Connection) -> bytes | None:
            sample_id = self._sample_id(conn, sample)
            row = conn.execute(
                "SELECT png FROM renders WHERE sample_id = ? AND view = ? AND width = ?"
                " AND height = ? AND head = ?",
                (sample_id, view, width, height, head),
            ).fetchone()
            return None if row is None else bytes(row[0])

        return self._db.read(read)

    def clear_render_cache(self) -> int:
        """Drop every cached render (e.g. after the head changed); returns how many."""
        return self._db.write(lambda c: c.execute("DELETE FROM renders").rowcount, doing="clearing the cache of")

    def _sample_id(self, conn: sqlite3.Connection, sample: Target | str | int) -> int:
        if isinstance(sample, int) and not isinstance(sample, bool):
            if conn.execute("SELECT 1 FROM samples WHERE id = ?", (sample,)).fetchone() is None:
                raise UnknownTargetError(f"there is no sample with id {sample} in {self.path}")
            return sample
        target = Target.parse(sample)
        if not target.is_sample:
            raise UnknownTargetError(f"{target} is a candidate; renders belong to samples such as {target}/0")
        sample_id = _resolve(conn, target, self.path)
        assert sample_id is not None
        return sample_id

    # -- maintenance ----------------------------------------------------------------------------

    def check(self) -> CheckReport:
        """Integrity, foreign keys, schema version and row counts."""
        problems = self._db.integrity_problems() + self._db.read(_derived_problems, doing="checking")

        def counts(conn: sqlite3.Connection) -> dict[str, int]:
            return {t: int(conn.execute(f"SELECT count(*) FROM {t}").fetchone()[0])
                    for t in ("reviewers", "requests", "candidates", "samples", "verdicts", "renders")}

        return CheckReport(self.path, self._db.schema_version, LATEST_VERSION, tuple(problems),
                           MappingProxyType(self._db.read(counts)))

    def backup(self, out: str | os.PathLike[str]) -> Path:
        """An online copy of the database at ``out`` (see :meth:`Database.backup`)."""
        return self._db.backup(out)


# ------------------------------------------------------------------------------ SQL helpers

_REQUEST_SQL = (
    "SELECT q.id, q.created, p.name, q.term, q.activation, q.evaluation, q.pair_a1, q.pair_a2,"
    " q.options, q.lexicon_sha256, q.library_sha256, q.request, q.context"
    " FROM requests q JOIN reviewers p ON p.id = q.created_by"
)

_HISTORY_SQL = (
    "SELECT v.id, p.name, v.candidate_id, s.idx, v.action, v.verdict, v.comment, v.seconds,"
    " v.created, v.supersedes, v.undoes"
    " FROM verdicts v JOIN reviewers p ON p.id = v.reviewer_id"
    " LEFT JOIN samples s ON s.id = v.sample_id"
)

# Tallies are kept by the trigger of migrations/0003 (sample_id 0 = the candidate itself);
# _RECOUNT_SQL derives the same numbers from the verdict log alone, for `db check`. SQLite takes the
# bare `verdict` column from the max(id) row of each group.
_RECOUNT_SQL = (
    "SELECT candidate_id, sample_id, sum(verdict IS 'approve'), sum(verdict IS 'reject'),"
    " sum(verdict IS 'skip') FROM ("
    "  SELECT candidate_id, coalesce(sample_id, 0) AS sample_id, verdict, max(id) FROM verdicts"
    "  GROUP BY candidate_id, coalesce(sample_id, 0), reviewer_id"
    ") GROUP BY candidate_id, sample_id"
)


def _derived_problems(conn: sqlite3.Connection) -> list[str]:
    """Where the tallies kept by the trigger differ from a recount of the verdict log."""
    kept = {(c, s): (a, r, k) for c, s, a, r, k in conn.execute(
        "SELECT candidate_id, sample_id, approvals, rejections, skips FROM tallies")}
    recount = {(c, s): (a, r, k) for c, s, a, r, k in conn.execute(_RECOUNT_SQL)}
    problems = []
    for key in sorted(set(kept) | set(recount)):
        if kept.get(key, (0, 0, 0)) != recount.get(key, (0, 0, 0)):
            target = Target(key[0]) if key[1] == 0 else f"sample row {key[1]} of {key[0]}"
            problems.append(f"the tally of {target} is {kept.get(key)} but the verdict log gives "
                            f"{recount.get(key)}")
    stale = conn.execute(
        "SELECT count(*) FROM current_verdicts c WHERE c.verdict_id != (SELECT max(id) FROM verdicts v"
        " WHERE v.candidate_id = c.candidate_id AND coalesce(v.sample_id, 0) = c.sample_id"
        " AND v.reviewer_id = c.reviewer_id)").fetchone()[0]
    if stale:
        problems.append(f"{stale} current verdicts are not the latest row of the log")
    return problems


def _in(column: str, ids: Sequence[int] | None) -> tuple[str, tuple[str, ...]]:
    """A filter on ``column`` (none for None), as one JSON parameter: no cap on the number of ids."""
    if ids is None:
        return "", ()
    return f" AND {column} IN (SELECT value FROM json_each(?))", (json.dumps(list(ids)),)


def _sample_tallies(conn: sqlite3.Connection, ids: Sequence[int] | None = None) -> dict[int, Tally]:
    """Sample row id -> tally, for the samples that have verdicts."""
    where, args = _in("candidate_id", ids)
    return {sid: Tally(a, r, k) for sid, a, r, k in conn.execute(
        "SELECT sample_id, approvals, rejections, skips FROM tallies WHERE sample_id != 0" + where, args)}


def _candidate_rows(conn: sqlite3.Connection, policy: Policy, request_id: int | None = None,
                    ids: Sequence[int] | None = None) -> list[CandidateRow]:
    sql = (
        "SELECT c.id, c.request_id, c.key, q.term, q.activation, q.evaluation, c.pair_a1, c.pair_a2,"
        " c.k, c.l, c.n_samples, t.approvals, t.rejections, t.skips"
        " FROM candidates c JOIN requests q ON q.id = c.request_id"
        " LEFT JOIN tallies t ON t.candidate_id = c.id AND t.sample_id = 0 WHERE 1"
    )
    if request_id is not None:
        where, args = " AND c.request_id = ?", (request_id,)
        sample_where, sample_args = " AND candidate_id IN (SELECT id FROM candidates WHERE request_id = ?)", args
    else:
        where, args = _in("c.id", ids)
        sample_where, sample_args = _in("candidate_id", ids)
    decided: dict[int, list[Status]] = {}  # the samples' own decisions, per candidate
    status_of: dict[tuple[int, int, int], Status] = {}  # tallies repeat: decide each once
    for cid, a, r, k in conn.execute(
            "SELECT candidate_id, approvals, rejections, skips FROM tallies WHERE sample_id != 0"
            + sample_where, sample_args):
        st = status_of.get((a, r, k)) or status_of.setdefault((a, r, k), policy.status(Tally(a, r, k)))
        decided.setdefault(cid, []).append(st)
    empty = Tally()
    rows = []
    for cid, rid, key, term, a, e, p1, p2, k, l, n, ta, tr, ts in conn.execute(sql + where + " ORDER BY c.id", args):
        tally = empty if ta is None else Tally(ta, tr, ts)
        own = status_of.get(tally) or status_of.setdefault(tally, policy.status(tally))
        mine = decided.get(cid)
        if mine is None:
            approved = n if own == "approved" else 0
        elif own == "approved":
            approved = n - mine.count("rejected")
        else:
            approved = mine.count("approved")
        rows.append(CandidateRow(cid, rid, key, request_label(term, a, e, rid), (p1,) if p2 is None else (p1, p2),
                                 (k,) if p2 is None else (k, l), n, tally, own, approved,
                                 profile_status(own, approved)))
    return rows


def _details(conn: sqlite3.Connection, policy: Policy, ids: list[int] | None) -> list[CandidateDetail]:
    rows = _candidate_rows(conn, policy, ids=ids)
    if not rows:
        return []
    c_where, args = _in("id", ids)
    r_where, _ = _in("candidate_id", ids)
    v_where, _ = _in("v.candidate_id", ids)
    tallies = _sample_tallies(conn, ids)
    requests = {r[0]: _request_row(r) for r in conn.execute(
        _REQUEST_SQL + f" WHERE q.id IN (SELECT request_id FROM candidates WHERE 1{c_where})", args)}
    payload = {r[0]: r[1:] for r in conn.execute(
        f"SELECT id, name, faps, trace, provenance FROM candidates WHERE 1{c_where}", args)}
    samples: dict[int, list[tuple[int, int, int, str]]] = {}
    for sid, cid, idx, seed, values in conn.execute(
            f"SELECT id, candidate_id, idx, seed, fap_values FROM samples WHERE 1{r_where}"
            " ORDER BY candidate_id, idx", args):
        samples.setdefault(cid, []).append((sid, idx, seed, values))
    history: dict[int, list[VerdictRow]] = {}
    for r in conn.execute(_HISTORY_SQL + f" WHERE 1{v_where} ORDER BY v.id", args):
        history.setdefault(r[2], []).append(_verdict_row(r))
    empty = Tally()
    out = []
    for row in rows:
        name, faps_text, trace_text, provenance = payload[row.id]
        sample_rows = []
        for sid, idx, seed, values in samples.get(row.id, ()):
            tally = tallies.get(sid, empty)
            own = policy.status(tally)
            sample_rows.append(SampleRow(sid, row.id, idx, seed, _int_keys(json.loads(values)),
                                         tally, own, effective_sample_status(own, row.own_status)))
        faps = {int(k): (int(v[0]), int(v[1])) for k, v in json.loads(faps_text).items()}
        out.append(CandidateDetail(row, requests[row.request_id], name,
                                   MappingProxyType(dict(sorted(faps.items()))),
                                   MappingProxyType(json.loads(trace_text)),
                                   MappingProxyType(json.loads(provenance)), tuple(sample_rows),
                                   tuple(history.get(row.id, ()))))
    return out


def _judged_by(conn: sqlite3.Connection, reviewer: str) -> set[int]:
    rows = conn.execute(
        "SELECT DISTINCT v.candidate_id FROM current_verdicts v JOIN reviewers p ON p.id = v.reviewer_id"
        " WHERE p.name = ? AND v.verdict IS NOT NULL",
        (reviewer,),
    )
    return {r[0] for r in rows}


def _reviewer_id(conn: sqlite3.Connection, name: str) -> int:
    row = conn.execute("SELECT id FROM reviewers WHERE name = ?", (name,)).fetchone()
    if row:
        return int(row[0])
    cur = conn.execute("INSERT INTO reviewers (name, created) VALUES (?, ?)", (name, utc_now()))
    return int(cur.lastrowid or 0)


def _resolve(conn: sqlite3.Connection, target: Target, path: Path) -> int | None:
    """The sample's row id (None for a candidate target), after checking the target exists."""
    if conn.execute("SELECT 1 FROM candidates WHERE id = ?", (target.candidate_id,)).fetchone() is None:
        raise UnknownTargetError(f"there is no candidate {target.candidate_id} in {path}")
    if target.sample_index is None:
        return None
    row = conn.execute("SELECT id FROM samples WHERE candidate_id = ? AND idx = ?",
                       (target.candidate_id, target.sample_index)).fetchone()
    if row is None:
        count = conn.execute("SELECT count(*) FROM samples WHERE candidate_id = ?",
                             (target.candidate_id,)).fetchone()[0]
        raise UnknownTargetError(
            f"candidate {target.candidate_id} has no sample {target.sample_index} "
            f"(it has {count}: {target.candidate_id}/0..{target.candidate_id}/{max(count - 1, 0)})"
            if count else f"candidate {target.candidate_id} has no samples"
        )
    return int(row[0])


def _latest(conn: sqlite3.Connection, reviewer_id: int, candidate_id: int,
            sample_id: int | None) -> tuple[int, str | None] | None:
    return conn.execute(
        "SELECT verdict_id, verdict FROM current_verdicts WHERE candidate_id = ? AND sample_id = ?"
        " AND reviewer_id = ?",
        (candidate_id, sample_id or 0, reviewer_id),
    ).fetchone()


def _sample_index(conn: sqlite3.Connection, sample_id: int | None) -> int | None:
    if sample_id is None:
        return None
    return int(conn.execute("SELECT idx FROM samples WHERE id = ?", (sample_id,)).fetchone()[0])


def _request_row(r: Sequence[Any]) -> RequestRow:
    pair = (r[6], r[7]) if r[6] is not None and r[7] is not None else None
    return RequestRow(r[0], r[1], r[2], r[3], r[4], r[5], pair, MappingProxyType(json.loads(r[8])),
                      r[9], r[10], MappingProxyType(json.loads(r[11])),
                      MappingProxyType(json.loads(r[12])))


def _verdict_row(r: Sequence[Any]) -> VerdictRow:
    return VerdictRow(r[0], r[1], Target(r[2], r[3]), r[4], r[5], r[6], r[7], r[8], r[9], r[10])


def _int_keys(values: Mapping[str, Any]) -> Mapping[int, int]:
    return MappingProxyType({int(k): int(v) for k, v in sorted(values.items(), key=lambda kv: int(kv[0]))})


def _check_name(name: str) -> str:
    clean = (name or "").strip()
    if not _NAME.match(clean):
        raise StoreError(f"reviewer name {name!r} must be 1-64 printable characters")
    return clean


# ------------------------------------------------------------------ result dict -> columns


def _result_dict(result: Any) -> Mapping[str, Any]:
    if isinstance(result, Mapping):
        return result
    from ..core.jsonio import result_to_dict  # the core's one JSON shape

    return result_to_dict(result)


def _pair(value: Any, sizes: tuple[int, ...] = (2,)) -> tuple[str, ...] | None:
    if (isinstance(value, (list, tuple)) and len(value) in sizes
            and all(isinstance(v, str) and v for v in value)):
        return tuple(value)
    return None


def _request_fields(request: Mapping[str, Any]) -> dict[str, Any]:
    """The key columns of a request dict; the whole dict is stored beside them."""
    term = request.get("term")
    a = request.get("activation", request.get("a"))
    e = request.get("evaluation", request.get("e"))
    point = request.get("point") or request.get("ae")
    if (a is None or e is None) and isinstance(point, (list, tuple)) and len(point) == 2:
        a, e = point
    pair = _pair(request.get("pair"))
    options = request.get("options") or {}
    if not isinstance(options, Mapping):
        raise StoreError("the request's 'options' must be an object")

    return {
        "term": term if isinstance(term, str) else None,
        "activation": float(a) if isinstance(a, (int, float)) else None,
        "evaluation": float(e) if isinstance(e, (int, float)) else None,
        "pair_a1": pair[0] if pair else None,
        "pair_a2": pair[1] if pair else None,
        "options": dict(options),
    }


def _digest(data: Mapping[str, Any], name: str) -> str | None:
    """The sha256 of the lexicon or library, under any of the names results have used."""
    for key in (f"{name}_digest", f"{name}_sha256"):
        value = data.get(key)
        if isinstance(value, str) and value:
            return value
    return None


def _candidate_fields(cand: Any, position: int) -> dict[str, Any]:
    where = f"candidate {position}"
    if not isinstance(cand, Mapping):
        raise StoreError(f"{where} of the result is not an object")
    key = cand.get("id")
    pair = _pair(cand.get("pair"), (1, 2))
    profiles = cand.get("profiles")
    faps = cand.get("faps")
    if not isinstance(key, str) or not key:
        raise StoreError(f"{where} of the result has no 'id'")
    if pair is None:
        raise StoreError(f"candidate {key!r} needs a 'pair' of one or two emotion names")
    if not (isinstance(profiles, (list, tuple)) and len(profiles) == len(pair)
            and all(isinstance(v, int) and not isinstance(v, bool) for v in profiles)):
        raise StoreError(f"candidate {key!r} needs 'profiles': [k, l], one index per emotion of its pair")
    if not isinstance(faps, Mapping):
        raise StoreError(f"candidate {key!r} needs 'faps': {{\"3\": [lo, hi], ...}}")
    try:  # the core's own check: a profile a player or the rules could not use is refused here
        profile = Profile.create(key, faps)
    except FapreviewError as err:
        raise StoreError(f"candidate {key!r} of the result: {err}") from None
    norm_faps = {str(f): [lo, hi] for f, (lo, hi) in profile.faps.items()}
    samples = []
    for i, s in enumerate(cand.get("samples") or ()):
        if not isinstance(s, Mapping) or not isinstance(s.get("values"), Mapping):
            raise StoreError(f"candidate {key!r}: sample {i} needs 'seed' and 'values'")
        try:
            samples.append((int(s["seed"]), {str(int(f)): int(v) for f, v in s["values"].items()}))
        except (KeyError, TypeError, ValueError):
            raise StoreError(f"candidate {key!r}: sample {i} needs an integer 'seed' and values") from None
    name = cand.get("name")
    return {"key": key, "name": name if isinstance(name, str) else None,
            "pair": (pair + (None,))[:2], "profiles": (tuple(profiles) + (None,))[:2],
            "faps": norm_faps, "trace": cand.get("trace") or {},
            "provenance": cand.get("provenance") or {}, "samples": samples}
