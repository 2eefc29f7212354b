"""The approval policies, on tallies and through the store."""

from __future__ import annotations

import pytest

from review_helpers import make_result
from fapreview.review.errors import PolicyError
from fapreview.review.policies import parse_policy
from fapreview.review.policy import (AtLeast, Majority, Tally, Unanimous, effective_sample_status,
                                     profile_status)
from fapreview.review.store import Store


@pytest.mark.parametrize(
    ("tally", "majority", "unanimous", "at_least_2"),
    [
        (Tally(0, 0, 0), "pending", "pending", "pending"),
        (Tally(0, 0, 3), "pending", "pending", "pending"),
        (Tally(1, 0, 0), "approved", "approved", "pending"),
        (Tally(1, 1, 0), "rejected", "rejected", "rejected"),
        (Tally(2, 1, 0), "approved", "rejected", "approved"),
        (Tally(2, 0, 5), "approved", "approved", "approved"),
        (Tally(0, 1, 0), "rejected", "rejected", "rejected"),
        (Tally(3, 4, 0), "rejected", "rejected", "approved"),
    ],
)
def test_policies_on_tallies(tally: Tally, majority: str, unanimous: str, at_least_2: str) -> None:
    assert Majority().status(tally) == majority
    assert Unanimous().status(tally) == unanimous
    assert AtLeast(2).status(tally) == at_least_2


def test_parse_policy() -> None:
    assert parse_policy(None) == Majority() == parse_policy("majority")
    assert parse_policy("Unanimous") == Unanimous()
    assert parse_policy("at-least-3") == AtLeast(3) == parse_policy("at-least:3")
    for bad in ("most", "at-least-0", "at-least-x"):
        with pytest.raises(PolicyError):
            parse_policy(bad)


def test_sample_and_profile_rules() -> None:
    assert effective_sample_status("pending", "approved") == "approved"
    assert effective_sample_status("rejected", "approved") == "rejected"
    assert effective_sample_status("approved", "rejected") == "approved"
    assert profile_status("pending", 1) == "approved"
    assert profile_status("pending", 0) == "pending"
    assert profile_status("rejected", 2) == "rejected"


def test_policy_changes_the_listing_not_the_record(store: Store) -> None:
    store.add_result(make_result(candidates=2), "anna")
    store.record_verdict("anna", "1", "approve")
    store.record_verdict("bob", "1", "approve")
    store.record_verdict("carl", "1", "reject")
    store.record_verdict("anna", "2", "approve")
    by = {p: [r.status for r in store.candidates(policy=p)]
          for p in ("majority", "unanimous", "at-least-2")}
    assert by == {"majority": ["approved", "approved"], "unanimous": ["rejected", "approved"],
                  "at-least-2": ["approved", "pending"]}
