"""Corrected profiles of the archetype library on both engines: the paper's sadness-0 (whose lid
FAPs 19-22 are negative and open the eyes) corrected by an expert is stored with its provenance,
exported as a library file that ``--library`` and ``--add-library`` load, takes sadness's place
on the wheel in a pair, and can itself be corrected again; bad input is refused, nothing stored."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fapreview.core.correction import CorrectionError, FapChange
from fapreview.cli.correction_words import parse_correction
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library
from fapreview.core.revision import with_profiles
from fapreview.review.errors import ExportError, StoreError
from fapreview.review.profile_revisions import library_text, write_library
from fapreview.review.store import Store

#: The lids close a little instead of opening: 19-22 from [-265, -41] / [-270, -52] to [20, 120].
LIDS = parse_correction("the lids should droop, not open", ["19=20:120", "20=20:120"],
                        drops=["21", "22"])


def sadness0():
    return load_library().profiles_of("sadness")[0]


def test_a_corrected_profile_is_stored_with_its_provenance(store: Store) -> None:
    row = store.correct_archetype("anna", sadness0(), LIDS)
    profile = row.profile
    assert (row.id, row.name, row.reviewer, row.parent_name) == (1, "sadness-0.r1", "anna", "sadness-0")
    assert dict(profile.faps) == {19: (20, 120), 20: (20, 120), 31: (30, 140), 32: (26, 134)}
    assert (profile.archetype, profile.index) == ("sadness-0.r1", 0)
    prov = profile.provenance
    assert prov["source"] == "corrected by anna from sadness-0: the lids should droop, not open"
    assert (prov["kind"], prov["root"], prov["archetype"], prov["at"]) == (
        "corrected", "sadness-0", "sadness", row.created)
    assert prov["parent"]["faps"]["19"] == [-265, -41]  # the profile as it was, with its source
    assert prov["parent"]["provenance"]["source"].startswith("Raouzaiou et al., Table 2")
    assert row.changes == (FapChange(19, (-265, -41), (20, 120)), FapChange(20, (-270, -52), (20, 120)),
                           FapChange(21, (-265, -41), None), FapChange(22, (-270, -52), None))
    assert store.corrected_profiles() == [row] and store.check().ok


def test_a_correction_of_a_corrected_profile_names_its_root(store: Store) -> None:
    first = store.correct_archetype("anna", sadness0(), LIDS)
    again = store.correct_archetype("bob", first.profile, parse_correction("brows", ["31=40:100"]))
    assert again.name == "sadness-0.r2" and again.parent_name == "sadness-0.r1"
    prov = again.profile.provenance
    assert (prov["root"], prov["archetype"], prov["corrected_from"]) == ("sadness-0", "sadness",
                                                                         "sadness-0.r1")
    assert prov["parent"]["provenance"]["source"].startswith("corrected by anna from sadness-0")
    uid = "1e0a3c9f-8b7d-4d44-a8a5-0b9e6f7f3a11"
    made = store.correct_archetype("carl", sadness0(), LIDS, uuid=uid)
    assert store.correct_archetype("carl", sadness0(), LIDS, uuid=uid) == made  # sent again: once
    assert [r.name for r in store.corrected_profiles()] == ["sadness-0.r1", "sadness-0.r2",
                                                            "sadness-0.r3"]


def test_the_export_loads_as_a_library_and_takes_sadness_place_on_the_wheel(
        store: Store, tmp_path: Path) -> None:
    store.correct_archetype("anna", sadness0(), LIDS)
    out = write_library(library_text(store.corrected_profiles(), 5), tmp_path / "corrected.json")
    alone = load_library(out)
    assert list(alone) == ["sadness-0.r1"] and alone.wheel_emotion("sadness-0.r1") == "sadness"
    added = load_library(None, [out])
    assert set(added) == {"anger", "disgust", "fear", "joy", "sadness", "surprise", "sadness-0.r1"}
    lexicon = load_lexicon()
    options = Options(samples=1)
    ours = generate(Request("depressed", pair=("fear", "sadness-0.r1"), options=options), lexicon, added)
    theirs = generate(Request("depressed", pair=("fear", "sadness"), options=options), lexicon, added)
    for key in ("t", "r1", "r2", "w1", "w2", "omega2"):  # the same place on the wheel as sadness
        assert ours.context[key] == theirs.context[key]
    assert [c.id for c in ours.candidates] == ["fear0+sadness-0.r10", "fear1+sadness-0.r10"]
    assert ours.candidates[0].profile.provenance["from"] == ["fear-0", "sadness-0.r1"]
    # fear-0's lids are negative (-630..-570): with sadness-0's (negative too) the rules keep them,
    # with the corrected (positive) ones they contradict and rule 3 drops them
    assert {19, 20} <= set(theirs.candidates[0].faps)
    mine = ours.candidates[0].trace
    assert (mine[19].rule, mine[19].result, mine[20].rule, mine[20].result) == ("rule 3", None,
                                                                                "rule 3", None)
    assert with_profiles(load_library(), [r.profile for r in store.corrected_profiles()],
                         "the store").digest == added.digest
    write_library(library_text(store.corrected_profiles(), 5), out)  # an earlier export: replaced
    (tmp_path / "mine.json").write_text("{}")
    with pytest.raises(ExportError, match="is not an export of corrected profiles"):
        write_library(library_text(store.corrected_profiles(), 5), tmp_path / "mine.json")
    assert (tmp_path / "mine.json").read_text() == "{}"


def test_bad_input_is_refused_and_nothing_is_stored(store: Store, tmp_path: Path) -> None:
    with pytest.raises(CorrectionError, match="sadness-0 is a library profile, which has no sample"):
        store.correct_archetype("anna", sadness0(), parse_correction("x", ["19=0:10"], ["19=5"]))
    with pytest.raises(CorrectionError, match="the correction changes nothing"):
        store.correct_archetype("anna", sadness0(), parse_correction("x", ["19=-265:-41"]))
    with pytest.raises(CorrectionError, match="FAP 3 .open_jaw. is not in 'sadness-0'"):
        store.correct_archetype("anna", sadness0(), parse_correction("x", drops=["3"]))
    with pytest.raises(StoreError, match="takes the core's Profile and Correction"):
        store.correct_archetype("anna", "sadness-0", LIDS)  # type: ignore[arg-type]
    assert store.corrected_profiles() == [] and store.check().counts["profile_revisions"] == 0
    with pytest.raises(ExportError, match="no profile of the library has been corrected"):
        library_text(store.corrected_profiles(), 5)
    row = store.correct_archetype("anna", sadness0(), LIDS)
    clash = json.loads(library_text([row], 5))
    clash["profiles"][0]["faps"]["19"] = [0, 5]
    (tmp_path / "clash.json").write_text(json.dumps(clash))
    with pytest.raises(Exception, match="sadness-0.r1 differs from the library's profile"):
        with_profiles(load_library(None, [tmp_path / "clash.json"]), [row.profile], "the store")
