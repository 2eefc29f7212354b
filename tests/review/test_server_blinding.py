"""Blinding held by the server, seen by direct SELECTs as each role (the review owned by an
ordinary role, ``owned_panel.py``): a reviewer reads others' verdicts, comments and tallies on a
target only once they have judged it, and a study's intended words once their blind phase is
over, the other answers once they have finished it; the lead reads everything all along. The
server's rule is the core's (:mod:`fapreview.core.blinding`), checked on random verdicts."""

from __future__ import annotations

from typing import Any

import psycopg
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from owned_panel import Urls
from fapreview.core.blinding import revealed
from fapreview.review import verdicts
from fapreview.review.engine.base import Tx
from fapreview.review.engine.dialect import POSTGRESQL
from fapreview.core.review_terms import Target
from fapreview.review.sight import Sight
from fapreview.review.store import Store
from fapreview.review.study.protocol import StudyError


def seen(url: str, sql: str) -> list[tuple[Any, ...]]:
    """The rows of ``sql`` as the role of ``url`` reads them, in a stable order."""
    with psycopg.connect(url, autocommit=True) as conn:
        return sorted(conn.execute(sql).fetchall(), key=repr)


def rows(*found: tuple[Any, ...]) -> list[tuple[Any, ...]]:
    return sorted(found, key=repr)


VERDICTS = ("SELECT p.name, v.candidate_id, s.idx, v.verdict, v.comment FROM verdicts v"
            " JOIN reviewers p ON p.id = v.reviewer_id LEFT JOIN samples s ON s.id = v.sample_id")
TALLIES = ("SELECT t.candidate_id, s.idx, t.approvals, t.rejections, t.skips FROM tallies t"
           " LEFT JOIN samples s ON s.id = t.sample_id")
CURRENT = "SELECT p.name, c.candidate_id FROM current_verdicts c JOIN reviewers p ON p.id = c.reviewer_id"


def test_a_reviewer_reads_others_verdicts_and_tallies_only_on_what_they_have_judged(owned: Urls) -> None:
    with Store.open(owned.bob) as bob:
        bob.record_verdict("bob", "1", "approve", "bob thinks it is sad")
        bob.record_verdict("bob", "1/2", "reject", "too wide")
    everything = seen(owned.lena, VERDICTS)
    assert everything == rows(("bob", 1, None, "approve", "bob thinks it is sad"),
                              ("bob", 1, 1, "reject", "too wide"))
    for sql in (VERDICTS, TALLIES, CURRENT):  # before judging: nothing of bob's
        assert seen(owned.alice, sql) == []
    with Store.open(owned.alice) as alice:
        assert [r.tally.reviewers for r in alice.candidates()] == [0, 0]
        alice.record_verdict("alice", "1/1", "approve")  # one sample: that sample only
    assert seen(owned.alice, VERDICTS) == [("alice", 1, 0, "approve", None)]
    assert seen(owned.alice, TALLIES) == [(1, 0, 1, 0, 0)]
    with Store.open(owned.alice) as alice:
        alice.record_verdict("alice", "1", "reject")  # the whole candidate: it and its samples
    assert seen(owned.alice, VERDICTS) == rows(*everything, ("alice", 1, 0, "approve", None),
                                               ("alice", 1, None, "reject", None))
    assert seen(owned.alice, TALLIES) == rows((1, 0, 1, 0, 0), (1, 1, 0, 1, 0), (1, None, 1, 1, 0))
    assert seen(owned.carol, VERDICTS) == [] and seen(owned.carol, TALLIES) == []
    assert len(seen(owned.lena, VERDICTS)) == 4 and len(seen(owned.lena, TALLIES)) == 3
    with Store.open(owned.carol) as carol:  # through the store, the same
        assert carol.history() == [] and carol.candidate(1).row.tally.reviewers == 0


TARGETS = ((1, None), (1, 0), (1, 1), (2, None), (2, 0), (2, 1))


@settings(max_examples=25, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.sampled_from(("none", "approve", "reject", "skip", "undone")),
                min_size=len(TARGETS), max_size=len(TARGETS)))
def test_the_servers_rule_is_the_cores(owned: Urls, acts: list[str]) -> None:
    """alice's verdicts as drawn (an undone one leaves her no verdict there), in a transaction
    rolled back after: what the server reveals to her role, what the store's sight reveals and
    what the core's rule says are the same targets."""
    with psycopg.connect(owned.admin) as conn:
        tx = Tx(conn, POSTGRESQL, "test")
        for target, act in zip(TARGETS, acts, strict=True):
            if act == "none":
                continue
            verdicts.record(tx, verdicts.record_args("alice", Target(*target),
                                                     "approve" if act == "undone" else act,  # type: ignore[arg-type]
                                                     None, None, verdicts.check_uuid(None)))
            if act == "undone":
                verdicts.undo(tx, "alice", verdicts.check_uuid(None))
        conn.execute("SET LOCAL SESSION AUTHORIZATION alice")
        on_server = {(c, None if s == 0 else i) for c, s, i in conn.execute(
            "SELECT r.candidate_id, r.sample_id, s.idx FROM fapreview_revealed() r"
            " LEFT JOIN samples s ON s.id = r.sample_id").fetchall()}
        conn.execute("RESET SESSION AUTHORIZATION")
        store_sight = {tuple(t) for t in Sight(tx, "alice").targets}
        conn.rollback()
    core = revealed({t: (None if a in ("none", "undone") else a) for t, a in zip(TARGETS, acts, strict=True)})
    assert on_server == store_sight == set(core)


def _answer_all(store: Store, who: str, phase: str) -> None:
    for number in (1, 2, 3):
        if phase == "blind":
            store.studies.answer(1, number, who, label="depressed", intensity=2, confidence=2)
        else:
            store.studies.answer(1, number, who, similarity=4)


TRIALS = "SELECT number, intended, candidate_id, sample_id, source FROM study_trials_seen"
ANSWERS = ("SELECT p.name, a.phase FROM study_answers a JOIN reviewers p ON p.id = a.reviewer_id")


def test_a_panel_member_reads_no_intended_word_nor_other_answer_while_blind(owned: Urls) -> None:
    with Store.open(owned.bob) as bob:
        _answer_all(bob, "bob", "blind")
        _answer_all(bob, "bob", "informed")  # bob has finished
    words = [w for _, w, *_ in seen(owned.lena, TRIALS)]
    assert sorted(words) == ["depressed", "depressed", "suspicious"]  # the lead, all along
    assert len(seen(owned.lena, ANSWERS)) == 6
    for who in ("alice", "carol"):  # blind, and not on the panel
        assert all(row[1:] == (None, None, None, None) for row in seen(owned[who], TRIALS))
        assert seen(owned[who], ANSWERS) == []
        with psycopg.connect(owned[who], autocommit=True) as conn, \
                pytest.raises(psycopg.errors.InsufficientPrivilege):
            conn.execute("SELECT intended FROM study_trials")
    with Store.open(owned.alice) as alice:
        assert all(t.intended is None and t.target is None for t in alice.studies.get(1).trials)
        with pytest.raises(StudyError, match="until you .alice. have finished it"):
            alice.studies.answers(1)
        alice.studies.answer(1, 1, "alice", label="suspicious", intensity=1, confidence=1)
        alice.studies.answer(1, 2, "alice", label="suspicious", intensity=1, confidence=1)
    assert all(row[1] is None for row in seen(owned.alice, TRIALS))  # two of three: still blind
    with Store.open(owned.alice) as alice:
        alice.studies.answer(1, 3, "alice", label="depressed", intensity=1, confidence=1)
    assert sorted(w for _, w, *_ in seen(owned.alice, TRIALS)) == sorted(words)  # blind phase over
    assert seen(owned.alice, ANSWERS) == [("alice", "blind")] * 3  # bob's: not yet
    with Store.open(owned.alice) as alice:
        _answer_all(alice, "alice", "informed")
        assert len(alice.studies.answers(1)[1]) == 12  # finished: every answer
    assert len(seen(owned.alice, ANSWERS)) == 12
    assert seen(owned.carol, ANSWERS) == []
