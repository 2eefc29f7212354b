"""The policy's reading of a status (review.status_reasons), word for word, on both engines: the
candidate with one approved and one rejected sample says why it is approved."""

from __future__ import annotations

from review_helpers import make_result
from fapreview.review.policies import parse_policy
from fapreview.review.policy import Policy
from fapreview.review.status_reasons import reading
from fapreview.review.store import Store


def test_readings_word_for_word(store: Store) -> None:
    store.add_result(make_result(candidates=4, samples=2), "anna")
    for who, target, verdict in [
        ("anna", "1/2", "approve"), ("bob", "1/1", "reject"),          # mixed samples
        ("anna", "2", "approve"), ("bob", "2", "approve"), ("carl", "2", "reject"),
        ("bob", "2/1", "reject"),                                       # a sample against it
        ("anna", "3", "skip"),                                          # only a skip
    ]:
        store.record_verdict(who, target, verdict)  # type: ignore[arg-type]
    majority = parse_policy("majority")

    def read(candidate: int, sample: int | None, policy: Policy = majority) -> str:
        return reading(store.candidate(candidate, policy), sample, policy)

    assert read(1, None) == "approved: sample 2 approved by anna (majority); sample 1 rejected by bob"
    assert read(1, 1) == "approved: approved by anna (majority)"
    assert read(1, 0) == "rejected: rejected by bob (majority)"
    assert read(2, None) == "approved: approved by anna and bob, rejected by carl (majority)"
    assert read(2, 1) == ("approved: follows its candidate, approved by anna and bob, rejected by "
                          "carl (majority)")
    assert read(2, 0) == "rejected: rejected by bob (majority)"
    assert read(3, None) == ("pending: skipped by anna, which is not at least one approval and more "
                             "approvals than rejections (majority)")
    assert read(3, 0) == ("pending: on its candidate skipped by anna, which is not at least one "
                          "approval and more approvals than rejections (majority)")
    assert read(4, None) == "pending: no verdict yet"
    assert read(4, 1) == "pending: no verdict on it or on its candidate as a whole"
    unanimous = parse_policy("unanimous")
    assert read(2, None, unanimous) == "rejected: approved by anna and bob, rejected by carl (unanimous)"
    two = parse_policy("at-least-2")
    assert read(1, None, two) == ("pending: sample 1 rejected by bob (at-least-2)")
    assert read(1, 1, two) == ("pending: approved by anna, which is not at least 2 approvals "
                               "(at-least-2)")
    for policy in (majority, unanimous, two):  # each reading starts with the store's status
        for t, status in store.statuses(policy=policy).items():
            said = read(t.candidate_id, t.sample_index, policy)
            assert said.split(":")[0] == status.status, (t, said)


def test_an_identical_request_is_refused_and_named(store: Store, lexicon, library) -> None:
    from fapreview.core.generate import Options, Request, generate
    from fapreview.review.errors import DuplicateRequestError

    result = generate(Request("depressed", options=Options(samples=2)), lexicon, library)
    first = store.add_result_once(result, "anna")
    again = generate(Request("depressed", options=Options(samples=2)), lexicon, library)
    try:
        store.add_result_once(again, "bob")
    except DuplicateRequestError as err:
        assert err.request_id == first and "request 1 (4 candidates, by anna at" in str(err)
        assert err.remedies == ("seed",)
    else:
        raise AssertionError("an identical request was stored twice")
    assert [r.id for r in store.candidates()] == [1, 2, 3, 4]  # nothing more stored
    other = generate(Request("depressed", options=Options(samples=2, seed=1)), lexicon, library)
    assert store.add_result_once(other, "anna") == 2
    pair = generate(Request("depressed", pair=("sadness", "fear"), options=Options(samples=2)),
                    lexicon, library)
    assert store.add_result_once(pair, "anna") == 3  # a named pair is another request
    store.add_result(again, "anna")  # the plain call still stores what it is given
    assert len({r.request_id for r in store.candidates()}) == 4
