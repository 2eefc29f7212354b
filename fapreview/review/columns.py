"""How the core's typed objects sit in the store's tables, both ways: a :class:`Result` written as
rows (:func:`insert_result`) and rows read back as a :class:`RequestRow` and a :class:`Candidate`.

The only place in the store where JSON appears: the JSON columns hold canonical compact JSON in
the shape of :mod:`fapreview.core.jsonio` (the same part readers and writers), so a stored
candidate and a candidates file cannot drift apart, and what the earlier store wrote still reads.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import MappingProxyType
from typing import Any

from ..core.datafile import dumps, loads
from ..core.errors import FapreviewError
from ..core.generate import Candidate, Result, Sample
from ..core.jsonio import trace_from_dict, trace_to_dict
from ..core.profile import ranges_to_dict
from ..core.stored import read_profile, read_request, read_values
from .engine.base import Tx
from .errors import StoreError
from .records import RequestRow

#: The columns of ``requests`` that :func:`request_row` reads, in its order (``p`` is the
#: reviewer who asked).
REQUEST_COLUMNS = ("q.id, q.created, p.name, q.activation, q.evaluation, q.lexicon_sha256,"
                   " q.library_sha256, q.request, q.context")


# ------------------------------------------------------------------------------------ writing


def check_result(result: Result) -> None:
    """Refuse, before anything is written, a result the tables cannot hold: each candidate has an
    id, a pair of one or two emotions and one profile index per emotion (the columns pair_a1,
    pair_a2, k and l). The profiles themselves were checked when the core built them."""
    if not isinstance(result, Result):
        raise StoreError(f"the store takes the core's Result, not a {type(result).__name__}; "
                         "a candidates file becomes one with fapreview.core.jsonio.read_result")
    for position, c in enumerate(result.candidates):
        if not c.id:
            raise StoreError(f"candidate {position} of the result has no id")
        if not (1 <= len(c.pair) <= 2 and all(isinstance(a, str) and a for a in c.pair)):
            raise StoreError(f"candidate {c.id!r} needs a pair of one or two emotion names, "
                             f"not {c.pair!r}")
        if len(c.profiles) != len(c.pair):
            raise StoreError(f"candidate {c.id!r} needs profiles: one index per emotion of its pair "
                             f"{c.pair!r}, not {c.profiles!r}")


def insert_result(tx: Tx, result: Result, reviewer_id: int, created: str) -> int:
    """Write a checked result (:func:`check_result`) as one request row with its candidates and
    samples; the new request's id."""
    request = result.request
    activation, evaluation = request.activation, request.evaluation
    if activation is None:  # a word's point comes from the lexicon: record the point actually used
        activation, evaluation = (_number(result.context.get(axis)) for axis in ("activation", "evaluation"))
    pair = request.pair or (None, None)
    request_id = tx.insert(
        "INSERT INTO requests (created, created_by, term, activation, evaluation, pair_a1, pair_a2,"
        " options, lexicon_sha256, library_sha256, request, context)"
        " VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        (created, reviewer_id, request.term, activation, evaluation, pair[0], pair[1],
         dumps(request.options.as_dict(), None), result.lexicon_digest or None,
         result.library_digest or None, dumps(request.as_dict(), None),
         dumps(dict(result.context), None)),
    )
    for c in result.candidates:
        pair_a1, pair_a2 = (*c.pair, None)[:2]
        k, l = (*c.profiles, None)[:2]
        candidate_id = tx.insert(
            "INSERT INTO candidates (request_id, key, name, pair_a1, pair_a2, k, l, faps, trace,"
            " provenance, n_samples) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
            (request_id, c.id, c.profile.name, pair_a1, pair_a2, k, l,
             dumps(ranges_to_dict(c.profile.faps), None), dumps(trace_to_dict(c.trace), None),
             dumps(dict(c.profile.provenance), None), len(c.samples)),
        )
        tx.executemany(
            "INSERT INTO samples (candidate_id, idx, seed, fap_values) VALUES (?, ?, ?, ?)",
            [(candidate_id, i, s.seed, dumps(s.as_dict()["values"], None))
             for i, s in enumerate(c.samples)],
        )
    return request_id


def _number(value: Any) -> float | None:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


# ------------------------------------------------------------------------------------ reading
#
# Rows are read leniently (fapreview.core.stored): what an earlier fapreview stored beyond
# today's input bounds stays readable, with notes that say so; only data of the wrong shape is
# refused, with a message that names the row.


def column(text: Any, what: str) -> Any:
    """A JSON column's value, read by the core's parser (no duplicate keys, NaN or runaway
    nesting gets in unnoticed); ``what`` names the row in the message."""
    if not isinstance(text, str):
        raise StoreError(f"{what} holds {type(text).__name__} where JSON text was written")
    return loads(text, what, StoreError)


def request_row(r: Sequence[Any]) -> RequestRow:
    """A row of :data:`REQUEST_COLUMNS` as the typed request it stores, with notes when it is
    outside today's bounds."""
    rid = r[0]
    try:
        request, notes = read_request(column(r[7], f"request {rid}"), f"request {rid}")
        context = column(r[8], f"the context of request {rid}")
        if not isinstance(context, dict):
            raise StoreError(f"its context is {type(context).__name__}, not an object")
    except (FapreviewError, ValueError) as err:
        raise StoreError(f"the stored request {rid} cannot be read: {err}") from None
    return RequestRow(rid, r[1], r[2], request, r[3], r[4], MappingProxyType(context), r[5], r[6],
                      notes)


def sample_of(seed: int, values: str, what: str) -> tuple[Sample, tuple[str, ...]]:
    """A stored sample (its seed and its ``fap_values`` column) as the core's sample, and notes
    on values beyond today's bound (kept as stored); ``what`` names it (``sample 12/1``, from 1)."""
    try:
        found, notes = read_values(column(values, what), what)
    except FapreviewError as err:
        raise StoreError(f"the stored {what} cannot be read: {err}") from None
    return Sample(seed, found), notes


def candidate_of(cid: int, key: str, name: str | None, pair: tuple[str, ...],
                 profiles: tuple[int, ...], faps: str, trace: str, provenance: str,
                 samples: tuple[Sample, ...]) -> tuple[Candidate, tuple[str, ...]]:
    """A stored candidate (its identity and JSON columns) as the core's candidate, and the notes
    on what of it is outside today's bounds; the profile is checked again by the core, as when it
    was first built, and read as stored when only today's bounds refuse it."""
    what = f"the stored candidate {cid} ({key})"
    try:
        profile, notes = read_profile(name or key, column(faps, what), column(provenance, what),
                                      f"candidate {cid} ({key})")
        return Candidate(key, pair, profiles, profile, trace_from_dict(column(trace, what)),
                         samples), notes
    except (FapreviewError, KeyError, TypeError, ValueError, IndexError) as err:
        raise StoreError(f"{what} cannot be read: {err}") from None
