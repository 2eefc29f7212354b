"""Whether a generation request is already stored: the same word or point, pair and options (the
stored request's canonical JSON) made from the same lexicon and library (their digests). Such a
request would store the same candidates with the same seeds again, and a reviewer would judge
every face twice without knowing it, so :meth:`Store.add_result_once` refuses it and names the
stored one instead."""

from __future__ import annotations

from ..core.datafile import dumps
from ..core.generate import Result
from .engine.base import Tx
from .errors import DuplicateRequestError

_SAME_SQL = (
    "SELECT q.id, q.created, p.name, (SELECT count(*) FROM candidates c WHERE c.request_id = q.id)"
    " FROM requests q JOIN reviewers p ON p.id = q.created_by"
    " WHERE q.request = ? AND coalesce(q.lexicon_sha256, '') = ?"
    " AND coalesce(q.library_sha256, '') = ? ORDER BY q.id LIMIT 1"
)


def same_request(tx: Tx, result: Result) -> tuple[int, str, str, int] | None:
    """(id, when, by whom, how many candidates) of the stored request identical to
    ``result``'s, or None."""
    found = tx.rows(_SAME_SQL, (dumps(result.request.as_dict(), None),
                                result.lexicon_digest or "", result.library_digest or ""))
    return tuple(found[0]) if found else None


def refuse_duplicate(tx: Tx, result: Result) -> None:
    """Raise :class:`DuplicateRequestError` when ``result``'s request is stored already."""
    found = same_request(tx, result)
    if found is not None:
        request_id, created, who, n = found
        raise DuplicateRequestError(
            f"{result.request.label.text}: this request is already stored as request {request_id} "
            f"({n} candidates, by {who} at {created}), with the same word or point, pair, options, "
            "lexicon and library, so its samples would be the same; review that one, or change "
            "the options (another seed draws other samples)", request_id).answered_by("seed")
