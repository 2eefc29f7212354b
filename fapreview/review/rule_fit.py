"""The store's side of ``fapreview rules fit``: every profile the panel approved, as the fit reads
it (:class:`~fapreview.core.fit_model.Example`), and the fit itself (:func:`fit_store`).

An approved candidate is a rules' candidate the panel took as it was, or a revision: a corrected
profile, whose chain of corrections starts at the rules' candidate of its request. Either way the
rules' inputs (the archetype ranges, per FAP) are in that first candidate's trace, the geometry
(the point, the archetypes' activations, t) in its request's context, and the approved ranges in
the candidate itself. A profile the correction memory offered (:mod:`fapreview.core.memory`)
is traced back to the rules' candidate it was first corrected from; offered and approved
unchanged, it is the panel's earlier profile once more, and counts once.

Each profile weighs as the panel approved it: its net votes (approvals less rejections, on the
candidate and its samples, at least 1), times twice its smoothed recognition rate when a study
tested it ((hits + 1) / (answers + 2): 1 for a face recognised half the time, as an untested
one counts).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ..core.errors import FapreviewError
from ..core.fit import FitError
from ..core.fit_model import Example, geometry, trace_inputs
from ..core.fit_run import Fit, fit_all
from ..core.memory import KIND as REMEMBERED
from ..core.profile import Range
from ..core.ruleset import NAMES
from ..core.stored import read_profile
from .columns import column, request_row
from .engine.base import Tx
from .policies import parse_policy
from .policy import Policy
from .queries import REQUEST_SQL
from .records import LineageRow, RequestRow
from .revisions import lineages
from .store import Store
from .study.records import Figures
#: How far back a chain of remembered profiles is followed (each offer is a new request).
_DEPTH = 20


@dataclass(frozen=True)
class Collected:
    """What the fit reads from a review: the examples, the rules' ranges each one's correction
    started from, and each approved candidate it leaves out, with why."""

    approved: int
    examples: tuple[Example, ...]
    bases: tuple[Mapping[int, Range], ...]
    skipped: tuple[str, ...]


def weight(votes: int, figures: Sequence[Figures]) -> float:
    """How much one approved profile counts (the module's docstring says why so): ``votes``,
    its net approvals on the candidate and its samples; ``figures``, what studies found of
    either."""
    tested = [f for f in figures if f.recognised is not None and f.blind_answers]
    if not tested:
        return float(max(votes, 1))
    hits = sum((f.recognised or 0.0) * f.blind_answers for f in tested)
    answers = sum(f.blind_answers for f in tested)
    return max(votes, 1) * 2.0 * (hits + 1.0) / (answers + 2.0)


@dataclass(frozen=True)
class _Stored:
    """A candidate as the fit reads it: its request, pair, ranges and provenance, and (for a
    chain's first candidate) the rules' inputs of its trace."""

    request_id: int
    pair: tuple[str, ...]
    faps: Mapping[int, Range]
    provenance: Mapping[str, Any]
    inputs: Mapping[int, tuple[Range | None, Range | None]] | None
    #: Why its trace cannot be read, when it cannot.
    problem: str = ""


class _Snapshot:
    """What a collection reads, in one transaction and narrowly: the approved candidates'
    ranges and votes, their lineages, their chains' first candidates with traces, the requests
    (the store's own :meth:`~fapreview.review.store.Store.candidate_details` reads samples,
    histories and whole traces too, five times slower for a thousand profiles)."""

    def __init__(self, tx: Tx, approved: Sequence[int]) -> None:
        self.tx = tx
        self.candidates: dict[int, _Stored] = {}
        self.chains: dict[int, list[LineageRow]] = {}
        self.requests: dict[int, RequestRow] = {}
        self.load(approved, traces=False)
        self.load([self.chains[i][0].candidate_id for i in approved], traces=True)
        where, args = tx.in_ids("candidate_id", list(approved))
        self.votes = {int(cid): int(n) for cid, n in tx.rows(
            "SELECT candidate_id, sum(approvals) - sum(rejections) FROM tallies WHERE 1 = 1"
            + where + " GROUP BY candidate_id", args)}
        self.approving: dict[int, list[int]] = {}
        for cid, vid in tx.rows("SELECT candidate_id, verdict_id FROM current_verdicts"
                                " WHERE verdict = 'approve'" + where + " ORDER BY verdict_id",
                                args):
            self.approving.setdefault(int(cid), []).append(int(vid))

    def load(self, ids: Sequence[int], traces: bool) -> None:
        """Read the candidates ``ids`` (with their traces' inputs when ``traces``)."""
        wanted = sorted({int(i) for i in ids} - {i for i, c in self.candidates.items()
                                                  if c.inputs is not None or not traces})
        if not wanted:
            return
        self.chains.update(lineages(self.tx, [i for i in wanted if i not in self.chains]))
        where, args = self.tx.in_ids("id", wanted)
        trace = "trace" if traces else "NULL"
        for cid, rid, p1, p2, faps, prov, raw in self.tx.rows(
                f"SELECT id, request_id, pair_a1, pair_a2, faps, provenance, {trace}"
                " FROM candidates WHERE 1 = 1" + where, args):
            what = f"candidate {cid}"
            profile, _ = read_profile(what, column(faps, what), column(prov, what))
            inputs, problem = (None, "") if raw is None else _inputs(column(raw, what))
            self.candidates[int(cid)] = _Stored(int(rid), (p1,) if p2 is None else (p1, p2),
                                                dict(profile.faps), profile.provenance, inputs,
                                                problem)
        wanted_requests = sorted({c.request_id for c in self.candidates.values()}
                                 - set(self.requests))
        where, args = self.tx.in_ids("q.id", wanted_requests)
        for r in self.tx.rows(REQUEST_SQL + " WHERE 1 = 1" + where, args):
            self.requests[int(r[0])] = request_row(r)

    def origin(self, candidate_id: int) -> tuple[int, int]:
        """(the first candidate of ``candidate_id``'s chain, the rules' candidate behind it):
        the same one unless the chain starts at a profile the memory offered."""
        first = rules = self.chains[candidate_id][0].candidate_id
        for _ in range(_DEPTH):
            prov = self.candidates[rules].provenance
            if prov.get("kind") != REMEMBERED:
                return first, rules
            earlier = int(prov["remembered"]["candidate"])
            self.load([earlier], traces=False)
            rules = self.chains[earlier][0].candidate_id
            self.load([rules], traces=True)
        raise ValueError(f"it was offered by the correction memory more than {_DEPTH} times over")


def _inputs(raw: Any) -> tuple[dict[int, tuple[Range | None, Range | None]], str]:
    """A trace's inputs, or none and why (its candidate is skipped, saying so)."""
    try:
        return trace_inputs(raw), ""
    except ValueError as err:
        return {}, str(err)


def collect(store: Store, policy: Policy | str | None = None) -> Collected:
    """Every candidate approved under ``policy`` (default majority) as an example, or skipped."""
    rule = parse_policy(policy)
    approved = [r.id for r in store.candidates(status="approved", policy=rule)]
    found = store.studies.figures(approved)
    figures = {cid: [f for t, f in found.items() if t.candidate_id == cid] for cid in approved}

    def read(tx: Tx) -> Collected:
        snapshot = _Snapshot(tx, approved)
        examples, bases, skipped = [], [], []
        for cid in approved:
            try:
                example, base = _example(snapshot, cid, figures[cid])
            except (ValueError, KeyError, TypeError, FapreviewError) as err:
                skipped.append(f"candidate {cid}: {err}")
                continue
            examples.append(example)
            bases.append(base)
        return Collected(len(approved), tuple(examples), tuple(bases), tuple(skipped))

    return store.db.read(read)


def _example(snapshot: _Snapshot, cid: int, figures: Sequence[Figures]
             ) -> tuple[Example, Mapping[int, Range]]:
    mine, chain = snapshot.candidates[cid], snapshot.chains[cid]
    first, rules = snapshot.origin(cid)
    if not chain[-1].is_revision and first != rules:
        earlier = snapshot.candidates[first].provenance["remembered"]["candidate"]
        raise ValueError("offered by the correction memory and approved unchanged: the panel's "
                         f"profile counts once, as candidate {earlier}")
    inputs = snapshot.candidates[rules].inputs
    if snapshot.candidates[rules].problem:
        raise ValueError(f"the trace of its rules' candidate {rules} cannot be read: "
                         f"{snapshot.candidates[rules].problem}")
    if not inputs:
        raise ValueError("its rules' candidate records no inputs in its trace (a candidates file "
                         "made by hand, or made before traces held them)")
    request = snapshot.requests[mine.request_id]
    pair, a_i, anchors, t = geometry(request.context, request.request.options.rule_set)
    if snapshot.candidates[first].pair != pair:
        raise ValueError(f"its profile is of the pair {'+'.join(snapshot.candidates[first].pair)}"
                         f", its request's of {'+'.join(pair)}")
    example = Example(
        f"candidate {cid}", mine.request_id, cid, pair, a_i, anchors, t, inputs,
        dict(mine.faps), weight(snapshot.votes.get(cid, 0), figures), request.label,
        chain[-1].revision_id, tuple(snapshot.approving.get(cid, ())), first)
    return example, dict(snapshot.candidates[first].faps)


def fit_store(store: Store, name: str, policy: Policy | str | None = None,
              per_pair: bool = False, held_out: bool = True) -> tuple[Fit, Collected]:
    """The rule set ``name`` fitted to what ``store``'s panel approved under ``policy``, and
    what it was fitted to; nothing to fit is a :class:`~fapreview.core.fit.FitError` that says
    why and that every parameter is unconstrained."""
    rule = parse_policy(policy)
    found = collect(store, rule)
    if not found.examples:
        why = (f"{found.approved} approved, none usable ({found.skipped[0]}"
               f"{' ...' if len(found.skipped) > 1 else ''})" if found.approved
               else "nothing is approved")
        raise FitError(f"{store.location}: nothing to fit under the {rule.name} policy ({why}): "
                       f"every parameter is unconstrained ({', '.join(NAMES)}); no rule set "
                       "was made")
    provenance = {
        "source": f"fitted by fapreview rules fit to {len(found.examples)} approved profiles of "
                  f"{store.location} ({rule.name} policy)",
        "store": store.location, "policy": rule.name, "per_pair": per_pair,
        "skipped": list(found.skipped)}
    return fit_all(found.examples, found.bases, name, provenance, per_pair, held_out), found
