"""Issue #13, "Bad input never gets in": one bound for every FAP value and range (BOUNDS in
core/values.py), and the keys that name a FAP. Each test is a class of input that got in before."""

from __future__ import annotations

import pytest

from bad_input_helpers import lexicon_file, library_text, word
from fapreview.core.correction import Correction, CorrectionError
from fapreview.core.errors import LibraryError, ProfileError
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import parse_library
from fapreview.core.profile import Profile
from fapreview.core.values import BOUNDS, check_values

def test_the_bound_is_eight_times_the_practical_range_or_half_a_turn():
    assert BOUNDS[3] == 8 * 1080 and BOUNDS[31] == 8 * 900
    assert BOUNDS[23] == BOUNDS[48] == 314159     # pi in 1e-5 rad
    assert BOUNDS[29] == 8 * 1024                 # the pupils: no practical range, 8 FAPU0
    assert set(BOUNDS) == set(range(3, 69))


@pytest.mark.parametrize("faps", [{"3": [100000, 100000]}, {"31": [-10**23, 0]},
                                  {"29": [0, 8193]}, {"48": [0, 314160]}])
def test_a_library_beyond_the_bound_is_refused(faps):
    with pytest.raises(LibraryError, match="bound"):
        parse_library(library_text(faps), "lib.json")


def test_values_at_the_bound_are_legal():
    Profile.create("p", {3: (0, 8640), 31: (-7200, 7200), 48: (-314159, 314159)})
    assert check_values({3: 8640, 48: -314159})  # legal, but warned about


@pytest.mark.parametrize("anchor", [0.01, 1e-300])
def test_the_rules_clip_a_range_at_the_bound_and_say_so(tmp_path, library, anchor):
    # a user anchor at activation 0.01: under signed ratios r = 2.5 / 0.01 = 250 (or 2.5e300)
    lx = load_lexicon(lexicon_file(tmp_path, word("calmfear", anchor, -2.0, anchor_of="fear")))
    request = Request(activation=2.5, evaluation=-2.0, pair=("fear", "anger"),
                      options=Options(activation="signed", clamp=True))
    cand = generate(request, lx, library).candidates[0]
    assert cand.faps[3] == (BOUNDS[3], BOUNDS[3])  # fear's open_jaw [400, 560] x 250 / 2
    assert any("bound" in n for n in cand.trace[3].notes)
    Profile.create("again", cand.faps)


def test_a_correction_keeps_the_bound():
    with pytest.raises(CorrectionError, match="bound"):
        Correction("too wide", values={3: 100000})
    with pytest.raises(CorrectionError, match="bound"):
        Correction("too wide", ranges={3: (0, 10**23)})


def test_one_fap_under_two_keys_is_refused():
    with pytest.raises(ProfileError, match="FAP 3 .* twice"):
        Profile.create("p", {"3": [100, 200], "03": [300, 400]})


@pytest.mark.parametrize("key", ["\u00b2", "\u0663", "\uff13"])  # superscript 2, Arabic 3, fullwidth 3
def test_only_ascii_digits_name_a_fap(key):
    with pytest.raises(ProfileError, match="not a FAP number"):
        Profile.create("p", {key: [0, 10]})
