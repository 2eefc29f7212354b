"""Issue #13, "Bad input never gets in": the JSON readers (lexicon, library, candidates file), all
through core/datafile.py. Each test is a class of input that got in, or crashed, before."""

from __future__ import annotations

import pytest

from bad_input_helpers import lexicon_file, library_text, nested, word
from fapreview.core import jsonio
from fapreview.core.errors import FapreviewError, LexiconError, LibraryError
from fapreview.core.lexicon import load_lexicon
from fapreview.core.library import load_library, parse_library

# ----------------------------------------------------------- 3. the last one silently wins
def test_a_lexicon_term_given_twice_is_refused(tmp_path):
    f = lexicon_file(tmp_path, word("bored", 0.5), word("Bored ", 0.7))
    with pytest.raises(LexiconError, match="'bored' twice"):
        load_lexicon(f)


def test_an_archetype_anchored_twice_in_one_file_is_refused(tmp_path):
    f = lexicon_file(tmp_path, word("scared", 1.0, -2.0, anchor_of="fear"),
                     word("frightened", 1.2, -2.0, anchor_of="fear"))
    with pytest.raises(LexiconError, match="fear is anchored twice"):
        load_lexicon(f)


@pytest.mark.parametrize("text", [
    '{"format": "fapreview-library", "format": "fapreview-library", "profiles": []}',
    library_text({"3": [100, 200]}).replace('"index": 0', '"index": 0, "index": 1'),
])
def test_a_duplicate_json_key_is_refused(text):
    with pytest.raises(LibraryError, match="twice"):
        parse_library(text, "lib.json")


@pytest.mark.parametrize("depth", [100_000, 150])
def test_deeply_nested_json_is_refused(tmp_path, depth):
    f = tmp_path / "deep.json"
    f.write_text(nested(depth))
    for load, error in ((load_library, LibraryError), (load_lexicon, LexiconError),
                        (jsonio.read_result, FapreviewError)):
        with pytest.raises(error, match="nested more than"):
            load(f)


def test_nesting_inside_a_valid_library_is_refused():
    text = library_text({"3": [100, 200]}).replace('"source": "a test"',
                                                   f'"source": "a test", "deep": {nested(500)}')
    with pytest.raises(LibraryError, match="nested more than"):
        parse_library(text, "lib.json")


@pytest.mark.parametrize("load", [load_library, load_lexicon, jsonio.read_result])
def test_an_endless_stream_is_refused_before_it_is_read(load):
    with pytest.raises(FapreviewError, match="is a device, not a regular file"):
        load("/dev/zero")


def test_the_cap_names_the_file(tmp_path, monkeypatch):
    from fapreview.core import datafile

    monkeypatch.setattr(datafile, "MAX_JSON_BYTES", 100)
    f = tmp_path / "big.json"
    f.write_text(library_text({"3": [100, 200]}))
    with pytest.raises(LibraryError, match="larger than") as info:
        load_library(f)
    assert str(f) in str(info.value)


@pytest.mark.parametrize("text, match", [
    ('{"format": "fapreview-library", "profiles": [1e400]}', "finite"),
    ('{"format": "fapreview-library", "profiles": [NaN]}', "finite"),
    ('{"format": "fapreview-library", "profiles": [' + "1" * 5000 + "]}", "digits"),
    ('{"format": "fapreview-library", "profiles": ["\\ud800"]}', "Unicode"),
])
def test_numbers_and_text_json_cannot_hold_are_refused(text, match):
    with pytest.raises(LibraryError, match=match):
        parse_library(text, "lib.json")


def test_a_huge_whole_number_in_a_lexicon_is_refused(tmp_path):
    f = lexicon_file(tmp_path, raw='{"format": "fapreview-lexicon", "entries": [{"term": "x", '
                     '"activation": 1' + "0" * 400 + ', "evaluation": 1, "source": "s"}]}')
    with pytest.raises(LexiconError, match="outside Whissell's scale"):
        load_lexicon(f)


def test_stored_sample_values_keep_the_bound():
    with pytest.raises(FapreviewError, match="bound"):
        jsonio.values_from_dict({"3": 10**23})
    with pytest.raises(FapreviewError, match="not an integer"):
        jsonio.values_from_dict({"3": 2.5})
    with pytest.raises(FapreviewError, match="not an integer"):
        jsonio.values_from_dict({"3": "12"})
