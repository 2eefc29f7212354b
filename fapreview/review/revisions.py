"""Revisions: an expert's correction of a stored candidate, kept as a new candidate linked to its
parent (``migrations/0005``), and the lineage that leads from the rules' candidate to it.

A revision is one row of the append-only ``revisions`` table, written in one statement: the row
holds everything (the correction, the FAP diff, the corrected ranges and trace, the samples and
the seed that drew them), and the schema's trigger makes the candidate and its samples from it
in the same statement. So a revision is stored whole or not at all, a reviewer on a server adds
it under their own name only (row-level security on the one table they write), and a revision
sent again with the same UUID is stored once.
"""

from __future__ import annotations

import json
import uuid as uuids
from collections.abc import Sequence
from typing import Any

from ..core.correction import Correction
from ..core.datafile import dumps
from ..core.errors import UnknownTargetError
from ..core.jsonio import trace_to_dict
from ..core.profile import ranges_to_dict
from ..core.review_terms import Target
from ..core.revision import changes_from_list, changes_to_list, fresh_samples, revision_trace
from .engine.base import Tx
from .errors import StoreError
from .policies import parse_policy
from .queries import candidate_rows, details
from .records import CandidateRow, LineageRow, SampleRow
from .verdicts import check_uuid, resolve, reviewer_id

#: The kind of a revision's candidate in its provenance (the rules' say "generated").
KIND = "revision"

_INSERT = (
    "INSERT INTO revisions (reviewer_id, parent_id, root_id, sample_id, created, reason,"
    " correction, changes, faps, trace, provenance, seed, sigma_divisor, samples, uuid)"
    " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"
    " ON CONFLICT (uuid) DO NOTHING RETURNING id"
)

_STEPS = (
    "SELECT c.id, c.key, r.id, r.parent_id, p.name, r.created, r.reason, r.changes,"
    " r.correction, s.idx, r.seed, r.sigma_divisor, r.uuid"
    " FROM revisions r JOIN candidates c ON c.revision_id = r.id"
    " JOIN reviewers p ON p.id = r.reviewer_id LEFT JOIN samples s ON s.id = r.sample_id"
)


def revision_uuid(value: str | uuids.UUID | None) -> str:
    """The revision's client-made id in its canonical form (a new one for None)."""
    try:
        return check_uuid(value)
    except StoreError:
        raise StoreError(f"{value!r} is not a UUID; make one per revision with uuid.uuid4()") from None


# ------------------------------------------------------------------------------------ writing


def add(tx: Tx, name: str, target: Target, correction: Correction,
        draw: tuple[int, int, float], uid: str, created: str) -> CandidateRow:
    """Store ``name``'s revision of the target's candidate (``draw``: samples, seed, sigma
    divisor, checked already) and return its new candidate; the same revision sent again (its
    UUID stored already) returns the candidate the first one made."""
    if not isinstance(correction, Correction):
        raise StoreError(f"a revision takes the core's Correction, not a {type(correction).__name__}")
    again = _stored(tx, uid, name, target.candidate_id, correction)
    if again is not None:
        return again
    sample_row_id = resolve(tx, target)
    parent = details(tx, parse_policy(None), [target.candidate_id])[0]
    sample = next((s for s in parent.samples if s.id == sample_row_id), None)
    args = _row(tx, parent.candidate, parent.row.id, sample, correction, name, draw, created)
    row = tx.execute(_INSERT, (reviewer_id(tx, name), *args, uid)).fetchone()
    if row is None:  # the same UUID stored by another connection meanwhile
        stored = _stored(tx, uid, name, target.candidate_id, correction)
        assert stored is not None
        return stored
    return _candidate_of(tx, int(row[0]))


def _row(tx: Tx, parent: Any, parent_id: int, sample: SampleRow | None, correction: Correction,
         name: str, draw: tuple[int, int, float], created: str) -> tuple[Any, ...]:
    """The columns of the new revision after its reviewer (the core refuses a correction that
    changes nothing, a bound against a FAP's direction, ... here, before anything is written)."""
    count, seed, sigma = draw
    on_screen = None if sample is None else sample.sample.values
    revised = correction.revise(parent.profile, parent.profile.name, {}, on_screen)
    note = f"corrected by {name} from candidate {parent_id} ({parent.id}): {correction.reason}"
    samples = fresh_samples(revised.profile, count, seed, sigma, revised.sample,
                            0 if sample is None else sample.sample.seed)
    provenance = {
        "kind": KIND, "source": note, "from": list(parent.profile.provenance.get("from", [])),
        "parent": {"store_id": parent_id, "key": parent.id, "name": parent.profile.name},
        "reviewer": name, "at": created, "reason": correction.reason,
        # the machine form (12/0), as rows stored before people's numbering hold it
        "edited_sample": None if revised.sample is None or sample is None else sample.target.key,
        "seed": seed, "sigma_divisor": sigma,
    }
    return (parent_id, _root(tx, parent_id), None if sample is None else sample.id, created,
            correction.reason, dumps(correction.as_dict(), None),
            dumps(changes_to_list(revised.changes), None),
            dumps(ranges_to_dict(revised.profile.faps), None),
            dumps(trace_to_dict(revision_trace(parent.trace, revised.changes, note)), None),
            dumps(provenance, None), seed, sigma,
            dumps([s.as_dict() for s in samples], None))


def _root(tx: Tx, candidate_id: int) -> int:
    """The rules' candidate that ``candidate_id``'s chain of revisions starts from."""
    row = tx.execute("SELECT r.root_id FROM candidates c JOIN revisions r ON r.id = c.revision_id"
                     " WHERE c.id = ?", (candidate_id,)).fetchone()
    return candidate_id if row is None else int(row[0])


def _stored(tx: Tx, uid: str, name: str, parent_id: int,
            correction: Correction) -> CandidateRow | None:
    """The candidate of the revision stored under ``uid``, if any, after checking that it is the
    same revision being sent again."""
    found = tx.execute(
        "SELECT r.id, p.name, r.parent_id, r.correction FROM revisions r"
        " JOIN reviewers p ON p.id = r.reviewer_id WHERE r.uuid = ?", (uid,)).fetchone()
    if found is None:
        return None
    rid, who, parent, asked = found
    if (who, parent, asked) != (name, parent_id, dumps(correction.as_dict(), None)):
        raise StoreError(f"the revision id {uid} is already used by revision #{rid} ({who}'s of "
                         f"candidate {parent}); make a new UUID for every revision")
    return _candidate_of(tx, int(rid))


def _candidate_of(tx: Tx, revision_id: int) -> CandidateRow:
    found = tx.execute("SELECT id FROM candidates WHERE revision_id = ?", (revision_id,)).fetchone()
    if found is None:
        raise StoreError(f"{tx.location}: revision #{revision_id} has no candidate; run "
                         "`fapreview db check`")
    return candidate_rows(tx, parse_policy(None), ids=[int(found[0])])[0]


# ------------------------------------------------------------------------------------ reading


def lineages(tx: Tx, ids: Sequence[int]) -> dict[int, list[LineageRow]]:
    """Candidate id -> its lineage, root first (the rules' candidate, then each revision), for
    every id asked; an unknown id is refused. One query per generation of parents, so that the
    app's lineage line costs a query or two however many revisions the review holds."""
    steps: dict[int, LineageRow] = {}
    frontier = sorted({int(i) for i in ids})
    while frontier:
        where, args = tx.in_ids("c.id", frontier)
        found = [_step(r) for r in tx.rows(_STEPS + " WHERE 1 = 1" + where, args)]
        steps.update((step.candidate_id, step) for step in found)
        frontier = sorted({int(step.parent_id) for step in found} - set(steps))  # type: ignore[arg-type]
    walked: dict[int, tuple[int, list[LineageRow]]] = {}
    for cid in ids:
        chain, at = [], int(cid)
        while at in steps:
            chain.append(steps[at])
            at = int(steps[at].parent_id)  # type: ignore[arg-type]
        walked[int(cid)] = (at, chain[::-1])
    where, args = tx.in_ids("c.id", sorted({root for root, _ in walked.values()}))
    roots = {cid: LineageRow(cid, key, created) for cid, key, created in tx.rows(
        "SELECT c.id, c.key, q.created FROM candidates c JOIN requests q ON q.id = c.request_id"
        " WHERE 1 = 1" + where, args)}
    chains: dict[int, list[LineageRow]] = {}
    for cid, (root, chain) in walked.items():
        if root not in roots:
            raise UnknownTargetError(f"there is no candidate {cid} in {tx.location}")
        chains[cid] = [roots[root], *chain]
    return chains


def _step(r: Sequence[Any]) -> LineageRow:
    cid, key, rid, parent, who, created, reason, changes, asked, idx, seed, sigma, uid = r
    try:
        diff = changes_from_list(json.loads(changes))
        correction = json.loads(asked)
    except ValueError as err:
        raise StoreError(f"the stored revision #{rid} cannot be read: {err}") from None
    return LineageRow(int(cid), key, created, int(parent), int(rid), who, reason, diff, correction,
                      None if idx is None else Target(int(parent), int(idx)), int(seed),
                      float(sigma), uid)


def problems(tx: Tx) -> list[str]:
    """Where a revision and the candidate it made disagree (``fapreview db check``)."""
    out = [f"revision #{rid} has no candidate" for (rid,) in tx.rows(
        "SELECT r.id FROM revisions r WHERE NOT EXISTS"
        " (SELECT 1 FROM candidates c WHERE c.revision_id = r.id) ORDER BY r.id")]
    for rid, cid, same_faps, n, listed in tx.rows(
            "SELECT r.id, c.id, CASE WHEN c.faps = r.faps THEN 1 ELSE 0 END, c.n_samples,"
            " (SELECT count(*) FROM samples s WHERE s.candidate_id = c.id)"
            " FROM revisions r JOIN candidates c ON c.revision_id = r.id ORDER BY r.id"):
        if not same_faps:
            out.append(f"candidate {cid} does not hold the ranges of revision #{rid} that made it")
        if n != listed:
            out.append(f"candidate {cid} of revision #{rid} has {listed} samples, not {n}")
    return out


def lineage_dicts(chain: Sequence[LineageRow]) -> list[dict[str, Any]]:
    """A lineage as the export's provenance records it: the rules' candidate, then each
    correction (by whom, when, why, the FAP diff, the correction as asked, how its samples were
    drawn)."""
    out: list[dict[str, Any]] = []
    for step in chain:
        entry: dict[str, Any] = {"candidate": step.candidate_id, "key": step.key, "at": step.created}
        if not step.is_revision:
            entry["made_by"] = "the rules (the request's generation)"
        else:
            entry.update({
                "made_by": "a correction", "revision": step.revision_id, "parent": step.parent_id,
                "reviewer": step.reviewer, "reason": step.reason,
                "changes": changes_to_list(step.changes), "correction": dict(step.correction),
                # the machine form (12/0), as exports made before people's numbering hold it
                "on_sample": None if step.on_sample is None else step.on_sample.key,
                "seed": step.seed, "sigma_divisor": step.sigma_divisor})
        out.append(entry)
    return out
