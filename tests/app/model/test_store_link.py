"""The controller over a store that changes under it and goes away, without Qt: statuses taken in
from what changed (only the candidates touched), details fetched on demand, and verdicts kept
with their UUIDs while the store is out of reach, then stored exactly once.

The store is the real one (a temporary SQLite file, through the app's adapter); ``Reach`` is a
hand-written port around it that the test can put out of reach, as a stopped server is (the
widget tests stop a real PostgreSQL server)."""

from __future__ import annotations

from dataclasses import replace
from functools import wraps

import pytest

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.controller import ReviewController
from fapreview.app.model.ports import StoreOffline
from fapreview.app.model.store_session import KEPT_WARNING
from fapreview.core.errors import FapreviewError
from fapreview.core.generate import Options, Request, generate
from fapreview.core.review_terms import TargetStatus


class Reach(StoreAdapter):
    """The real store; while ``down``, every call raises StoreOffline. ``lose_ack``: the next
    verdict is stored but its answer lost on the way back (the first attempt did reach it)."""

    down = False
    lose_ack = False
    refuse = False

    def __init__(self, store) -> None:
        super().__init__(store)
        self.fetched: list[list] = []
        self.changes_read = 0

    def _reach(self) -> None:
        if self.down:
            raise StoreOffline("cannot reach the review server at test (stopped); try again")

    def record(self, reviewer, target, verdict, comment, seconds, uuid=None):
        self._reach()
        if self.refuse:
            raise FapreviewError("the server refused recording a verdict in test to the role x")
        super().record(reviewer, target, verdict, comment, seconds, uuid=uuid)
        if self.lose_ack:
            self.lose_ack = False
            self.down = True
            raise StoreOffline("the connection to the review server was lost; try again")

    def undo_last(self, reviewer, uuid=None):
        self._reach()
        return super().undo_last(reviewer, uuid=uuid)

    def changes(self, reviewer, mark):
        self._reach()
        self.changes_read += 1
        return super().changes(reviewer, mark)

    def candidate_items(self, ids):
        self._reach()
        self.fetched.append(list(ids))
        return super().candidate_items(ids)

    def data_version(self):
        self._reach()
        return super().data_version()

    def ping(self):
        self._reach()


def _out_of_reach_when_down(method):
    @wraps(method)
    def call(self, *args, **kwargs):
        self._reach()
        return method(self, *args, **kwargs)
    return call


#: Every other call of the port goes out of reach with the rest (a stopped server answers none).
for _name in ("reviewers", "ensure_reviewer", "add_result", "candidates", "statuses",
              "undo_last", "candidate_notes", "cached_png", "cache_png", "revise", "lineage",
              "correct_archetype", "corrected_profiles", "export_preview", "export"):
    if _name not in Reach.__dict__:
        setattr(Reach, _name, _out_of_reach_when_down(getattr(StoreAdapter, _name)))


def _reach_controller(db_path, lexicon, library, clock) -> tuple[ReviewController, Reach]:
    port = Reach(StoreAdapter.open(db_path).store)
    c = ReviewController(lexicon, library, port, "rev", clock=clock, ahead=2)
    c.generate(Request("suspicious", options=Options(samples=3)))
    return c, port


def test_another_windows_verdict_refreshes_its_candidate_only(db_path, lexicon, library, clock):
    c, port = _reach_controller(db_path, lexicon, library, clock)
    c.set_lead_view(True)  # bob's verdict shows before rev has judged (no peeking otherwise)
    other = StoreAdapter.open(db_path)
    try:
        target = c.targets[7]
        other.record("bob", target, "reject", None, None)
        heard: list[set[str]] = []
        c.subscribe(heard.append)
        assert c.sync()
        assert heard == [{"statuses"}]
        assert c.statuses.touched == {(target[0], None), (target[0], 0), (target[0], 1), (target[0], 2)}
        assert c.status(target) == TargetStatus(None, "rejected")
        assert c.statuses.held == port.statuses("rev")  # the same as a full read
        assert not c.sync()  # nothing new
        first = port.store.result(1).request  # 4 more candidates, from elsewhere (another
        again = replace(first, options=replace(first.options, seed=first.options.seed + 1))
        other.add_result(generate(again, lexicon, library), "bob")  # seed: not the same request)
        assert c.sync() and len(c.items) == 8 and heard[-1] == {"statuses", "items", "position"}
        assert c.statuses.held == port.statuses("rev")
    finally:
        other.close()


def test_details_are_fetched_on_demand_and_kept(db_path, lexicon, library, clock):
    port = Reach(StoreAdapter.open(db_path).store)
    for word in ("suspicious", "depressed", "guilty"):
        port.add_result(generate(Request(word, options=Options(samples=2)), lexicon, library),
                        "rev")
    c = ReviewController(lexicon, library, port, "rev", clock=clock, ahead=1)
    ids = [e.id for e in c.items]
    assert len(ids) == 12
    # the list itself needs no details: only the candidate on screen and the next one, at once
    assert port.fetched == [[ids[0], ids[1]]]
    assert c.current_candidate is not None and c.current_candidate.faps
    assert c.plan.main_keys() and len(port.fetched) == 1
    c.go_candidate(1)  # the next is at hand; the one after it comes with the move
    assert port.fetched[1:] == [[ids[2]]]
    c.go_candidate(-1)
    assert len(port.fetched) == 2  # kept: a stored candidate never changes
    seventh = c.candidate(ids[7])  # any other: when asked for
    assert seventh is not None and seventh.faps and port.fetched[-1] == [ids[7]]


def test_verdicts_while_the_store_is_away_are_kept_and_stored_once(db_path, lexicon, library,
                                                                    clock):
    c, port = _reach_controller(db_path, lexicon, library, clock)
    c.plan.main_keys()  # renders ahead: the next candidates' details are at hand
    first, second = c.targets[0], c.targets[1]
    port.lose_ack = True  # the first verdict reaches the store; its acknowledgement does not
    c.judge("approve")
    assert c.session.link.down is not None and len(c.session.outbox) == 1 and c.session.outbox.acts[0].tried
    kinds = [k for k, _ in c.session.take_notices()]
    assert kinds == ["warning"]
    assert "out of reach since" in (c.session.connection_text() or "")
    assert "1 verdict kept" in (c.session.connection_text() or "")
    assert c.position == 1 and c.status(first).mine == "approve"  # shown as given, moved on
    c.judge("reject")  # never sent: the store is away
    assert len(c.session.outbox) == 2 and not c.session.outbox.acts[1].tried
    assert c.undo() == second and c.status(second).mine is None  # taken back, never sent
    assert len(c.session.outbox) == 1
    c.judge("skip", target=second)
    assert not c.sync()  # nothing is asked of a store out of reach
    c.tick()  # probe: still away
    assert c.session.link.down is not None and len(c.session.outbox) == 2
    port.down = False
    c.tick()  # probe: back; the kept acts go, in order, with their UUIDs
    assert c.session.link.down is None and len(c.session.outbox) == 0 and c.session.connection_text() is None
    notices = c.session.take_notices()
    assert notices == [("info", f"reconnected to {port.location}: 2 kept act(s) stored")]
    history = port.store.history(reviewer="rev")
    assert [(str(v.target), v.verdict) for v in history] == [(f"{first[0]}/1", "approve"),
                                                             (f"{second[0]}/2", "skip")]
    assert c.statuses.held == port.statuses("rev")


def test_a_kept_verdict_the_store_refuses_is_said_and_not_sent_again(db_path, lexicon, library,
                                                                      clock):
    c, port = _reach_controller(db_path, lexicon, library, clock)
    port.down = True
    c.judge("approve")
    port.down, port.refuse = False, True
    c.session.take_notices()
    c.tick()
    (kind, text), *_ = c.session.take_notices()
    assert kind == "warning" and "not sent again" in text
    # named as people count it (the first sample is sample 1), not by the store's index
    assert text.startswith(f"rev's approve on {c.describe(c.targets[0])} was not stored")
    assert c.targets[0][1] == 0 and c.describe(c.targets[0]).endswith(", sample 1")
    assert "refused recording a verdict" in text and len(c.session.outbox) == 0
    assert port.store.history() == []
    c.tick()
    assert port.store.history() == []  # not retried


def test_an_undo_kept_for_later_undoes_what_it_was_meant_to(db_path, lexicon, library, clock):
    c, port = _reach_controller(db_path, lexicon, library, clock)
    c.judge("approve")
    c.judge("reject")
    port.down = True
    assert not c.sync() and c.session.link.down is not None  # found out of reach
    assert c.undo() is None and len(c.session.outbox) == 1  # sent once the store is back
    port.down = False
    c.tick()
    history = port.store.history(reviewer="rev")
    assert [v.action for v in history] == ["verdict", "verdict", "undo"]
    assert history[-1].undoes == history[1].id
    assert c.status(c.targets[1]).mine is None and c.status(c.targets[0]).mine == "approve"


#: The first call to find the store gone, as each part of the window makes it: taking in others'
#: changes (the timer), the render queue's cache (a read, then a write), a candidate's details
#: (moving to one not fetched yet), its notes (the header's reading and comments).
FIRST_CALLS = {
    "sync": lambda c: c.sync(),
    "render cache read": lambda c: c.session.cached_png(c.plan.key_for(c.targets[0]), "head"),
    "render cache write": lambda c: c.session.cache_png(c.plan.key_for(c.targets[0]), "head", b"png"),
    "details": lambda c: c.candidate(c.items[-1].id),
    "notes": lambda c: c.wording.notes(c.items[0].id),
}


@pytest.mark.parametrize("first", sorted(FIRST_CALLS))
def test_whichever_call_finds_the_store_gone_the_reviewer_is_told_their_verdicts_are_kept(
        db_path, lexicon, library, clock, first):
    """A render-cache read that is the first call to fail warns exactly as sync() failing first
    does: once, with the store's words and "your verdicts are kept" (before, only some calls
    said so; a render-cache read or a details fetch marked the store away in silence)."""
    c, port = _reach_controller(db_path, lexicon, library, clock)
    other = StoreAdapter.open(db_path)  # another window stores more candidates
    try:
        other.add_result(generate(Request("depressed"), lexicon, library), "bob")
    finally:
        other.close()
    assert c.sync() and not c.catalog.cached(c.items[-1].id)  # listed; details not fetched
    c.session.take_notices()
    port.down = True
    FIRST_CALLS[first](c)
    assert c.session.link.down is not None
    for call in FIRST_CALLS.values():  # later calls find it away already: nothing more to say
        call(c)
    assert c.session.take_notices() == [
        ("warning", f"cannot reach the review server at test (stopped); try again. {KEPT_WARNING}")]
    c.judge("approve")  # and what follows is the same: kept, shown as given
    assert len(c.session.outbox) == 1 and c.session.take_notices() == []
