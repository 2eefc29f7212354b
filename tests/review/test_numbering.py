"""Issue 12, one numbering for people: a target's text counts samples from 1 (``12/1`` is
candidate 12's first sample) on the command line, in listings and in messages, as the app and the
export's file names do; what the store writes into its own JSON columns and what the export
writes for programs keep the index (``Target.key``, ``12/0``), so that rows and files written
before mean what they meant."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, strategies as st

from review_helpers import make_result, raw_connection
from fapreview.cli.main import main
from fapreview.cli.correction_words import parse_correction
from fapreview.core.errors import UnknownTargetError
from fapreview.core.review_terms import MAX_ID, Target
from fapreview.review.store import Store

EYES = parse_correction("eyes open too wide", ["19=-150:-50"], ["19=-100"])


# ------------------------------------------------------------------------------- the forms


def test_text_counts_samples_from_1_and_tuples_hold_the_index() -> None:
    assert Target.parse("12/1") == Target(12, 0) == Target.parse((12, 0))
    assert Target.parse("12/2") == Target(12, 1) and Target.parse(" c12 : s2 ") == Target(12, 1)
    assert Target.parse(Target(12, 0)) == Target(12, 0) and Target.parse("12") == Target(12)
    assert str(Target(12, 0)) == "12/1" and str(Target(12)) == "12"
    assert Target(12, 0).key == "12/0" and Target(12).key == "12"
    assert Target.parse_key("12/0") == Target(12, 0)


def test_sample_0_is_refused_with_one_line_saying_samples_count_from_1() -> None:
    with pytest.raises(UnknownTargetError) as err:
        Target.parse("12/0")
    assert str(err.value) == "'12/0': samples are counted from 1 (12/1 is candidate 12's first sample)"
    with pytest.raises(UnknownTargetError, match="write 12 for candidate 12, 12/1 for its first sample"):
        Target.parse("twelve")


def test_the_largest_sample_number_is_the_largest_index_plus_1() -> None:
    assert Target.parse(f"1/{MAX_ID + 1}") == Target(1, MAX_ID)
    with pytest.raises(UnknownTargetError, match=f"no sample {MAX_ID + 2}: samples are counted from 1"):
        Target.parse(f"1/{MAX_ID + 2}")


def test_an_index_past_the_tables_is_refused_as_an_index() -> None:
    """A tuple holds the index, so its refusal speaks of indexes, not of people's numbers."""
    with pytest.raises(UnknownTargetError, match="sample indexes are whole numbers from 0 to"):
        Target.parse((1, MAX_ID + 1))
    with pytest.raises(UnknownTargetError, match="sample indexes are whole numbers from 0 to"):
        Target.parse_key(f"1/{MAX_ID + 1}")


ids = st.integers(0, MAX_ID)


@given(cid=ids, index=st.none() | ids)
def test_each_form_reads_back_as_the_same_target(cid: int, index: int | None) -> None:
    target = Target(cid, index)
    assert Target.parse_key(target.key) == target
    assert Target.parse(str(target)) == target
    if index is not None:  # the two forms differ by one exactly where a sample is named
        assert str(target) == f"{cid}/{index + 1}" and target.key == f"{cid}/{index}"


# ---------------------------------------------------------------------------- command line


def test_review_approve_1_1_judges_the_first_sample(store: Store, capsys) -> None:
    store.add_result(make_result(candidates=1, samples=2), "anna")
    db = str(store.location)
    assert main(["review", "approve", "1/1", "--db", db, "--reviewer", "anna"]) == 0
    assert "anna approves 1/1" in capsys.readouterr().out
    (row,) = store.history()
    assert row.target == Target(1, 0)  # the sample of index 0: seed 1000 * 0 + 0
    assert store.candidate(1).samples[0].sample.seed == 0
    assert main(["review", "history", "--db", db, "--all"]) == 0
    (line,) = capsys.readouterr().out.splitlines()
    assert line.split()[3:5] == ["1/1", "approve"]
    assert main(["review", "show", "1", "--db", db, "--all"]) == 0
    out = capsys.readouterr().out
    assert "sample 1/1: seed 0, approved" in out and "sample 1/2: seed 1, pending" in out
    assert main(["review", "approve", "1/0", "--db", db, "--reviewer", "anna"]) == 2
    assert "samples are counted from 1 (1/1 is candidate 1's first sample)" in capsys.readouterr().err
    assert len(store.history()) == 1


def test_messages_name_samples_as_people_count_them(store: Store) -> None:
    store.add_result(make_result(candidates=1, samples=2), "anna")
    with pytest.raises(UnknownTargetError, match=r"^candidate 1 has no sample 3 \(it has 2: 1/1..1/2\)$"):
        store.record_verdict("anna", (1, 2), "approve")  # an index past the last: the same words
    with pytest.raises(UnknownTargetError, match="renders belong to samples such as 1/1$"):
        store.cache_render("1", "front", (8, 8), "head", b"\x89PNG\r\n\x1a\n")


# ------------------------------------------------------------------------- what is stored


def test_a_revisions_edited_sample_is_stored_by_its_key_and_reads_back(store: Store) -> None:
    store.add_result(make_result(candidates=1, samples=2), "lena")
    row = store.add_revision("anna", "1/2", EYES, samples=1, seed=5)  # the second sample
    conn = raw_connection(store)
    try:
        (stored,) = conn.execute("SELECT provenance FROM revisions").fetchone()
    finally:
        conn.close()
    edited = json.loads(stored)["edited_sample"]
    assert edited == "1/1"  # index 1, as every row stored before people's numbering says
    on = Target.parse_key(edited)
    parent, new = store.candidate(1), store.candidate(row.id)
    assert on == Target(1, 1) == store.lineage(row.id)[-1].on_sample
    # the new candidate's first sample is the one edited: its seed, its values with the edit
    assert new.samples[0].sample.seed == parent.samples[1].sample.seed == 1
    assert dict(new.samples[0].sample.values) == {**parent.samples[1].sample.values, 19: -100}
    assert new.candidate.profile.provenance["edited_sample"] == "1/1"


def test_a_study_trial_keeps_its_target_by_key(store: Store) -> None:
    store.add_result(make_result(candidates=1, samples=2), "lena")
    sid = store.studies.create("pilot", "lena", ["1/2"], seed=1)
    (trial,) = store.studies.get(sid).items
    assert trial.target == Target(1, 1) and str(trial.target) == "1/2"
    assert trial.source["target"] == "1/1"  # the stored source: the key
