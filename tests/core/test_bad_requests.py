"""Issue #13, "Bad input never gets in": requests (a point, a word, every numeric option) and what
the rules make of them. Each test is a class of input that got in, or gave a misleading answer, before."""

from __future__ import annotations

import pytest

from bad_input_helpers import lexicon_file, word
from fapreview.core.errors import FapreviewError, RuleError
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon

# ----------------------------------------------------------- 1. points off Whissell's scale
@pytest.mark.parametrize("a, e", [(99, 99), (1e308, 1e308), (-3.6, 0.5), (0.5, 4)])
def test_a_point_off_whissells_scale_is_refused_like_a_lexicon_entry(lexicon, library, a, e):
    with pytest.raises(RuleError, match="outside Whissell's scale"):
        generate(Request(activation=a, evaluation=e), lexicon, library)


@pytest.mark.parametrize("options, match", [
    ({"length_factor": 1e300}, "length factor"), ({"length_factor": 10.5}, "length factor"),
    ({"sigma_divisor": 1e-300}, "sigma divisor"), ({"sigma_divisor": 1e300}, "sigma divisor"),
    ({"seed": 2**64}, "seed"), ({"clamp": "yes"}, "clamp"), ({"length_factor": True}, "length factor"),
])
def test_every_numeric_option_has_bounds(options, match):
    with pytest.raises(RuleError, match=match):
        Options(**options)


# ----------------------------------------------------------- 2. a ratio of 0: the neutral face
@pytest.mark.parametrize("activation", ["signed", "magnitude"])
def test_an_activation_of_zero_never_passes_as_the_word(lexicon, library, activation):
    opts = Options(activation=activation)
    with pytest.raises(RuleError, match="neutral face"):
        generate(Request(activation=0.0, evaluation=-2.0, options=opts), lexicon, library)


def test_a_word_at_activation_zero_is_refused_too(tmp_path, library):
    lx = load_lexicon(lexicon_file(tmp_path, word("blank", 0.0, -2.0)))
    with pytest.raises(RuleError, match="neutral face"):
        generate(Request(term="blank", options=Options(activation="signed")), lx, library)


# ----------------------------------------------------------- 10. an empty word
@pytest.mark.parametrize("term", ["", "   "])
def test_an_empty_word_is_called_empty(lexicon, library, term):
    with pytest.raises(FapreviewError, match="empty") as info:
        generate(Request(term=term), lexicon, library)
    assert "did you mean" not in str(info.value)


def test_an_endless_word_is_refused(lexicon, library):
    with pytest.raises(FapreviewError, match="characters"):
        generate(Request(term="x" * 10_000), lexicon, library)


# ----------------------------------------------------------- 11. a point on an archetype's angle
def test_a_point_on_an_archetypes_angle_gives_its_own_profiles(lexicon, library):
    on = generate(Request(activation=1.4, evaluation=-2.0), lexicon, library)  # afraid's point
    assert on.context["mode"] == "same category" and on.context["category"] == "fear"
    assert [dict(c.faps) for c in on.candidates] == [dict(p.faps) for p in library["fear"]]
    assert any("fear's angle" in n for n in on.context["notes"])
    assert all(any("fear's angle" in n for n in t.notes) for t in on.candidates[0].trace.values())


def test_the_other_end_of_a_named_arc_too(lexicon, library):
    # surprised (3.0, 2.5) halved: the same angle, at the end (t = 1) of the arc from joy
    result = generate(Request(activation=1.5, evaluation=1.25, pair=("joy", "surprise")),
                      lexicon, library)
    assert result.context["category"] == "surprise"
    r = (1.5 + 4) / (3.0 + 4)
    assert result.context["r"] == pytest.approx(r)
    assert [c.id for c in result.candidates] == [f"surprise{i}" for i in range(len(library["surprise"]))]


def test_a_clamped_point_still_follows_the_rules(lexicon, library):
    clamped = generate(Request(term="delighted", pair=("fear", "sadness"),
                               options=Options(clamp=True)), lexicon, library)
    assert clamped.context["mode"] == "pair"
