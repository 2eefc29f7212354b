"""The packaged FAP table, lexicon and library: they load, validate and say where numbers came from."""

import json

import pytest

from fapreview.core import authoring
from fapreview.core.errors import FapreviewError, LexiconError, LibraryError, ProfileError, UnknownTermError
from fapreview.core.faps import FAPS, UNIDIRECTIONAL, fap_number, fapu0_from_points
from fapreview.core.lexicon import ARCHETYPES, load_lexicon
from fapreview.core.library import load_library, parse_library
from fapreview.core.profile import Profile, round_half_away
from fapreview.core.reproduce import DEPRESSED


def test_fap_table():
    assert len(FAPS) == 68
    assert UNIDIRECTIONAL == {3, 14, 41, 42, 47}
    assert FAPS[3].name == "open_jaw" and FAPS[3].unit == "MNS" and FAPS[3].axis == (0, -1, 0)
    assert FAPS[31].feature_point == "4.1" and FAPS[31].axis == (0, 1, 0)
    # The face's own left is +x: stretch_l_cornerlip moves +x, stretch_r_cornerlip -x
    assert FAPS[6].axis == (1, 0, 0) and FAPS[7].axis == (-1, 0, 0)
    assert fap_number("open_jaw") == 3 and fap_number("F31") == 31
    with pytest.raises(FapreviewError):
        fap_number(69)


def test_fapu_from_points_and_the_1024_rule():
    pts = {"3.1": (0.03, 0.012, 0), "3.3": (0.03, 0.0, 0), "3.2": (-0.03, 0.011, 0),
           "3.4": (-0.03, 0.0, 0), "3.5": (0.032, 0.006, 0), "3.6": (-0.032, 0.006, 0),
           "9.15": (0, -0.044, 0), "2.2": (0, -0.064, 0), "8.3": (0.025, -0.066, 0),
           "8.4": (-0.025, -0.066, 0)}
    f = fapu0_from_points(pts)
    assert f.IRISD0_left == pytest.approx(0.012) and f.IRISD0_right == pytest.approx(0.011)
    assert f.ES0 == pytest.approx(0.064)
    assert f.ENS0 == pytest.approx(0.050)
    assert f.MNS0 == pytest.approx(0.020)
    assert f.MW0 == pytest.approx(0.050)
    assert f.unit(3) == pytest.approx(0.020 / 1024)      # MNS
    assert f.unit(19) == pytest.approx(0.012 / 1024)     # left eyelid: left IRISD
    assert f.unit(20) == pytest.approx(0.011 / 1024)
    assert f.unit(48) == 1e-5                            # AU
    swapped = dict(pts, **{"8.3": pts["8.4"], "8.4": pts["8.3"]})
    with pytest.raises(FapreviewError, match="MW0"):
        fapu0_from_points(swapped)
    with pytest.raises(FapreviewError, match="missing"):
        fapu0_from_points({"3.1": (0, 0, 0)})


def test_lexicon_holds_the_paper_and_marks_provisional_entries():
    lx = load_lexicon()
    assert (lx["depressed"].activation, lx["depressed"].evaluation) == (-0.3, -2.5)
    assert set(lx.anchors) == set(ARCHETYPES)
    assert {t for t in lx if lx[t].provisional} == {"disgusted", "guilty"}
    assert all(lx[t].reason for t in lx if lx[t].provisional)
    assert lx["worried"].category == lx["terrified"].category == "fear"
    assert lx["depressed"].pair == lx["guilty"].pair == ("fear", "sadness")
    assert lx["suspicious"].pair == ("anger", "disgust")
    assert all(lx[t].source for t in lx)


def test_unknown_word_suggests_the_nearest():
    with pytest.raises(UnknownTermError) as info:
        load_lexicon().lookup("suspicous")
    assert info.value.suggestions[0] == "suspicious"
    assert "suspicious" in str(info.value)


def test_user_lexicon_adds_and_overrides(tmp_path):
    user = tmp_path / "mine.json"
    user.write_text(json.dumps({"format": "fapreview-lexicon", "version": 1, "entries": [
        {"term": "disgusted", "activation": -0.5, "evaluation": -2.9, "anchor_of": "disgust",
         "source": "our lab's rating, 2026"},
        {"term": "bored", "activation": -1.5, "evaluation": -0.8, "source": "our lab's rating"},
        {"term": "worried", "remove": True}]}))
    lx = load_lexicon(user)
    assert lx["disgusted"].activation == -0.5 and not lx["disgusted"].provisional
    assert lx["disgusted"].origin == str(user)
    assert "bored" in lx and lx.anchors["disgust"].term == "disgusted"
    assert "worried" not in lx and "worried" in load_lexicon()
    assert lx.digest != load_lexicon().digest


@pytest.mark.parametrize("body, message", [
    ("{", "not valid JSON"),
    ('{"format": "other"}', "not a lexicon"),
    ('{"format": "fapreview-lexicon", "entries": [{"term": "x", "activation": 1, "evaluation": 1}]}',
     "source"),
    ('{"format": "fapreview-lexicon", "entries": [{"term": "x", "activation": NaN, "evaluation": 1, "source": "s"}]}',
     "finite"),
    ('{"format": "fapreview-lexicon", "entries": [{"term": "x", "activation": 9, "evaluation": 1, "source": "s"}]}',
     "outside"),
    ('{"format": "fapreview-lexicon", "entries": [{"term": "x", "activation": 1, "evaluation": 1, "source": "s", "provisional": true}]}',
     "reason"),
    ('{"format": "fapreview-lexicon", "entries": [{"term": "x", "activation": 1, "evaluation": 1, "source": "s", "pair": ["fear", "fear"]}]}',
     "two different"),
])
def test_bad_lexicon_files(tmp_path, body, message):
    f = tmp_path / "lex.json"
    f.write_text(body)
    with pytest.raises(LexiconError, match=message) as info:
        load_lexicon(f)
    assert str(f) in str(info.value)


def test_library_loads_with_provenance():
    lib = load_library()
    assert set(lib) == set(ARCHETYPES)
    for archetype in ARCHETYPES:
        assert len(lib[archetype]) >= 2
    for p in lib.all_profiles():
        assert p.provenance["source"] and p.provenance["kind"] in ("published", "authored")
        if p.provenance["kind"] == "authored":
            assert p.provenance["action_units"] and p.provenance["ranges"]
    published = {p.name for p in lib.all_profiles() if p.provenance["kind"] == "published"}
    assert published == {"fear-0", "sadness-0"}
    assert dict(lib["fear"][0].faps) == authoring.TABLE2["fear"]
    assert set(lib["fear"][0].faps) == set(DEPRESSED)


def test_packaged_library_is_what_its_recipe_builds():
    # The library is derived by code from the AU table, not typed in: rebuilding gives it back.
    lib = load_library()
    rebuilt = parse_library(json.dumps(authoring.build_library_dict()), "rebuilt")
    assert lib.to_dict()["profiles"] == rebuilt.to_dict()["profiles"]


def test_authored_values_follow_the_au_table():
    # joy-0 = AU6 + AU12: FAP 21 close_b_l_eyelid: AU6 100 -> [75, 125] (+/- 25 %); FAP 41
    # lift_l_cheek gets 400 from AU6 alone, more than a face lifts its cheek: the revision scales
    # it (factor in revisions.json) before the range is made, and the provenance keeps the sum
    joy0 = load_library()["joy"][0]
    assert joy0.faps[21] == (75, 125)
    prov = joy0.provenance
    assert prov["revision"]["values_as_summed"]["41"] == 400.0
    k = prov["revision"]["scaled"]["41"]
    assert 0 < k < 1 and "cheek point" in prov["revision"]["reason"]
    v = 400 * k
    assert joy0.faps[41] == (round_half_away(v - max(0.25 * v, 20)), round_half_away(v + max(0.25 * v, 20)))


def test_only_authored_profiles_are_revised():
    lib = load_library()
    revised = {p.name for p in lib.all_profiles() if "revision" in p.provenance}
    assert revised and not revised & {"fear-0", "sadness-0"}
    assert revised <= {f"{a}-{i}" for a, i, *_ in authoring.RECIPES}


def test_library_flag_loads_another_file(tmp_path):
    f = tmp_path / "lib.json"
    f.write_text(json.dumps({"format": "fapreview-library", "version": 1, "profiles": [
        {"id": "fear-0", "archetype": "fear", "index": 0, "faps": {"3": [100, 200]},
         "provenance": {"source": "EURASIP 2002, table 3"}}]}))
    lib = load_library(f)
    assert list(lib) == ["fear"] and lib["fear"][0].faps[3] == (100, 200)
    with pytest.raises(LibraryError, match="has no profile of 'sadness'"):
        lib.profiles_of("sadness")


@pytest.mark.parametrize("faps, message", [
    ({"3": [200, 100]}, "above upper bound"),
    ({"3": [-10, 100]}, "unidirectional"),
    ({"3": [1.5, 100]}, "not an integer"),
    ({"3": [float("nan"), 100]}, "finite"),
    ({"3": [0, float("inf")]}, "finite"),
    ({"70": [0, 1]}, "does not exist"),
    ({"2": [0, 1]}, "high level"),
    ({"1": [0, 1]}, "high level"),
    ({"3": [1]}, "two numbers"),
])
def test_profile_validation_names_profile_and_fap(faps, message):
    with pytest.raises(ProfileError, match=message) as info:
        Profile.create("lab-7", faps)
    assert "lab-7" in str(info.value)


def test_bad_library_file_names_the_file(tmp_path):
    f = tmp_path / "lib.json"
    f.write_text(json.dumps({"format": "fapreview-library", "version": 1, "profiles": [
        {"id": "x", "archetype": "fear", "index": 0, "faps": {"3": [300, 100]},
         "provenance": {"source": "s"}}]}))
    with pytest.raises(LibraryError, match="above upper bound") as info:
        load_library(f)
    assert str(f) in str(info.value) and "'x'" in str(info.value)
    f.write_text(json.dumps({"format": "fapreview-library", "version": 1, "profiles": [
        {"id": "x", "archetype": "fear", "index": 0, "faps": {"3": [1, 2]}}]}))
    with pytest.raises(LibraryError, match="provenance"):
        load_library(f)
