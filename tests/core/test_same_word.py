"""Issue #21 (1, 2, 7, 8): a word is one thing whatever its letter case, its spaces and its
Unicode form, at every entry point of the core (the lexicon, a request, a pair, the library), and
a word that holds what cannot be seen is refused with what and where. (Through the core's public
functions only, so that each test also runs, and fails, on a fapreview without ``core.words``.)"""

from __future__ import annotations

import json
import unicodedata

import pytest

from bad_input_helpers import lexicon_file, library_text, word
from fapreview.core.errors import LexiconError, LibraryError, RuleError
from fapreview.core.generate import Options, Request, generate
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library, parse_library

TRES_NFC = unicodedata.normalize("NFC", "très")  # 4 code points
TRES_NFD = unicodedata.normalize("NFD", "très")  # 5: "e" and U+0300


# ------------------------------------------------------------------------------- 1. lexicon
def test_a_lexicon_giving_one_word_in_two_unicode_forms_is_refused(tmp_path):
    f = lexicon_file(tmp_path, word(TRES_NFC, 0.5, -1.0), word("bored", -1.5, -0.8),
                     word(TRES_NFD, 1.0, 1.0))
    with pytest.raises(LexiconError) as info:
        load_lexicon(f)
    assert (f"gives 'très' twice (entries 1 and 3) (as {TRES_NFC!r} and {TRES_NFD!r}: one word "
            "typed in two Unicode forms") in str(info.value)


def test_a_lexicon_giving_one_word_in_two_letter_cases_is_refused(tmp_path):
    f = lexicon_file(tmp_path, word("Bored", -1.5, -0.8), word("BORED", -1.0, -0.8))
    with pytest.raises(LexiconError, match="gives 'bored' twice"):
        load_lexicon(f)


@pytest.mark.parametrize("typed", [TRES_NFC, TRES_NFD, "TRÈS", "  très ",
                                   unicodedata.normalize("NFD", "TRÈS")])
def test_a_word_is_found_whatever_form_it_is_typed_in(tmp_path, library, typed):
    lexicon = load_lexicon(lexicon_file(tmp_path, word(TRES_NFD, 0.5, -1.0)))
    assert lexicon.lookup(typed).term == TRES_NFC  # kept composed, whatever the file held
    assert typed in lexicon
    result = generate(Request(typed, options=Options(samples=0)), lexicon, library)
    assert result.request.term == TRES_NFC  # the lexicon's spelling: one request, one label


def test_a_user_entry_overrides_a_packaged_word_typed_another_way(tmp_path):
    lexicon = load_lexicon(lexicon_file(tmp_path, word("DEPRESSED", -0.5, -2.0)))
    assert [t for t in lexicon if t.lower() == "depressed"] == ["depressed"]
    assert lexicon.lookup("depressed").activation == -0.5


@pytest.mark.parametrize("bad, where", [
    ("depre\u200bssed", "entry 2: the word 'depre\\u200bssed' holds U+200B ZERO WIDTH SPACE"),
    ("tab\there", "entry 2: the word 'tab\\there' holds U+0009, a control character, at "
                  "character 4"),
])
def test_a_lexicon_term_that_cannot_be_seen_is_refused_naming_its_entry(tmp_path, bad, where):
    f = lexicon_file(tmp_path, word("bored", -1.5, -0.8), word(bad))
    with pytest.raises(LexiconError) as info:
        load_lexicon(f)
    assert str(info.value).startswith(f"{f}: {where}")


# ------------------------------------------------------------------------------ 2. requests
@pytest.mark.parametrize("typed", [" depressed ", "DEPRESSED", "Depressed", "depressed\u00a0"])
def test_a_request_keeps_one_form_of_its_word(lexicon, library, typed):
    request = Request(typed, options=Options(samples=1))
    assert request.term == "depressed"
    assert request.as_dict() == Request("depressed", options=Options(samples=1)).as_dict()
    assert generate(request, lexicon, library).request.label.text == "depressed"


def test_a_request_refuses_a_word_that_cannot_be_seen():
    with pytest.raises(RuleError, match="U\\+200B ZERO WIDTH SPACE"):
        Request("depre\u200bssed")


def test_a_pair_is_named_in_one_form(lexicon, library):
    request = Request("depressed", pair=(" FEAR", "Sadness "), options=Options(samples=0))
    assert request.pair == ("fear", "sadness")
    assert generate(request, lexicon, library).candidates[0].pair == ("fear", "sadness")
    with pytest.raises(RuleError, match="two different emotions"):
        Request("depressed", pair=("fear", "FEAR"))


# ------------------------------------------------------------------------------ library
def test_a_library_emotion_is_found_whatever_its_case(lexicon):
    text = json.loads(library_text({"3": [100, 200]}))
    text["profiles"].append({"id": "Sadness-0", "archetype": "Sadness", "index": 0,
                             "faps": {"31": [100, 200]}, "provenance": {"source": "a test"}})
    library = parse_library(json.dumps(text), "lib.json")
    assert [p.name for p in library["sadness"]] == ["Sadness-0"]
    assert library.profile("SADNESS-0") is library["sadness"][0]
    result = generate(Request("depressed", pair=("fear", "sadness"), options=Options(samples=0)),
                      lexicon, library)
    assert [c.id for c in result.candidates] == ["fear0+sadness0"]


def test_a_library_spelling_one_emotion_two_ways_is_refused():
    text = json.loads(library_text({"3": [100, 200]}))
    text["profiles"].append({"id": "fear-1", "archetype": "Fear", "index": 1,
                             "faps": {"3": [100, 200]}, "provenance": {"source": "a test"}})
    with pytest.raises(LibraryError, match="the emotion 'fear' is also spelled 'Fear'"):
        parse_library(json.dumps(text), "lib.json")


def test_an_added_library_may_not_redefine_an_emotion_in_another_case(tmp_path):
    f = tmp_path / "added.json"
    f.write_text(library_text({"3": [100, 200]}, id="Fear-9", archetype="FEAR"))
    with pytest.raises(LibraryError, match="FEAR is already in the library"):
        load_library(None, [f])


# -------------------------------------------------------------------------- 8. faps' shape
@pytest.mark.parametrize("faps, shape", [([], "a list"), ([["3", [1, 2]]], "a list"),
                                         ("3:100", "a text"), (None, "null"), (7, "int 7"),
                                         ({}, None)])
def test_faps_in_the_wrong_shape_say_the_shape_expected(faps, shape):
    with pytest.raises(LibraryError) as info:
        parse_library(library_text(faps), "lib.json")
    message = str(info.value)
    assert message.startswith("lib.json: profile 'fear-0': ")
    assert "'faps' must be an object of FAP number -> [lo, hi], such as {\"3\": [400, 560]" in message
    assert (f"not {shape}" in message) if shape else "'faps' is empty" in message
