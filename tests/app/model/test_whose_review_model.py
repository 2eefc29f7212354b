"""Whose review the controller shows, Qt absent, over a real SQLite file: each reviewer's drafts
are theirs; the store reads as the reviewer (so what the window shows and exports is what the store
lets them see, whatever the window's own flags say); the lead view is a lead's, recorded; an undo
names its verdict, knows whether this window gave it, and refuses when another became the latest
meanwhile; the grid's verdicts may leave the selection where it is."""

from __future__ import annotations

from datetime import datetime, timezone

import pytest

from fapreview.app.model.undoing import PendingUndo, ago, undo_words
from fapreview.core.errors import FapreviewError
from fapreview.core.review_terms import Target


def test_drafts_are_each_reviewers_own(controller, store):
    c = controller  # rev, who stored the review's first request
    one = c.targets[0]
    c.comments.set_draft(one, "brows too high")
    c.set_reviewer("bob")
    assert c.comments.draft(one) == ""
    c.judge("reject", target=one)
    c.set_reviewer("rev")
    assert c.comments.draft(one) == "brows too high"
    c.judge("approve", target=one)
    rows = [(v.reviewer, v.comment) for v in store.store.history()]
    assert rows == [("bob", None), ("rev", "brows too high")]


def test_the_store_reads_as_the_reviewer_and_the_lead_view_is_the_leads(controller, store):
    c = controller
    first = c.targets[0]
    store.store.record_verdict("alice", first, "approve", "convincing")
    c.set_reviewer("bob")
    c.statuses.lead_view = True  # the window's flag alone shows nothing the store hides:
    c.reload()
    assert c.status(first).status == "pending"  # no tally of a face bob has not judged
    assert c.store.candidate_notes(first.candidate_id, [0, 1, 2]).comments == ()
    assert "nothing is approved" in c.store.export_preview("majority", False).text
    c.statuses.lead_view = False

    with pytest.raises(FapreviewError, match=r"first request \(rev\), and bob is not"):
        c.set_lead_view(True)
    assert not c.statuses.lead_view and store.store.lead_views() == []
    c.set_reviewer("rev")
    c.set_lead_view(True)
    assert c.status(first).status == "approved"
    assert "1 approved sample(s)" in c.store.export_preview("majority", False).text
    c.set_reviewer("bob")  # the lead's view is theirs: off, and recorded off
    assert not c.statuses.lead_view and c.status(first).status == "hidden"
    assert [(v.reviewer, v.shown) for v in store.store.lead_views()] == [("rev", True),
                                                                        ("rev", False)]


def test_an_undo_names_its_verdict_and_asks_for_one_of_elsewhere(controller, store):
    c = controller
    one, two = c.targets[0], c.targets[1]
    c.judge("approve", "fine", target=one)
    pending = c.undoing.pending()
    assert (pending.target, pending.verdict, pending.comment, pending.here) == (
        one, "approve", "fine", True)
    store.store.record_verdict("rev", two, "reject")  # rev, elsewhere (the command line)
    with pytest.raises(FapreviewError, match="another one by now"):
        c.undo(pending)  # the reviewer was told of the approval: nothing is undone
    assert c.status(one).mine == "approve"
    elsewhere = c.undoing.pending()
    assert (elsewhere.target, elsewhere.verdict, elsewhere.here) == (two, "reject", False)
    assert c.undo(elsewhere) == two and c.status(two).mine is None
    assert f"Undone: your reject of {c.describe(two)}, given " in c.header()
    c.go_to(one)
    assert "Undone:" not in c.header()  # the note is about its face only
    assert c.undo() == one and c.undoing.pending() is None


def test_when_a_verdict_was_given_is_said_as_people_say_it():
    now = datetime(2026, 5, 4, 12, 30, tzinfo=timezone.utc)
    assert ago("2026-05-04T12:29:31.000Z", now) == "just now"
    assert ago("2026-05-04T12:10:00.000Z", now) == "20 minutes ago"
    assert ago("2026-05-04T11:29:00.000Z", now) == "1 hour ago"
    assert ago("2026-05-01T09:00:00.000Z", now) == "3 days ago"
    assert ago("yesterday", now) == "at yesterday"
    said = undo_words(PendingUndo(Target(3, 1), "approve", "wide", "2026-05-04T12:10:00.000Z",
                                  False, 9), lambda t: f"face {t}", now)
    assert said == ("your approve of face 3/2, given 20 minutes ago (not in this window), with "
                    "the comment 'wide'")


def test_a_verdict_may_leave_the_selection_where_it_is(controller):
    c = controller
    first = c.current_target
    assert c.judge("approve", advance=False) == first and c.current_target == first
    c.judge("reject")
    assert c.current_target == c.targets[1] and c.status(first).mine == "reject"
