"""``Store.statuses_since``: what changed since a mark, on both engines. Applied to what a reader
held, the changes always give the statuses a full read gives; a verdict committed late, below ids
already seen (two clients on a server), is still found; a mark of another reviewer or policy
starts over."""

from __future__ import annotations

import random

import pytest

from review_helpers import make_result, raw_connection
from fapreview.core.review_terms import Target
from fapreview.review.store import Store


def _apply(held: dict, changes) -> dict:
    return dict(changes.statuses) if changes.everything else {**held, **changes.statuses}


def test_nothing_changed_is_an_empty_answer(store: Store) -> None:
    store.add_result(make_result(candidates=3, samples=2), "anna")
    first = store.statuses_since(None, "anna")
    assert first.everything and [r.id for r in first.rows] == [1, 2, 3]
    assert first.added == (1, 2, 3) and dict(first.seeds) == {1: (0, 1), 2: (1000, 1001),
                                                              3: (2000, 2001)}
    assert len(first.statuses) == 9 and dict(first.statuses) == store.statuses("anna")
    again = store.statuses_since(first.mark, "anna")
    assert not again.everything and again.rows == () and dict(again.statuses) == {}


def test_a_verdict_touches_its_candidate_only(store: Store) -> None:
    store.add_result(make_result(candidates=3, samples=2), "anna")
    mark = store.statuses_since(None, "anna").mark
    store.record_verdict("bob", "2/2", "approve")
    changes = store.statuses_since(mark, "anna")
    assert [r.id for r in changes.rows] == [2] and changes.added == ()
    assert {str(t): (s.mine, s.status) for t, s in changes.statuses.items()} == {
        "2": (None, "approved"), "2/1": (None, "pending"), "2/2": (None, "approved")}
    store.add_result(make_result(candidates=1, samples=1), "anna")
    later = store.statuses_since(changes.mark, "anna")
    assert later.added == (4,) and dict(later.seeds) == {4: (0,)} and [r.id for r in later.rows] == [4]


@pytest.mark.parametrize("seed", [1, 2])
def test_changes_applied_always_equal_a_full_read(store: Store, seed: int) -> None:
    rng = random.Random(seed)
    store.add_result(make_result(candidates=4, samples=2), "anna")
    changes = store.statuses_since(None, "anna")
    held = _apply({}, changes)
    for step in range(40):
        what = rng.random()
        if what < 0.1:
            store.add_result(make_result(candidates=rng.randint(1, 3), samples=rng.randint(0, 2)), "anna")
        elif what < 0.2:
            store.undo(rng.choice(["anna", "bob"]))
        else:
            cid = rng.randint(1, len(store.candidates()))
            n = store.candidates()[cid - 1].n_samples
            target = f"{cid}/{rng.randrange(n) + 1}" if n and rng.random() < 0.6 else str(cid)
            store.record_verdict(rng.choice(["anna", "bob", "carl"]), target,
                                 rng.choice(["approve", "reject", "skip"]))
        if step % 3 == 0:
            changes = store.statuses_since(changes.mark, "anna")
            held = _apply(held, changes)
            assert held == store.statuses("anna"), f"step {step}"


def test_a_verdict_committed_below_ids_already_seen_is_found(store: Store) -> None:
    store.add_result(make_result(candidates=3, samples=0), "anna")
    store.record_verdict("anna", "1", "approve")  # id 1
    conn = raw_connection(store)
    mark_sql = "INSERT INTO verdicts (id, reviewer_id, candidate_id, action, verdict, created, uuid)" \
               " VALUES (?, 1, ?, 'verdict', 'approve', '2026-01-01T00:00:00.000Z', ?)"
    sql = mark_sql if store.engine == "sqlite" else mark_sql.replace("?", "%s")
    try:
        conn.execute(sql, (10, 3, "00000000-0000-4000-8000-00000000000a"))  # committed first
        mark = store.statuses_since(None, "anna").mark
        conn.execute(sql, (7, 2, "00000000-0000-4000-8000-000000000007"))  # committed late
    finally:
        conn.close()
    changes = store.statuses_since(mark, "anna")
    assert [r.id for r in changes.rows] == [2]
    assert changes.statuses[Target(2, None)].status == "approved"
    assert store.statuses_since(changes.mark, "anna").rows == ()  # and only once


def test_another_reviewer_or_policy_starts_over(store: Store) -> None:
    store.add_result(make_result(candidates=2, samples=1), "anna")
    store.record_verdict("anna", "1", "approve")
    mark = store.statuses_since(None, "anna").mark
    for changes in (store.statuses_since(mark, "bob"),
                    store.statuses_since(mark, "anna", "unanimous")):
        assert changes.everything and len(changes.statuses) == 4
    assert store.statuses_since(mark, "ANNA").rows == ()  # the same reviewer, by case
