"""The correction memory (both engines): a word whose corrected profile the panel approved is
offered that profile again the next time it is generated, marked as remembered, and so is a
point near it; what the panel did not approve, or a far point, is not offered; and the fit counts
a remembered profile once."""

from __future__ import annotations

from pathlib import Path

import pytest

from fapreview.cli.main import main
from fapreview.core.correction import Correction
from fapreview.core.generate import Candidate, Options, Request, generate
from fapreview.core.memory import KIND
from fapreview.review.rule_fit import collect
from fapreview.review.store import Store


def _corrected(store: Store, lexicon, library, approve: bool = True) -> int:
    """Depressed stored, its first candidate's open_jaw corrected; the revision's id."""
    store.add_result(generate(Request("depressed", options=Options(samples=1)), lexicon, library),
                     "anna")
    revised = store.add_revision("anna", 1, Correction("jaw too open", ranges={3: (100, 150)}),
                                 samples=1)
    if approve:
        for who in ("anna", "bob"):
            store.record_verdict(who, revised.id, "approve")
    return revised.id


def _again(store: Store, lexicon, library, request: Request,
           remember: bool = True) -> tuple[Candidate, ...]:
    request_id = store.add_result_once(generate(request, lexicon, library), "anna",
                                       remember=remember)
    return store.result(request_id).candidates


def test_the_panel_starts_where_it_ended(store: Store, lexicon, library) -> None:
    revision = _corrected(store, lexicon, library)
    offered = _again(store, lexicon, library, Request("depressed", options=Options(seed=5)))
    rules, remembered = offered[:4], offered[4:]
    assert [c.profile.provenance["kind"] for c in rules] == ["generated"] * 4
    assert len(remembered) == 1
    memo = remembered[0]
    assert memo.id == f"fear0+sadness0.r{store.lineage(revision)[-1].revision_id}.mem{revision}"
    assert memo.faps[3] == (100, 150) and memo.faps == store.candidate(revision).candidate.faps
    assert memo.profile.provenance["kind"] == KIND
    assert memo.profile.provenance["remembered"]["candidate"] == revision
    assert all(any("remembered" in n for n in e.notes) for e in memo.trace.values())
    assert len(memo.samples) == 4  # drawn as the request's own are


def test_a_near_point_is_offered_it_and_a_far_one_is_not(store: Store, lexicon, library) -> None:
    revision = _corrected(store, lexicon, library)
    near = _again(store, lexicon, library, Request(None, -0.35, -2.4, ("fear", "sadness")))
    far = _again(store, lexicon, library, Request(None, -1.0, -2.3, ("fear", "sadness")))
    assert [c.id.endswith(f".mem{revision}") for c in near].count(True) == 1
    assert not any(".mem" in c.id for c in far)


def test_only_what_the_panel_approved_is_remembered(store: Store, lexicon, library) -> None:
    _corrected(store, lexicon, library, approve=False)
    offered = _again(store, lexicon, library, Request("depressed", options=Options(seed=5)))
    assert len(offered) == 4
    store.record_verdict("anna", 5, "approve")
    assert len(_again(store, lexicon, library, Request("depressed", options=Options(seed=6)),
                      remember=False)) == 4
    assert len(_again(store, lexicon, library, Request("depressed", options=Options(seed=7)))) == 5


def test_the_fit_counts_a_remembered_profile_once(store: Store, lexicon, library) -> None:
    revision = _corrected(store, lexicon, library)
    offered = _again(store, lexicon, library, Request("depressed", options=Options(seed=5)))
    memo = store.candidates(request_id=2)[-1]
    assert memo.key == offered[-1].id
    store.record_verdict("anna", memo.id, "approve")  # approved unchanged: the same profile
    again = store.add_revision("anna", memo.id, Correction("a little less", ranges={3: (90, 140)}),
                               samples=0)
    store.record_verdict("anna", again.id, "approve")  # corrected further: new information
    found = collect(store)
    assert sorted(e.candidate_id for e in found.examples) == [revision, again.id]
    assert [s for s in found.skipped if f"candidate {memo.id}:" in s] == [
        f"candidate {memo.id}: offered by the correction memory and approved unchanged: the "
        f"panel's profile counts once, as candidate {revision}"]
    further = next(e for e in found.examples if e.candidate_id == again.id)
    first = next(e for e in found.examples if e.candidate_id == revision)
    assert further.inputs == first.inputs  # the rules' inputs of the candidate first corrected


def test_review_add_says_which_candidates_are_remembered(target: str | Path, lexicon, library,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    with Store.open(target) as store:
        _corrected(store, lexicon, library)
    assert main(["review", "add", "depressed", "--seed", "3", "--db", str(target),
                 "--reviewer", "anna"]) == 0
    out = capsys.readouterr().out
    assert "5 candidates stored" in out
    assert [line for line in out.splitlines() if "remembered" in line] == [
        next(line for line in out.splitlines() if ".mem5" in line)]
    assert main(["review", "add", "depressed", "--seed", "4", "--no-memory", "--db", str(target),
                 "--reviewer", "anna"]) == 0
    assert "4 candidates stored" in capsys.readouterr().out
