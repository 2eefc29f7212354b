"""What a correction makes, as data: a revision's trace and fresh samples, the FAP diff's round
trip, the corrected library profile (its name, provenance and place on the wheel), and a library
with the store's corrected profiles added."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fapreview.core.correction import FapChange
from fapreview.cli.correction_words import parse_correction
from fapreview.core.errors import LibraryError, RuleError
from fapreview.core.library import Library, load_library, profile_to_dict
from fapreview.core.profile import Profile
from fapreview.core.revision import (CORRECTION_RULE, changes_from_list, changes_to_list,
                                     chain_root, corrected_profile, draw_options, fresh_samples,
                                     revision_name, revision_trace, with_profiles)
from fapreview.core.rules import TraceEntry
from fapreview.core.sampling import MAX_SEED, sample_seed, sample_values

PARENT = Profile.create("sadness-0", {19: (-265, -41), 20: (-270, -52), 31: (30, 140)}, "sadness", 0,
                        {"kind": "published", "source": "Table 2"})
ranges = st.integers(-500, 500).flatmap(lambda lo: st.tuples(st.just(lo), st.integers(lo, 500)))
maybe = st.none() | ranges
faps = st.sampled_from([5, 19, 20, 31, 33, 50])


def test_names_and_draw_options() -> None:
    assert revision_name("fear0+sadness0", 5) == "fear0+sadness0.r5"
    assert draw_options(3, 7, 6) == (3, 7, 6.0)
    samples, seed, sigma = draw_options(0, None, 2.5)
    assert (samples, sigma) == (0, 2.5) and 0 <= seed <= MAX_SEED
    for args, said in (((1001, 1, 6.0), "samples per candidate must be 0-1000"),
                       ((1, -1, 6.0), "the seed must be a whole number"),
                       ((1, 1, 0.5), "sigma divisor must be a number from 1 to 100")):
        with pytest.raises(RuleError, match=said):
            draw_options(*args)


def test_fresh_samples_put_the_edited_one_first_and_draw_the_rest_from_the_seed() -> None:
    out = fresh_samples(PARENT, 2, 11, 6.0, {31: 100, 19: -50, 20: -60}, edited_seed=42)
    assert (out[0].seed, dict(out[0].values)) == (42, {19: -50, 20: -60, 31: 100})
    assert [s.seed for s in out[1:]] == [sample_seed(11, 0, 0), sample_seed(11, 0, 1)]
    assert dict(out[2].values) == dict(sample_values(PARENT, sample_seed(11, 0, 1), 6.0))
    assert fresh_samples(PARENT, 2, 11, 6.0) == out[1:]  # the same seed, the same draws
    assert fresh_samples(PARENT, 0, 11, 6.0) == ()


@settings(max_examples=60, deadline=None)
@given(st.dictionaries(faps, ranges, min_size=1), st.integers(0, 8), st.integers(0, MAX_SEED),
       st.floats(1, 100))
def test_every_fresh_sample_lies_in_the_corrected_ranges(ranges_: dict, n: int, seed: int,
                                                         sigma: float) -> None:
    profile = Profile.create("p", ranges_)
    out = fresh_samples(profile, n, seed, sigma)
    assert len(out) == n
    for sample in out:
        assert set(sample.values) == set(profile.faps)
        assert all(lo <= sample.values[f] <= hi for f, (lo, hi) in profile.faps.items())


@given(st.dictionaries(faps, st.tuples(maybe, maybe)).map(
    lambda d: [FapChange(f, b, a) for f, (b, a) in sorted(d.items()) if b != a]))
def test_a_diff_round_trips_through_its_stored_form(changes: list[FapChange]) -> None:
    assert changes_from_list(changes_to_list(changes)) == tuple(changes)


@given(st.dictionaries(faps, ranges), st.dictionaries(faps, st.tuples(maybe, maybe)))
def test_the_revision_trace_keeps_the_rules_entries_and_names_each_correction(parent_ranges: dict,
                                                                              edits: dict) -> None:
    parent = {f: TraceEntry(f, "rule 4", (r, None), (1.0, None), (1.0, None), r, r)
              for f, r in parent_ranges.items()}
    changes = [FapChange(f, b, a) for f, (b, a) in sorted(edits.items()) if b != a]
    trace = revision_trace(parent, changes, "by anna: why")
    assert list(trace) == sorted(set(parent) | {c.fap for c in changes})
    changed = {c.fap: c for c in changes}
    for fap, entry in trace.items():
        if fap in changed:
            c = changed[fap]
            assert (entry.rule, entry.inputs, entry.result, entry.notes) == (
                CORRECTION_RULE, (c.before, None), c.after, ("by anna: why",))
        else:
            assert entry is parent[fap]


def test_a_corrected_library_profile() -> None:
    changes = parse_correction("droop", ["19=20:120"]).revise(PARENT, "x", {}).changes
    made = corrected_profile(3, profile_to_dict(PARENT), {19: (20, 120), 20: (-270, -52), 31: (30, 140)},
                             ("anna", "2024-05-01T10:00:00.000Z"), "droop", changes)
    assert (made.name, made.archetype, made.index) == ("sadness-0.r3", "sadness-0.r3", 0)
    assert made.provenance["source"] == "corrected by anna from sadness-0: droop"
    assert made.provenance["changes"] == [{"fap": 19, "name": "close_t_l_eyelid", "kind": "changed",
                                           "before": [-265, -41], "after": [20, 120]}]
    again = corrected_profile(7, profile_to_dict(made), {19: (20, 100)}, ("bob", "t"), "less", ())
    assert (again.name, chain_root(again), again.provenance["archetype"]) == ("sadness-0.r7",
                                                                              "sadness-0", "sadness")
    library = Library([PARENT, made, again])
    assert [library.wheel_emotion(e) for e in ("sadness", "sadness-0.r3", "sadness-0.r7", "joy")] == [
        "sadness", "sadness", "sadness", "joy"]


def test_a_library_with_the_stores_corrected_profiles() -> None:
    base = load_library()
    made = corrected_profile(1, profile_to_dict(base.profiles_of("sadness")[0]), {19: (20, 120)},
                             ("anna", "t"), "droop", ())
    added = with_profiles(base, [made], "the store")
    assert added["sadness-0.r1"] == (made,) and added.origin.endswith(" + the store")
    assert with_profiles(added, [made], "the store") is added  # held already: nothing added
    assert with_profiles(base, [], "the store") is base
    other = Profile.create(made.name, {19: (0, 5)}, made.name, 0, made.provenance)
    with pytest.raises(LibraryError, match="sadness-0.r1 differs from the library's profile"):
        with_profiles(added, [other], "the store")
