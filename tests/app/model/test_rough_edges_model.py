"""Rough edges found in use, in the controller (Qt absent, the real store): a request generated
twice, comments that belong to the sample they were typed on, one numbering for people, the
policy's reading beside a status, and the faces as Xface shows them."""

from __future__ import annotations

import pytest

from fapreview.app.model.ports import AlreadyStoredError
from fapreview.core.generate import Options, Request
from fapreview.core.review_terms import Target


def test_generating_the_same_request_twice_stores_nothing_and_names_the_first(controller, store):
    c = controller
    first = c.targets[0]
    c.go(5)
    with pytest.raises(AlreadyStoredError) as info:
        c.generate(Request("suspicious", options=Options(samples=3)))
    assert "already stored as request 1 (4 candidates, by rev at" in str(info.value)
    assert "--" not in str(info.value)
    assert info.value.target == first
    assert info.value.candidate_ids == tuple(i.id for i in c.items)
    assert len(c.items) == 4 and len(store.store.candidates()) == 4  # no silent duplicate
    assert c.position == 5  # nothing moved
    new = c.generate(Request("suspicious", options=Options(samples=3, seed=1)))
    assert len(new) == 4 and len(c.items) == 8


def test_a_comment_belongs_to_the_sample_it_was_typed_on(controller, store):
    c = controller
    one, two = c.targets[0], c.targets[1]
    c.comments.set_draft(one, "brows too high")
    c.go(1)
    assert c.comments.draft(c.current_target) == ""  # the field shows the draft of sample 2
    c.judge("reject")                                 # sample 2: no comment
    c.go_to(one)
    assert c.comments.draft(one) == "brows too high"
    c.judge("approve")                                # sample 1: its own comment
    rows = {(r.target.candidate_id, r.target.sample_index): r.comment
            for r in store.store.history(reviewer="rev")}
    assert rows == {one: "brows too high", two: None}
    assert c.comments.draft(one) == ""


def test_undo_gives_the_comment_back_and_past_comments_are_shown(controller):
    c = controller
    one = c.targets[0]
    c.comments.set_draft(one, "convincing")
    c.judge("approve")
    assert c.position == 1 and "Latest comment: rev (approve, sample 1): convincing" in c.header()
    c.go_to(one)
    assert "Latest comment: rev (approve, sample 1): convincing" in c.header()
    assert "rev (approve, sample 1): convincing" in c.wording.header_tooltip()
    assert c.undo() == one
    assert c.comments.draft(one) == "convincing"  # back in the field, ready to judge again
    assert "Latest comment" not in c.header()  # the undone verdict's comment is no latest one
    assert "rev (approve, undone, sample 1): convincing" in c.wording.header_tooltip()
    c.judge("reject")
    tip = c.wording.header_tooltip()
    assert tip.index("rev (approve, undone, sample 1): convincing") < tip.index(
        "rev (reject, sample 1): convincing")


def test_people_count_samples_from_one_and_never_see_database_ids(controller):
    c = controller
    cand = c.items[1]
    assert c.describe(Target(cand.id, 0)) == f"suspicious · {cand.key}, sample 1"
    assert c.describe(Target(cand.id, 2)) == f"suspicious · {cand.key}, sample 3"
    c.go_to(Target(cand.id, 2))
    assert "sample 3 of 3" in c.wording.describe_current()


def test_the_status_says_why(controller):
    c = controller
    c.set_lead_view(True)  # the candidate's status shows before its third sample is judged
    cand = c.items[0]
    c.judge("reject", target=Target(cand.id, 0))
    c.judge("approve", target=Target(cand.id, 1))
    assert c.status(Target(cand.id)).status == "approved"
    assert c.wording.status_reason(Target(cand.id)) == (
        "approved: sample 2 approved by rev (majority); sample 1 rejected by rev")
    c.go_to(Target(cand.id, 2))
    assert "— pending: no verdict on it or on its candidate as a whole (" in c.wording.describe_current()
    c.go_to(Target(cand.id, 1))
    assert "— approved: approved by rev (majority) (" in c.wording.describe_current()


def test_faces_as_xface_shows_them(controller):
    c = controller
    c.generate(Request("depressed", options=Options(samples=1)))
    target = c.current_target
    values = c.plan.sample_values(target)
    assert 5 in values and 52 not in values
    plain = c.plan.key_for(target)
    assert plain.sample_id == target  # the store caches the stored sample's face
    c.set_player("xface")
    shown = c.plan.key_for(target)
    assert dict(shown.values) == {**values, 52: values[5]}
    assert shown.sample_id is None  # never cached as the stored sample's face
    assert "As Xface shows it: FAP 52 from 5" in c.header()
    c.set_player("generic")
    assert c.plan.key_for(target) == plain
