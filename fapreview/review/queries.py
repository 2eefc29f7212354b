"""The SQL that reads the review: listings with statuses, one or many candidates in full, the
verdict log, and every target's status for a review window. Each function runs inside a
transaction the store opened, so what it reads is one snapshot, and reads what the transaction's
reader may see (``tx.sight``, :mod:`.sight`): a tally or another reviewer's verdict on a target
the reader has not judged reads as none."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..core.generate import Sample, request_label
from ..core.review_terms import Status, Target, TargetStatus, Verdict
from .engine.base import Tx
from .errors import StoreError
from .columns import REQUEST_COLUMNS, candidate_of, request_row, sample_of
from .policy import Decisions, Policy, Tally, candidate_status, effective_sample_status
from .records import CandidateDetail, CandidateRow, RequestRow, SampleRow, VerdictRow
from .study.approval import StudyDecider, decider

REQUEST_SQL = f"SELECT {REQUEST_COLUMNS} FROM requests q JOIN reviewers p ON p.id = q.created_by"

HISTORY_SQL = (
    "SELECT v.id, p.name, v.candidate_id, s.idx, v.action, v.verdict, v.comment, v.seconds,"
    " v.created, v.supersedes, v.undoes, v.uuid"
    " FROM verdicts v JOIN reviewers p ON p.id = v.reviewer_id"
    " LEFT JOIN samples s ON s.id = v.sample_id"
)

_LIST_SQL = (
    "SELECT c.id, c.request_id, c.key, c.pair_a1, c.pair_a2, c.k, c.l, c.n_samples,"
    " t.approvals, t.rejections, t.skips"
    " FROM candidates c LEFT JOIN tallies t ON t.candidate_id = c.id AND t.sample_id = 0 WHERE 1 = 1"
)


def request(conn: Tx, request_id: int) -> RequestRow | None:
    found = conn.rows(REQUEST_SQL + " WHERE q.id = ?", (request_id,))
    return request_row(found[0]) if found else None


def _sample_tally_rows(conn: Tx, where: str, args: tuple[Any, ...]) -> list[Any]:
    """(candidate id, sample row id, approvals, rejections, skips) of the judged samples that the
    reader may see the tallies of."""
    rows = conn.rows("SELECT candidate_id, sample_id, approvals, rejections, skips FROM tallies"
                     " WHERE sample_id != 0" + where, args)
    sight = conn.sight
    return rows if sight is None else [r for r in rows if sight.sees_target(r[0], r[1])]


def sample_tallies(conn: Tx, ids: Sequence[int] | None = None) -> dict[int, Tally]:
    """Sample row id -> tally, for the samples that have verdicts."""
    where, args = conn.in_ids("candidate_id", ids)
    return {sid: Tally(a, r, k) for _, sid, a, r, k in _sample_tally_rows(conn, where, args)}


def _sample_decisions(conn: Tx, decide: Decisions, where: str,
                      args: tuple[Any, ...]) -> dict[int, list[Status]]:
    """Candidate id -> its samples' own decisions, for the candidates with judged samples."""
    decided: dict[int, list[Status]] = {}
    for cid, _, a, r, k in _sample_tally_rows(conn, where, args):
        decided.setdefault(cid, []).append(decide[a, r, k])
    return decided


def candidate_rows(conn: Tx, policy: Policy, request_id: int | None = None,
                   ids: Sequence[int] | None = None) -> list[CandidateRow]:
    """Candidates in id order with their status under ``policy``: all, one request's or ``ids``."""
    if request_id is not None:
        where, args = " AND c.request_id = ?", (request_id,)
        sample_where = " AND candidate_id IN (SELECT id FROM candidates WHERE request_id = ?)"
    else:
        where, args = conn.in_ids("c.id", ids)
        sample_where, _ = conn.in_ids("candidate_id", ids)
    decide = Decisions(policy)
    decided = _sample_decisions(conn, decide, sample_where, args)
    labels = _labels(conn, request_id, ids)
    tallies: dict[tuple[int, int, int], Tally] = {}  # one Tally per distinct count: few of them
    rows: list[CandidateRow] = []
    append = rows.append
    sight = conn.sight
    for cid, rid, key, p1, p2, k, l, n, ta, tr, ts in conn.rows(
            _LIST_SQL + where + " ORDER BY c.id", args):
        counts = (0, 0, 0) if ta is None or (sight is not None and not sight.sees_target(cid, None)
                                              ) else (ta, tr, ts)
        tally = tallies.get(counts) or tallies.setdefault(counts, Tally(*counts))
        own = decide[counts]
        judged = decided.get(cid)
        if judged is None:  # candidate_status(own, n, None), which most candidates are, inline
            approved, status = (n if own == "approved" else 0), own
        else:
            approved, status = candidate_status(own, n, judged)
        append(CandidateRow(cid, rid, key, labels[rid], (p1,) if p2 is None else (p1, p2),
                            (k,) if p2 is None else (k, l), n, tally, own, approved, status))
    study = decider(conn, policy, None if request_id is not None else ids)
    return rows if study is None else _with_study(conn, study, decide, rows)


def _with_study(conn: Tx, study: StudyDecider, decide: Decisions,
                rows: list[CandidateRow]) -> list[CandidateRow]:
    """The rows' statuses under a policy that uses a study: each candidate and sample decided by
    its verdict policy's status and its study figures, the candidate then by its samples. A
    candidate that no study tested has no figure to pass: it stays pending (rejected if its
    verdict policy rejects it), which needs none of its samples; only the tested are read."""
    tested = sorted({t.candidate_id for t in study.figures})
    where, args = conn.in_ids("candidate_id", tested)
    tallies = {sid: (a, r, k) for _, sid, a, r, k in _sample_tally_rows(conn, where, args)}
    samples: dict[int, list[tuple[int, int]]] = {}
    for sid, cid, idx in conn.rows("SELECT id, candidate_id, idx FROM samples WHERE 1 = 1" + where, args):
        samples.setdefault(cid, []).append((sid, idx))
    out = []
    refuse = study.policy.base is not None  # a verdict policy's rejection stands untested
    for r in rows:
        if r.id not in samples and r.target not in study.figures:
            own: Status = "rejected" if refuse and r.own_status == "rejected" else "pending"
            out.append(CandidateRow(*r[:8], own, 0, own))  # not _replace: 10,000 of them
            continue
        own = study(r.own_status, r.target)
        judged = [study(decide[tallies.get(sid, (0, 0, 0))], Target(r.id, idx))
                  for sid, idx in samples.get(r.id, ())]
        approved, status = candidate_status(own, r.n_samples, judged or None)
        out.append(r._replace(own_status=own, approved_samples=approved, status=status))
    return out


def _labels(conn: Tx, request_id: int | None, ids: Sequence[int] | None = None) -> dict[int, str]:
    """Request id -> its label, which all its candidates share: of one request, of the requests
    of the candidates ``ids``, or of all (a window's refresh after one verdict reads one)."""
    args: tuple[Any, ...]
    if request_id is not None:
        where, args = " WHERE id = ?", (request_id,)
    elif ids is not None:
        c_where, args = conn.in_ids("id", ids)
        where = f" WHERE id IN (SELECT request_id FROM candidates WHERE 1 = 1{c_where})"
    else:
        where, args = "", ()
    return {rid: request_label(term, a, e).text for rid, term, a, e in conn.rows(
        "SELECT id, term, activation, evaluation FROM requests" + where, args)}


def details(conn: Tx, policy: Policy, ids: list[int] | None,
            unreadable: list[str] | None = None) -> list[CandidateDetail]:
    """Everything about the candidates ``ids`` (all for None), typed, in id order. A row that
    cannot be read raises its :class:`StoreError`; with ``unreadable`` (a list) it is left out
    instead and its message appended there, so that one damaged row never blocks the rest."""
    rows = candidate_rows(conn, policy, ids=ids)
    if not rows:
        return []
    c_where, args = conn.in_ids("id", ids)
    requests = _requests(conn, c_where, args, unreadable)
    payload = {r[0]: r[1:] for r in conn.rows(
        f"SELECT id, name, faps, trace, provenance FROM candidates WHERE 1 = 1{c_where}", args)}
    samples = _samples(conn, ids, unreadable)
    history = _history_by_candidate(conn, ids)
    tallies = sample_tallies(conn, ids)
    decide = Decisions(policy)
    study = decider(conn, policy, ids)
    empty = Tally()
    out = []
    for row in rows:
        try:
            request = requests[row.request_id]
            if isinstance(request, StoreError):
                raise request
            stored = samples.get(row.id, ())
            if isinstance(stored, StoreError):
                raise stored
            name, faps, trace, provenance = payload[row.id]
            candidate, notes = candidate_of(row.id, row.key, name, row.pair, row.profiles, faps,
                                            trace, provenance, tuple(s for _, _, s, _ in stored))
        except StoreError as err:
            if unreadable is None:
                raise
            unreadable.append(f"candidate {row.id} ({row.key}): {err}")
            continue
        sample_rows = []
        for sid, idx, sample, sample_notes in stored:
            tally = tallies.get(sid, empty)
            own = decide[tally] if study is None else study(decide[tally], Target(row.id, idx))
            sample_rows.append(SampleRow(sid, row.id, idx, sample, tally, own,
                                         effective_sample_status(own, row.own_status)))
            notes += sample_notes
        out.append(CandidateDetail(row, request, candidate, tuple(sample_rows),
                                   tuple(history.get(row.id, ())), notes))
    return out


def _requests(conn: Tx, c_where: str, args: tuple[Any, ...],
              unreadable: list[str] | None) -> dict[int, RequestRow | StoreError]:
    """Request id -> the request of the candidates selected, or why it cannot be read (raised
    at once unless ``unreadable`` collects it)."""
    out: dict[int, RequestRow | StoreError] = {}
    for r in conn.rows(REQUEST_SQL + " WHERE q.id IN (SELECT request_id FROM candidates"
                       f" WHERE 1 = 1{c_where})", args):
        try:
            out[r[0]] = request_row(r)
        except StoreError as err:
            if unreadable is None:
                raise
            out[r[0]] = err
    return out


def _samples(conn: Tx, ids: Sequence[int] | None, unreadable: list[str] | None = None
             ) -> dict[int, list[tuple[int, int, Sample, tuple[str, ...]]] | StoreError]:
    """Candidate id -> its samples in index order, as (row id, index, core sample, notes), or
    why one of them cannot be read (raised at once unless ``unreadable`` collects it)."""
    where, args = conn.in_ids("candidate_id", ids)
    out: dict[int, Any] = {}
    for sid, cid, idx, seed, values in conn.rows(
            f"SELECT id, candidate_id, idx, seed, fap_values FROM samples WHERE 1 = 1{where}"
            " ORDER BY candidate_id, idx", args):
        if isinstance(out.get(cid), StoreError):
            continue
        try:
            sample, notes = sample_of(seed, values, f"sample {Target(cid, idx)}")  # from 1
        except StoreError as err:
            if unreadable is None:
                raise
            out[cid] = err
            continue
        out.setdefault(cid, []).append((sid, idx, sample, notes))
    return out


def _history_by_candidate(conn: Tx, ids: Sequence[int] | None) -> dict[int, list[VerdictRow]]:
    where, args = conn.in_ids("v.candidate_id", ids)
    out: dict[int, list[VerdictRow]] = {}
    for row in seen_rows(conn, conn.rows(HISTORY_SQL + f" WHERE 1 = 1{where} ORDER BY v.id", args)):
        out.setdefault(row.target.candidate_id, []).append(row)
    return out


def seen_rows(conn: Tx, rows: Sequence[Sequence[Any]]) -> list[VerdictRow]:
    """Rows of :data:`HISTORY_SQL` as verdict rows, those the reader may see."""
    found = [verdict_row(r) for r in rows]
    sight = conn.sight
    return found if sight is None else [v for v in found if sight.sees_verdict(v.reviewer, v.target)]


def history(conn: Tx, target: Target | None, reviewer: str | None) -> list[VerdictRow]:
    """The verdict log, oldest first, of one target (a candidate's includes its samples') and/or
    one reviewer."""
    where: list[str] = []
    args: list[Any] = []
    if target is not None:
        where.append("v.candidate_id = ?")
        args.append(target.candidate_id)
        if target.is_sample:
            where.append("s.idx = ?")
            args.append(target.sample_index)
    if reviewer is not None:
        where.append("p.name = ?")
        args.append(reviewer)
    sql = HISTORY_SQL + (" WHERE " + " AND ".join(where) if where else "") + " ORDER BY v.id"
    return seen_rows(conn, conn.rows(sql, args))


def verdict_row(r: Sequence[Any]) -> VerdictRow:
    return VerdictRow(r[0], r[1], Target(r[2], r[3]), r[4], r[5], r[6], r[7], r[8], r[9], r[10], r[11])


def judged_by(conn: Tx, reviewer: str) -> set[int]:
    """The candidates on which ``reviewer`` has a current verdict (on it or on a sample)."""
    rows = conn.rows(
        "SELECT DISTINCT v.candidate_id FROM current_verdicts v JOIN reviewers p ON p.id = v.reviewer_id"
        " WHERE p.name = ? AND v.verdict IS NOT NULL",
        (reviewer,),
    )
    return {r[0] for r in rows}


def statuses(conn: Tx, policy: Policy, reviewer: str | None, ids: Sequence[int] | None = None,
             rows: Sequence[CandidateRow] | None = None) -> dict[Target, TargetStatus]:
    """Every candidate and sample -> (``reviewer``'s current verdict, status under ``policy``):
    of all candidates, or only of ``ids`` (whose ``rows`` the caller may have read already)."""
    mine: dict[tuple[int, int], Verdict] = {}
    if reviewer is not None:
        where, args = conn.in_ids("v.candidate_id", ids)
        mine = {(c, s): v for c, s, v in conn.rows(
            "SELECT v.candidate_id, v.sample_id, v.verdict FROM current_verdicts v"
            " JOIN reviewers p ON p.id = v.reviewer_id WHERE p.name = ? AND v.verdict IS NOT NULL"
            + where, (reviewer, *args))}
    if rows is None:
        rows = candidate_rows(conn, policy, ids=ids)
    own = {r.id: r.own_status for r in rows}
    out = {r.target: TargetStatus(mine.get((r.id, 0)), r.status) for r in rows}
    decide = Decisions(policy)
    decided = {sid: decide[t] for sid, t in sample_tallies(conn, ids).items()}
    study = decider(conn, policy, ids)
    where, args = conn.in_ids("candidate_id", ids)
    for sid, cid, idx in conn.rows(
            f"SELECT id, candidate_id, idx FROM samples WHERE 1 = 1{where} ORDER BY id", args):
        base = decided.get(sid, "pending")
        st = effective_sample_status(base if study is None else study(base, Target(cid, idx)), own[cid])
        out[Target(cid, idx)] = TargetStatus(mine.get((cid, sid)), st)
    return out


def target_status(conn: Tx, policy: Policy, target: Target, sample_id: int | None) -> Status:
    """The status of one candidate or of its sample (row ``sample_id``), from the tallies alone:
    a candidate whose stored JSON cannot be read still has a status."""
    row = candidate_rows(conn, policy, ids=[target.candidate_id])[0]
    if sample_id is None:
        return row.status
    tally = sample_tallies(conn, [target.candidate_id]).get(sample_id, Tally())
    base = Decisions(policy)[tally]
    study = decider(conn, policy, [target.candidate_id])
    return effective_sample_status(base if study is None else study(base, target), row.own_status)
