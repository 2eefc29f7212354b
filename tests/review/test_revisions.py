"""Revisions on both engines: a correction stored as a new candidate linked to its parent, with
fresh samples from a recorded seed (the edited sample on screen first), in one transaction; the
original untouched; judged, counted and exported like any candidate, the export recording the
whole chain; a revision of a revision; sent again with its UUID, stored once; bad input refused
with one line and nothing stored; the log append-only."""

from __future__ import annotations

import csv
import re
import json
from pathlib import Path

import pytest

from review_helpers import make_result, raw_connection, raw_errors
from fapreview.core.correction import Correction, CorrectionError, FapChange
from fapreview.cli.correction_words import parse_correction
from fapreview.core.errors import FapreviewError, UnknownTargetError
from fapreview.core.review_terms import Target
from fapreview.core.sampling import sample_seed, sample_values
from fapreview.review.errors import StoreError
from fapreview.review.export import export
from fapreview.review.records import LineageRow
from fapreview.review.store import Store

EYES = parse_correction("eyes open too wide", ["19=-150:-50"], ["19=-100"])


def _counts(store: Store) -> dict[str, int]:
    return dict(store.check().counts)


def test_a_revision_is_a_new_candidate_linked_to_its_parent(store: Store) -> None:
    store.add_result(make_result(), "lena")  # candidates 1, 2: 3 in [160, 230], 19 in [-310, -110]
    before = store.candidate(1)
    row = store.add_revision("anna", "1/2", EYES, samples=3, seed=11, sigma_divisor=6.0)
    assert (row.id, row.request_id, row.key, row.label) == (3, 1, "fear0+sadness0.r1", "depressed")
    assert (row.pair, row.profiles, row.n_samples, row.status) == (("fear", "sadness"), (0, 0), 4,
                                                                   "pending")
    new = store.candidate(3)
    assert dict(new.candidate.faps) == {3: (160, 230), 19: (-150, -50)}
    assert new.candidate.profile.name == "depressed-m0.r1"
    # the sample on screen (1/2: seed 1, 3 = 191, 19 = -200) as edited, then three fresh draws
    assert (new.samples[0].sample.seed, dict(new.samples[0].sample.values)) == (1, {3: 191, 19: -100})
    seeds = [sample_seed(11, 0, k) for k in range(3)]
    assert [s.sample.seed for s in new.samples[1:]] == seeds
    for s in new.samples[1:]:
        assert dict(s.sample.values) == dict(sample_values(new.candidate.profile, s.sample.seed, 6.0))
        assert 160 <= s.sample.values[3] <= 230 and -150 <= s.sample.values[19] <= -50
    trace = new.candidate.trace
    assert trace[3] == before.candidate.trace[3]
    assert (trace[19].rule, trace[19].inputs, trace[19].result) == ("correction", ((-310, -110), None),
                                                                    (-150, -50))
    assert trace[19].notes == ("corrected by anna from candidate 1 (fear0+sadness0): eyes open too wide",)
    prov = new.candidate.profile.provenance
    assert (prov["kind"], prov["parent"]["store_id"], prov["from"]) == ("revision", 1,
                                                                         ["fear-0", "sadness-0"])
    # stored by its key (index 1: "1/1"), the form rows stored before people's numbering hold
    assert (prov["edited_sample"], prov["seed"], prov["sigma_divisor"]) == ("1/1", 11, 6.0)
    assert store.candidate(1) == before  # the original stays as it was
    root, step = store.lineage(3)
    assert root == LineageRow(1, "fear0+sadness0", before.request.created)
    assert (step.candidate_id, step.parent_id, step.revision_id, step.reviewer, step.reason) == (
        3, 1, 1, "anna", "eyes open too wide")
    assert step.changes == (FapChange(19, (-310, -110), (-150, -50)),)
    assert (step.on_sample, step.seed, step.sigma_divisor) == (Target(1, 1), 11, 6.0)
    assert step.correction == {"reason": "eyes open too wide", "set": {"19": [-150, -50]},
                               "drop": [], "values": {"19": -100}}
    assert store.lineage(1) == [root] and store.check().ok


def test_without_edited_values_only_fresh_samples_and_a_seed_is_drawn(store: Store) -> None:
    store.add_result(make_result(), "lena")
    row = store.add_revision("anna", "2", parse_correction("no jaw", drops=["3"]), samples=2)
    new = store.candidate(row.id)
    step = store.lineage(row.id)[-1]
    assert step.seed is not None  # a revision draws its samples from a seed of its own
    assert dict(new.candidate.faps) == {19: (-310, -111)} and step.on_sample is None
    assert [s.sample.seed for s in new.samples] == [sample_seed(step.seed, 0, k) for k in (0, 1)]
    assert 0 <= step.seed < 2**63 and new.candidate.trace[3].result is None  # the drop is traced
    assert store.add_revision("anna", "2/1", parse_correction("none", drops=["3"]),
                              samples=0).n_samples == 0


def test_a_revision_of_a_revision_keeps_the_chain(store: Store) -> None:
    store.add_result(make_result(), "lena")
    first = store.add_revision("anna", "1/1", EYES, samples=1, seed=1)
    second = store.add_revision("bob", f"{first.id}/1", parse_correction("jaw", ["3=100:200"]),
                                samples=1, seed=2)
    assert second.key == "fear0+sadness0.r2"
    assert dict(store.candidate(second.id).candidate.faps) == {3: (100, 200), 19: (-150, -50)}
    chain = store.lineage(second.id)
    assert [(s.candidate_id, s.parent_id, s.reviewer) for s in chain] == [
        (1, None, None), (first.id, 1, "anna"), (second.id, first.id, "bob")]
    assert chain[2].changes == (FapChange(3, (160, 230), (100, 200)),)
    assert store.lineages([1, 2, second.id]) == {
        1: chain[:1], 2: [LineageRow(2, "fear1+sadness0", chain[0].created)], second.id: chain}


def test_revisions_are_judged_counted_and_exported_with_their_chain(store: Store,
                                                                    tmp_path: Path) -> None:
    store.add_result(make_result(), "lena")
    first = store.add_revision("anna", "1/2", EYES, samples=1, seed=3)
    second = store.add_revision("bob", first.id, parse_correction("jaw", ["3=100:200"]), samples=1,
                                seed=4)
    store.record_verdict("carl", second.id, "approve")
    store.record_verdict("anna", f"{first.id}/1", "reject")
    assert [r.id for r in store.candidates(status="approved")] == [second.id]
    assert store.status(f"{first.id}/1") == "rejected"
    export(store, tmp_path / "out")
    data = json.loads((tmp_path / "out" / "profiles.json").read_text())
    (entry,) = data["profiles"]
    assert entry["provenance"]["candidate"]["store_id"] == second.id
    assert entry["faps"] == {"3": [100, 200], "19": [-150, -50]}
    chain = entry["provenance"]["lineage"]
    assert [(s["candidate"], s["made_by"]) for s in chain] == [
        (1, "the rules (the request's generation)"), (first.id, "a correction"),
        (second.id, "a correction")]
    assert (chain[1]["reviewer"], chain[1]["reason"], chain[1]["on_sample"], chain[1]["seed"]) == (
        "anna", "eyes open too wide", "1/1", 3)  # the key of the sample corrected as 1/2
    assert chain[1]["changes"] == [{"fap": 19, "name": "close_t_l_eyelid", "kind": "changed",
                                    "before": [-310, -110], "after": [-150, -50]}]
    assert (chain[2]["reviewer"], chain[2]["parent"], chain[2]["at"]) == (
        "bob", first.id, store.lineage(second.id)[2].created)
    rows = list(csv.DictReader((tmp_path / "out" / "summary.csv").open()))
    assert [(r["candidate"], r["sample"], r["revision_of"]) for r in rows] == [
        (str(second.id), "1", str(first.id))]  # a revision of the whole candidate: one fresh sample (1: counted as people count)


def test_the_same_revision_sent_again_is_stored_once(store: Store) -> None:
    store.add_result(make_result(), "lena")
    uid = "6b1f0d36-5cf8-4a4c-9a39-5d0d8c1d3f20"
    row = store.add_revision("anna", "1/2", EYES, samples=2, uuid=uid)
    assert store.add_revision("anna", "1/2", EYES, samples=2, uuid=uid) == row
    assert _counts(store)["revisions"] == 1 and _counts(store)["candidates"] == 3
    with pytest.raises(StoreError, match=f"the revision id {uid} is already used by revision #1"):
        store.add_revision("anna", "1/2", parse_correction("other", ["3=0:10"]), uuid=uid)
    with pytest.raises(StoreError, match="is not a UUID; make one per revision"):
        store.add_revision("anna", "1/2", EYES, uuid="nope")


@pytest.mark.parametrize(("what", "correction", "options", "message"), [
    ("9", EYES, {}, "there is no candidate 9 in"),
    ("1/8", EYES, {}, "candidate 1 has no sample 8"),
    ("1", EYES, {}, "an edited value belongs to a sample: correct a sample"),
    ("1/1", parse_correction("same", ["3=160:230"]), {}, "the correction changes nothing"),
    ("1/1", parse_correction("gone", drops=["31"]), {}, "FAP 31 (raise_l_i_eyebrow) is not in"),
    ("1/1", parse_correction("v", values=["3=300"]), {}, "the sample's value 300 is outside"),
    ("1/1", EYES, {"samples": 1001}, "samples per candidate must be 0-1000"),
    ("1/1", EYES, {"sigma_divisor": 0.5}, "sigma divisor must be a number from 1 to 100"),
    ("1/1", EYES, {"seed": -1}, "the seed must be a whole number from 0 to 2^63 - 1"),
    ("1/1", "19=0:10", {}, "a revision takes the core's Correction"),
])
def test_bad_input_is_refused_and_nothing_is_stored(store: Store, what: str, correction: object,
                                                    options: dict, message: str) -> None:
    store.add_result(make_result(), "lena")
    before = _counts(store)
    with pytest.raises(FapreviewError, match=re.escape(message)):
        store.add_revision("anna", what, correction, **options)  # type: ignore[arg-type]
    assert _counts(store) == before
    with pytest.raises(StoreError, match="reviewer name '' must be"):
        store.add_revision("", "1/1", EYES)
    assert _counts(store) == before and store.check().ok


@pytest.mark.parametrize(("words", "message"), [
    ((["3=-10:100"], [], []), "unidirectional and cannot go below 0"),
    ((["19=-50:-150"], [], []), "lower bound -50 is above upper bound -150"),
    ((["2=0:10"], [], []), "high level"),
    ((["70=0:10"], [], []), "FAP 70 does not exist"),
])
def test_what_the_core_refuses_never_reaches_the_store(store: Store, words: tuple, message: str) -> None:
    store.add_result(make_result(), "lena")
    with pytest.raises(CorrectionError, match=message):
        store.add_revision("anna", "1/1", parse_correction("why", *words))
    with pytest.raises(CorrectionError, match="needs a reason"):
        store.add_revision("anna", "1/1", Correction("  ", {19: (-150, -50)}))
    assert _counts(store)["revisions"] == 0 and _counts(store)["candidates"] == 2


def test_revisions_are_append_only(store: Store) -> None:
    store.add_result(make_result(), "lena")
    store.add_revision("anna", "1/2", EYES)
    conn = raw_connection(store)
    try:
        for sql in ("UPDATE revisions SET reason = 'x'", "DELETE FROM revisions"):
            with pytest.raises(raw_errors(), match="revisions are append-only: record a new revision"):
                conn.execute(sql)
        with pytest.raises(raw_errors(), match="a revision names a sample of the candidate it corrects"):
            conn.execute("INSERT INTO revisions (reviewer_id, parent_id, root_id, sample_id, created,"
                         " reason, correction, changes, faps, trace, provenance, seed, sigma_divisor,"
                         " samples, uuid) SELECT reviewer_id, 2, 2, sample_id, created, reason,"
                         " correction, changes, faps, trace, provenance, seed, sigma_divisor, samples,"
                         " 'x' FROM revisions")
        assert conn.execute("SELECT reason FROM revisions").fetchall() == [("eyes open too wide",)]
    finally:
        conn.close()
    assert store.check().ok


def test_db_check_sees_a_revision_without_its_candidate(store: Store) -> None:
    store.add_result(make_result(), "lena")
    row = store.add_revision("anna", "1/2", EYES, samples=1)
    conn = raw_connection(store)
    try:  # behind the store's back, as an owner could: the candidate's samples go, then its ranges
        conn.execute(f"DELETE FROM samples WHERE candidate_id = {int(row.id)}")
    finally:
        conn.close()
    assert store.check().problems == (f"candidate {row.id} of revision #1 has 0 samples, not 2",)
    with pytest.raises(UnknownTargetError, match="there is no candidate 99"):
        store.lineage(99)
