"""Rule sets kept in a review (``migrations/0007``): the lead stores a fitted set once, by name
and digest, and every machine of the panel offers it in the request form; a request made with a
set that the review does not hold yet stores it in the same transaction.

A name may hold several sets (a new fit under the same name); the name alone means the latest.
A stored body is read back by the core's reader, so a set reads the same from a file and from a
review.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..core.errors import FapreviewError, UnknownTargetError
from ..core.ruleset import BUILT_IN, RuleSet, parse_rule_set
from .engine.base import Tx
from .errors import StoreError
from .verdicts import reviewer_id

_COLUMNS = ("SELECT r.id, r.name, r.digest, r.body, r.created, p.name FROM rule_sets r"
            " JOIN reviewers p ON p.id = r.created_by")


@dataclass(frozen=True)
class RuleSetRow:
    """A stored rule set: its row, name and digest, who stored it and when, and the set."""

    id: int
    name: str
    digest: str
    created: str
    created_by: str
    rule_set: RuleSet


def _row(r: Sequence[Any]) -> RuleSetRow:
    rid, name, digest, body, created, who = r
    try:
        found = parse_rule_set(body, f"the stored rule set #{rid} ({name})")
    except FapreviewError as err:
        raise StoreError(str(err)) from None
    if found.digest != digest:
        raise StoreError(f"the stored rule set #{rid} ({name}) does not hold what its digest "
                         "says; run `fapreview db check`")
    return RuleSetRow(int(rid), name, digest, created, who, found)


def add(tx: Tx, rule_set: RuleSet, name: str, created: str) -> RuleSetRow:
    """Store ``rule_set`` for ``name`` (a reviewer), or give back the row that holds it already
    (the same name and digest); a built-in set's name is refused, since it means that set."""
    if rule_set.name in BUILT_IN and not rule_set.generates_as(BUILT_IN[rule_set.name]):
        raise StoreError(f"{rule_set.name!r} is the name of a built-in rule set; store this one "
                         "under another name")
    where = (_COLUMNS + " WHERE r.name = ? AND r.digest = ?", (rule_set.name, rule_set.digest))
    found = tx.rows(*where)
    if not found:  # stored by another connection meanwhile: that row is this set
        tx.execute("INSERT INTO rule_sets (name, digest, body, created, created_by)"
                   " VALUES (?, ?, ?, ?, ?) ON CONFLICT (name, digest) DO NOTHING",
                   (rule_set.name, rule_set.digest, rule_set.text(), created,
                    reviewer_id(tx, name)))
        found = tx.rows(*where)
    return _row(found[0])


def rows(tx: Tx) -> list[RuleSetRow]:
    """Every stored set, oldest first."""
    return [_row(r) for r in tx.rows(_COLUMNS + " ORDER BY r.id")]


def named(tx: Tx, name: str) -> RuleSetRow:
    """The latest set stored under ``name``, or one whose digest starts with ``name`` (at least
    8 hex digits); refused, with what the review holds, when there is none."""
    found = tx.rows(_COLUMNS + " WHERE r.name = ? ORDER BY r.id DESC", (name,))
    if not found and len(name) >= 8 and all(c in "0123456789abcdef" for c in name):
        found = [r for r in tx.rows(_COLUMNS + " ORDER BY r.id DESC") if r[2].startswith(name)]
    if not found:
        held = sorted({r[0] for r in tx.rows("SELECT name FROM rule_sets")})
        raise UnknownTargetError(
            f"{tx.location} holds no rule set called {name!r}; it holds "
            f"{', '.join(held) or 'none'} (and the built-in {', '.join(BUILT_IN)})")
    return _row(found[0])
