"""A verdict sent again is stored once: each verdict carries a UUID its client made, unique in the
log, so that a client which lost its connection before the acknowledgement may simply send the
same verdict again (on either engine)."""

from __future__ import annotations

import uuid

import pytest

from review_helpers import make_result
from fapreview.core.errors import UnknownTargetError
from fapreview.review.errors import StoreError
from fapreview.review.store import Store


def test_a_verdict_sent_twice_is_stored_once(store: Store) -> None:
    store.add_result(make_result(), "anna")
    made = uuid.uuid4()
    first = store.record_verdict("anna", "1/2", "reject", "too strong", 3.5, uuid=made)
    again = store.record_verdict("anna", "1/2", "reject", "too strong", 3.5, uuid=str(made).upper())
    assert again == first and first.uuid == str(made)
    assert [v.id for v in store.history()] == [first.id]
    assert store.candidate(1).samples[1].tally.rejections == 1  # counted once
    later = store.record_verdict("anna", "1/2", "approve")  # a new verdict: a new UUID
    assert later.uuid not in (None, first.uuid) and later.supersedes == first.id
    assert store.check().ok


def test_an_undo_sent_twice_undoes_once(store: Store) -> None:
    store.add_result(make_result(), "anna")
    store.record_verdict("anna", "1", "approve")
    store.record_verdict("anna", "2", "reject")
    made = uuid.uuid4()
    first = store.undo("anna", uuid=made)
    assert first is not None and first.target.candidate_id == 2
    assert store.undo("anna", uuid=made) == first
    assert store.status("1") == "approved" and len(store.history()) == 3


def test_a_uuid_is_one_verdict_only(store: Store) -> None:
    store.add_result(make_result(), "anna")
    made = uuid.uuid4()
    store.record_verdict("anna", "1", "approve", uuid=made)
    for other in (("anna", "1", "reject"), ("anna", "2", "approve"), ("bob", "1", "approve")):
        with pytest.raises(StoreError, match="already used by verdict #1"):
            store.record_verdict(*other, uuid=made)
    with pytest.raises(StoreError, match="already used"):
        store.undo("anna", uuid=made)
    with pytest.raises(StoreError, match="is not a UUID"):
        store.record_verdict("anna", "1", "approve", uuid="not-a-uuid")
    with pytest.raises(StoreError, match="NUL"):
        store.record_verdict("anna", "1", "approve", comment="a\x00b")
    assert len(store.history()) == 1


def test_the_first_verdict_of_a_new_reviewer_and_bad_targets(store: Store) -> None:
    """The slow path behind the one-statement verdict: a reviewer not registered yet, a target
    that does not exist, a sample of another candidate."""
    store.add_result(make_result(candidates=2, samples=1), "anna")
    assert "zoe" not in store.reviewers()
    row = store.record_verdict("zoe", "2/1", "skip")
    assert row.reviewer == "zoe" and "zoe" in store.reviewers() and row.supersedes is None
    with pytest.raises(UnknownTargetError, match="no sample 4"):
        store.record_verdict("zoe", "2/4", "skip")
    with pytest.raises(UnknownTargetError, match="no candidate 7"):
        store.record_verdict("zoe", "7", "skip")
    assert [v.id for v in store.history()] == [row.id]


def test_a_reading_store_refuses_a_verdict(target) -> None:
    Store.open(target).close()
    with Store.open(target, readonly=True) as reader:
        with pytest.raises(StoreError, match="read-only"):
            reader.record_verdict("anna", "1", "approve")
