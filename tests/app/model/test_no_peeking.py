"""No peeking in the review's model (Qt absent, a real store): another reviewer's verdict shows in
no status, filter, header or FAP tooltip until this reviewer has judged the sample; the lead
view shows everything."""

from __future__ import annotations

from fapreview.app.model.compare import ComparePages
from fapreview.app.model.controller import FILTERS


def test_a_colleagues_verdict_stays_hidden_until_this_reviewer_judges(controller, store):
    c = controller
    first, second = c.targets[0], c.targets[1]
    store.store.record_verdict("bob", first, "approve")
    store.store.record_verdict("bob", second, "reject")
    c.reload()
    assert c.status(first).status == "hidden" and c.status(second).status == "hidden"
    assert [name for name in FILTERS if c.visible(first, name)] == ["all", "not judged by me"]
    assert "status: hidden until you judge it" in c.header()
    assert all(r.detail.endswith("Review status: hidden until you judge it") for r in c.fap_rows())
    assert [cell.status for cell in ComparePages(c).cells()][:2] == ["hidden", "hidden"]
    c.judge("skip")  # a skip is a verdict: the sample is revealed
    assert c.status(first).status == "approved" and c.visible(first, "approved")
    assert c.status(second).status == "hidden" and c.current_target == second
    assert c.status(first.candidate).status == "hidden"  # its candidate: not every sample judged
    c.set_lead_view(True)
    assert c.status(second).status == "rejected" and "rejected: rejected by bob" in c.header()
    assert c.fap_rows()[0].detail.endswith("Review status: rejected")
    c.set_lead_view(False)
    assert c.status(second).status == "hidden"
    for target in c.targets[1:3]:  # every sample of the first candidate judged: it shows too
        c.judge("approve", target=target)
    assert c.status(first.candidate).status != "hidden"


def test_a_colleagues_comment_and_reading_stay_hidden_until_this_reviewer_judges(controller, store):
    c = controller
    first = c.targets[0]
    store.store.record_verdict("bob", first, "approve", "brows too high")
    c.reload()
    c.go_to(first)
    assert "brows too high" not in c.header() + c.wording.header_tooltip()
    assert "bob" not in c.wording.status_reason(first) and "bob" not in c.wording.status_reason(first.candidate)
    c.judge("reject", "mouth too wide", target=first)
    c.go_to(first)
    assert "bob (approve, sample 1): brows too high" in c.wording.header_tooltip()
    assert "mouth too wide" in c.wording.header_tooltip()
    assert "bob" in c.wording.status_reason(first) and "rev" in c.wording.status_reason(first)
    hidden = c.wording.status_reason(first.candidate)  # its candidate: not every sample judged
    assert hidden == "status: hidden until you judge it"
    c.set_lead_view(True)
    assert c.wording.status_reason(first.candidate) != hidden


def test_the_lead_view_after_a_verdict_names_every_target_as_changed(controller, store):
    """After a verdict, ``touched`` names that verdict's targets; turning the lead view on changes
    the shown status of every target, so the list must rebuild, not refresh those rows only."""
    c = controller
    far = c.targets[-1]
    store.store.record_verdict("bob", far, "approve")
    c.reload()
    c.judge("approve", target=c.targets[0])
    assert c.statuses.shown_touched() is not None and far not in c.statuses.shown_touched()
    c.set_lead_view(True)
    assert c.statuses.shown_touched() is None and c.status(far).status == "approved"


def test_a_verdict_on_the_whole_candidate_reveals_each_of_its_samples(controller, store):
    """Judging a candidate as a whole judges every sample of it: each sample's status (and the
    colleague's verdict under it) shows from then on, though none was judged on its own."""
    c = controller
    first = c.targets[0]
    samples = [t for t in c.targets if t.candidate_id == first.candidate_id]
    assert len(samples) > 1
    store.store.record_verdict("bob", samples[-1], "reject")
    c.reload()
    assert [c.status(t).status for t in samples] == ["hidden"] * len(samples)
    c.judge("approve", target=first.candidate)
    assert c.status(first.candidate).mine == "approve" and c.status(first.candidate).status != "hidden"
    assert all(c.statuses.mine(t) is None for t in samples)  # no sample judged on its own
    assert [c.status(t).status for t in samples][-1] == "rejected"  # bob's shows now
    assert "hidden" not in [c.status(t).status for t in samples]
