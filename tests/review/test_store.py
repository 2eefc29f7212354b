"""The store's API as the app and the command line use it: results in, verdicts, undo, history,
status, render cache, and the round trip back to the core's objects."""

from __future__ import annotations

from dataclasses import replace

import pytest

from review_helpers import make_result, raw_connection, raw_errors, result_dict
from fapreview.core.datafile import dumps
from fapreview.core.errors import FapreviewError, UnknownTargetError
from fapreview.core.generate import Options, Request, generate
from fapreview.core.jsonio import result_from_dict, result_to_dict
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.core.review_terms import Target
from fapreview.review.copy import backup
from fapreview.review.errors import StoreError
from fapreview.review.store import Store

PNG = b"\x89PNG\r\n\x1a\n" + b"\x00" * 32


def test_add_result_stores_request_candidates_and_samples(store: Store) -> None:
    request_id = store.add_result(make_result(candidates=3, samples=2), "anna")
    rows = store.candidates()
    assert [r.id for r in rows] == [1, 2, 3]
    assert {r.request_id for r in rows} == {request_id}
    assert rows[1].key == "fear1+sadness0" and rows[1].profiles == (1, 0)
    assert all(r.n_samples == 2 and r.status == "pending" for r in rows)
    req = store.candidate(1).request
    assert req.id == request_id and req.request.term == "depressed" and req.request.pair == ("fear", "sadness")
    assert (req.activation, req.evaluation) == (-0.3, -2.5)  # the point used, from the context
    assert req.lexicon_digest == "a" * 64 and req.library_digest == "b" * 64
    assert req.request.options.seed == 7 and req.created_by == "anna"
    detail = store.candidate(2)
    assert dict(detail.candidate.faps) == {3: (161, 230), 19: (-310, -111)}
    assert detail.candidate.trace[3].rule == "rule 4"
    assert [(s.index, s.sample.seed, dict(s.sample.values)) for s in detail.samples] == [
        (0, 1000, {3: 190, 19: -201}), (1, 1001, {3: 191, 19: -201})]
    assert [s.sample for s in detail.samples] == list(detail.candidate.samples)


def test_real_core_result_round_trip(store: Store) -> None:
    lexicon, library = load_lexicon(), load_library()
    result = generate(Request("depressed", options=Options(samples=2, seed=3)), lexicon, library)
    request_id = store.add_result(result, "anna")
    assert dumps(result_to_dict(store.result(request_id))) == dumps(result_to_dict(result))
    same_category = generate(Request("worried", options=Options(samples=1)), lexicon, library)
    rid = store.add_result(same_category, "anna")
    rows = store.candidates(request_id=rid)
    assert rows and all(len(r.pair) == 1 and len(r.profiles) == 1 for r in rows)
    assert dumps(result_to_dict(store.result(rid))) == dumps(result_to_dict(same_category))


def test_malformed_results_are_refused_whole(store: Store) -> None:
    good = make_result()
    second = replace(good.candidates[1], profiles=(1,))  # a pair of two with one profile index
    bad = replace(good, candidates=(good.candidates[0], second))
    with pytest.raises(StoreError, match="profiles"):
        store.add_result(bad, "anna")
    assert store.candidates() == [] and store.check().counts["requests"] == 0
    with pytest.raises(StoreError, match="candidates"):
        store.add_result({"request": {}}, "anna")  # type: ignore[arg-type]  # a dict is no Result
    raw = result_dict()
    raw["candidates"][1]["faps"] = {"3": [-10, 20]}  # open_jaw cannot go below 0
    with pytest.raises(FapreviewError, match=r"fear1\+sadness0.*unidirectional"):
        result_from_dict(raw)  # the core refuses it before any store can see it
    assert store.candidates() == []


def test_latest_verdict_per_reviewer_counts_and_history_stays(store: Store) -> None:
    store.add_result(make_result(), "anna")
    first = store.record_verdict("anna", "1", "reject", "too strong")
    second = store.record_verdict("anna", 1, "approve", seconds=4.5)
    assert second.supersedes == first.id
    row = store.candidates()[0]
    assert (row.tally.approvals, row.tally.rejections) == (1, 0) and row.status == "approved"
    store.record_verdict("bob", "1", "reject")
    assert store.status("1") == "rejected"  # 1 against 1: not more approvals than rejections
    store.record_verdict("carl", "1", "skip")
    assert store.status("1") == "rejected"  # a skip counts neither way
    history = store.history("1")
    assert [(v.reviewer, v.verdict) for v in history] == [
        ("anna", "reject"), ("anna", "approve"), ("bob", "reject"), ("carl", "skip")]
    assert history[1].comment is None and history[1].seconds == 4.5
    assert [v.id for v in store.candidate(1).current] == [second.id, history[2].id, history[3].id]


def test_verdicts_cannot_be_edited_or_deleted_in_place(store: Store) -> None:
    store.add_result(make_result(), "anna")
    store.record_verdict("anna", "1", "approve")
    conn = raw_connection(store)  # even the database's owner, on a server
    for sql in ("UPDATE verdicts SET verdict = 'reject'", "DELETE FROM verdicts"):
        with pytest.raises(raw_errors(), match="append-only"):
            conn.execute(sql)
    assert conn.execute("SELECT verdict FROM verdicts").fetchall() == [("approve",)]
    conn.close()


def test_undo_walks_back_and_restores_what_was_replaced(store: Store) -> None:
    store.add_result(make_result(), "anna")
    v1 = store.record_verdict("anna", "1", "approve")
    store.record_verdict("anna", "2/1", "reject")
    v3 = store.record_verdict("anna", "1", "reject")
    store.record_verdict("bob", "1", "approve")  # other reviewers' verdicts are not touched

    u1 = store.undo("anna")
    assert u1 is not None and u1.undoes == v3.id and u1.target == Target(1) and u1.verdict == "approve"
    assert store.status("1") == "approved"
    u2 = store.undo("anna")
    assert u2 is not None and u2.target == Target(2, 0) and u2.verdict is None
    u3 = store.undo("anna")
    assert u3 is not None and u3.undoes == v1.id and u3.verdict is None
    assert store.undo("anna") is None
    assert store.undo("nobody-yet") is None
    row = store.candidates()[0]
    assert (row.tally.approvals, row.tally.rejections) == (1, 0)  # bob's approval only
    assert len(store.history()) == 7  # 4 verdicts + 3 undos: nothing was removed

    # after an undo, a new verdict and its undo come back to the undone state
    store.record_verdict("anna", "1", "skip")
    undone = store.undo("anna")
    assert undone is not None and undone.verdict is None


def test_sample_verdicts_and_effective_status(store: Store) -> None:
    """The paper's Fig. 3: one sample of depressed approved, the other rejected."""
    store.add_result(make_result(candidates=1, samples=2), "anna")
    store.record_verdict("anna", "1/1", "approve")
    store.record_verdict("anna", "1/2", "reject")
    row = store.candidates()[0]
    assert row.own_status == "pending" and row.status == "approved" and row.approved_samples == 1
    assert [s.status for s in store.candidate(1).samples] == ["approved", "rejected"]
    store.record_verdict("bob", "1", "reject")
    store.record_verdict("carl", "1", "reject")
    row = store.candidates()[0]
    assert row.status == "rejected" and row.approved_samples == 1  # the sample keeps its own verdict


def test_filters_and_the_reviewer_queue(store: Store) -> None:
    store.add_result(make_result(candidates=3), "anna")
    store.add_result(make_result("suspicious", candidates=2, pair=("anger", "disgust")), "anna")
    store.record_verdict("anna", "1", "approve")
    store.record_verdict("anna", "2", "reject")
    store.record_verdict("anna", "3/2", "reject")  # a rejected sample leaves its candidate pending
    store.record_verdict("bob", "3", "skip")
    assert [r.id for r in store.candidates(status="approved")] == [1]
    assert [r.id for r in store.candidates(status="rejected")] == [2]
    assert [r.id for r in store.candidates(status="pending")] == [3, 4, 5]
    assert [r.id for r in store.candidates(request_id=2)] == [4, 5]
    assert [r.id for r in store.candidates(unjudged_by="anna")] == [4, 5]
    store.undo("anna")
    assert [r.id for r in store.candidates(unjudged_by="anna")] == [3, 4, 5]
    with pytest.raises(StoreError, match="unknown status"):
        store.candidates(status="done")  # type: ignore[arg-type]


def test_unknown_targets_and_bad_input_are_clear(store: Store) -> None:
    store.add_result(make_result(candidates=1, samples=2), "anna")
    with pytest.raises(UnknownTargetError, match="no candidate 9"):
        store.record_verdict("anna", "9", "approve")
    with pytest.raises(UnknownTargetError, match="no sample 6.*1/1..1/2"):
        store.record_verdict("anna", "1/6", "approve")
    with pytest.raises(UnknownTargetError, match="not a candidate or sample id"):
        Target.parse("one")
    with pytest.raises(StoreError, match="unknown verdict"):
        store.record_verdict("anna", "1", "maybe")  # type: ignore[arg-type]
    with pytest.raises(StoreError, match="reviewer name"):
        store.record_verdict(" ", "1", "approve")
    with pytest.raises(StoreError, match="0 seconds or more"):
        store.record_verdict("anna", "1", "approve", seconds=-1)
    assert store.history() == []


def test_render_cache(store: Store) -> None:
    store.add_result(make_result(candidates=1, samples=2), "anna")
    sample = store.candidate(1).samples[1]
    assert store.cached_render(sample.id, "front", (256, 256), "makehuman@1") is None
    store.cache_render(sample.id, "front", (256, 256), "makehuman@1", PNG)
    store.cache_render("1/2", "front", (256, 256), "makehuman@1", PNG + b"2")  # replaces
    assert store.cached_render("1/2", "front", (256, 256), "makehuman@1") == PNG + b"2"
    assert store.cached_render("1/2", "left", (256, 256), "makehuman@1") is None
    assert store.cached_render("1/2", "front", (128, 128), "makehuman@1") is None
    with pytest.raises(StoreError, match="PNG"):
        store.cache_render("1/2", "front", (256, 256), "h", b"GIF89a")
    with pytest.raises(UnknownTargetError, match="renders belong to samples"):
        store.cache_render("1", "front", (256, 256), "h", PNG)
    assert store.clear_render_cache() == 1


def test_two_store_objects_on_one_file_see_each_other(target) -> None:
    with Store.open(target) as a, Store.open(target) as b:
        a.add_result(make_result(), "anna")
        b.record_verdict("bob", "1", "approve")
        assert a.status("1") == "approved"
        with Store.open(target, readonly=True) as r:
            assert [c.status for c in r.candidates()] == ["approved", "pending"]
            with pytest.raises(StoreError, match="read-only"):
                r.record_verdict("anna", "1", "approve")


def test_check_and_backup(store: Store, tmp_path) -> None:
    store.add_result(make_result(), "anna")
    store.record_verdict("anna", "1", "approve")
    report = store.check()
    assert report.ok and report.counts["verdicts"] == 1 and report.counts["samples"] == 4
    out = backup(store, tmp_path / "copy.sqlite3")
    with Store.open(out, readonly=True) as copy:
        assert copy.status("1") == "approved" and copy.check().ok
    with pytest.raises(StoreError, match="already exists"):
        backup(store, out)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []


def test_check_recounts_the_tallies_from_the_log(store: Store) -> None:
    store.add_result(make_result(), "anna")
    store.record_verdict("anna", "1", "approve")
    store.record_verdict("bob", "1/1", "reject")
    assert store.check().problems == ()
    conn = raw_connection(store)  # damage the derived table
    conn.execute("UPDATE tallies SET approvals = 3 WHERE sample_id = 0")  # behind the store's back
    conn.close()
    problems = store.check().problems
    assert len(problems) == 1 and "tally of 1 is (3, 0, 0) but the verdict log gives (1, 0, 0)" in problems[0]


def test_statuses_for_a_review_window(store: Store) -> None:
    store.add_result(make_result(candidates=2, samples=2), "anna")
    assert store.ensure_reviewer(" dora ") == "dora" and "dora" in store.reviewers()
    store.record_verdict("anna", "1", "approve")
    store.record_verdict("anna", "1/2", "reject")
    store.record_verdict("bob", "2/1", "approve")
    got = store.statuses("anna")
    assert got == {
        Target(1): ("approve", "approved"), Target(1, 0): (None, "approved"),
        Target(1, 1): ("reject", "rejected"), Target(2): (None, "approved"),
        Target(2, 0): (None, "approved"), Target(2, 1): (None, "pending"),
    }
    assert store.statuses("bob", "unanimous")[Target(2, 0)] == ("approve", "approved")
    assert store.status((2, 0)) == store.status("2/1") == "approved"
    # the same answers as the per-target API
    assert all(store.status(t) == s.status for t, s in got.items())


def test_data_version_moves_only_for_other_connections_writes(store: Store) -> None:
    # A window polls this to notice a colleague's verdicts; its own writes must not look foreign.
    v0 = store.data_version()
    store.add_result(make_result(), "ann")
    assert store.data_version() == v0
    with Store.open(store.location) as other:
        other.record_verdict("bob", Target(store.candidates()[0].id, None), "approve")
    store.wait_for_change(5.0, since=v0)  # a server's notification takes a moment to arrive
    assert store.data_version() != v0
