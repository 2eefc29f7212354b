"""The store's side of the correction memory (:mod:`fapreview.core.memory`): the corrected
profiles the panel approved for a request's word, or for a point near its point, found in the
transaction that stores the request, so that the request's candidates include them."""

from __future__ import annotations

from ..core.generate import Result
from ..core.memory import Remembered, near, offer
from .engine.base import Tx
from .policy import Policy
from .queries import candidate_rows, details


def with_remembered(tx: Tx, result: Result, policy: Policy) -> Result:
    """``result`` with the approved revisions (under ``policy``) of the same word or a near
    point offered as further candidates."""
    term = result.request.term
    a, e = result.context.get("activation"), result.context.get("evaluation")
    if not isinstance(a, (int, float)) or not isinstance(e, (int, float)):
        return result
    found = [cid for cid, stored_term, sa, se in tx.rows(
        "SELECT c.id, q.term, q.activation, q.evaluation FROM candidates c"
        " JOIN requests q ON q.id = c.request_id WHERE c.revision_id IS NOT NULL ORDER BY c.id")
        if near(term, (float(a), float(e)), stored_term, (sa, se))]
    if not found:
        return result
    approved = [r.id for r in candidate_rows(tx, policy, ids=found) if r.status == "approved"]
    if not approved:
        return result
    return offer(result, [Remembered(d.row.id, d.request.label, d.candidate)
                          for d in details(tx, policy, approved)])
