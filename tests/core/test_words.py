"""Issue #21 (1, 2, 7): the core's one normaliser of words and names (``core.words``): the form
kept (NFC, trimmed, one space), the key compared (case-folded), and what no word may hold, named
with where it is. ``test_same_word.py`` tries it at each entry point of the core."""

from __future__ import annotations

import unicodedata

import pytest

from fapreview.core.errors import FapreviewError
from fapreview.core.words import clean, fold, same

TRES_NFC = unicodedata.normalize("NFC", "très")  # 4 code points
TRES_NFD = unicodedata.normalize("NFD", "très")  # 5: "e" and U+0300


def test_the_two_forms_of_a_word_are_different_strings_that_print_the_same():
    assert TRES_NFC != TRES_NFD and len(TRES_NFC) == 4 and len(TRES_NFD) == 5


@pytest.mark.parametrize("raw, kept", [
    (TRES_NFD, TRES_NFC), ("  depressed ", "depressed"), ("très\u00a0inquiet", "très inquiet"),
    ("très   inquiet", "très inquiet"), ("José", "José"), ("ALICE", "ALICE"),
])
def test_clean_keeps_one_form(raw, kept):
    assert clean(raw) == kept


@pytest.mark.parametrize("a, b", [
    (TRES_NFC, TRES_NFD), ("TRÈS", TRES_NFD), (" Depressed", "depressed"), ("Straße", "STRASSE"),
    ("José", unicodedata.normalize("NFD", "JOSÉ")), ("très  inquiet", "TRÈS INQUIET"),
])
def test_fold_makes_one_key(a, b):
    assert same(a, b) and fold(a) == fold(b)


def test_fold_keeps_different_words_apart():
    assert not same("depressed", "depresed") and not same("très", "tres")


@pytest.mark.parametrize("raw, what", [
    ("depre\u200bssed", "U+200B ZERO WIDTH SPACE, an invisible format character, at character 6"),
    ("tab\there", "U+0009, a control character, at character 4"),
    ("a\u202ebc", "U+202E RIGHT-TO-LEFT OVERRIDE, an invisible format character, at character 2"),
    ("\ufeffjoy", "U+FEFF ZERO WIDTH NO-BREAK SPACE, an invisible format character, at character 1"),
    ("x\u2028y", "U+2028 LINE SEPARATOR, a line separator, at character 2"),
    ("x\ue000", "U+E000, a private-use character, at character 2"),
])
def test_what_cannot_be_seen_is_refused_with_what_and_where(raw, what):
    with pytest.raises(FapreviewError) as info:
        clean(raw)
    assert what in str(info.value) and "\n" not in str(info.value)
