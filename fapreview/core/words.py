"""Words and names as people type them: one form to keep, one key to compare.

A word (a lexicon term, a request's word, a pair's emotion, a study's choice) and a name (a
reviewer's, a server role's) reach fapreview from the command line, the app, files and the
store, typed on keyboards that make "très" as one code point (NFC) or as "e" and a combining
accent (NFD), with stray spaces, in any letter case. They print the same, so they must be the
same thing: :func:`clean` gives the form kept (NFC, trimmed, runs of spaces made one), refusing
what cannot be seen or typed back (control characters such as a tab, invisible format
characters such as a zero-width space); :func:`fold` gives the key two spellings are compared by
(the kept form case-folded). Every entry point calls these two, so that none can disagree.
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Callable

from .errors import FapreviewError, brief

Fail = Callable[[str], FapreviewError]

#: Unicode categories no word or name may hold: controls (a tab, a newline, NUL), invisible
#: format characters (a zero-width space, a joiner, a byte-order mark, a bidirectional mark),
#: lone surrogates, private use and unassigned code points, line and paragraph separators. Each
#: prints as nothing or as a box, so a word holding one looks like another word.
REFUSED_CATEGORIES = frozenset({"Cc", "Cf", "Cs", "Co", "Cn", "Zl", "Zp"})
_CATEGORY_WORDS = {"Cc": "a control character", "Cf": "an invisible format character",
                   "Cs": "a lone surrogate", "Co": "a private-use character",
                   "Cn": "an unassigned code point", "Zl": "a line separator",
                   "Zp": "a paragraph separator"}
_SPACES = re.compile(r"\s+")


def _default_fail(message: str) -> FapreviewError:
    return FapreviewError(message)


def character_problem(text: str) -> str | None:
    """What is wrong with the first character of ``text`` that no word may hold, and where
    (``U+200B ZERO WIDTH SPACE, an invisible format character, at character 6``), or None."""
    for position, char in enumerate(text, start=1):
        category = unicodedata.category(char)
        if category in REFUSED_CATEGORIES:
            name = unicodedata.name(char, "")
            shown = f"U+{ord(char):04X}" + (f" {name}" if name else "")
            return f"{shown}, {_CATEGORY_WORDS[category]}, at character {position}"
    return None


def clean(raw: object, what: str = "the word", fail: Fail = _default_fail,
          limit: int | None = None) -> str:
    """``raw`` as kept: NFC, trimmed, each run of spaces (a no-break space too) made one space;
    refused through ``fail(message)`` when it is not text, is empty, holds a character of
    :data:`REFUSED_CATEGORIES` (the message names it and where) or is longer than ``limit``
    characters. ``what`` names it in the message ("the word", "reviewer name")."""
    if not isinstance(raw, str):
        raise fail(f"{what} is text, got {brief(raw)}")
    problem = character_problem(raw)
    if problem is not None:
        raise fail(f"{what} {brief(raw)} holds {problem}, which prints as nothing or as "
                   "another character; type it without")
    kept = _SPACES.sub(" ", unicodedata.normalize("NFC", raw)).strip()
    if not kept:
        raise fail(f"{what} is empty")
    if limit is not None and len(kept) > limit:
        raise fail(f"{what} {brief(kept)} has {len(kept)} characters; at most {limit}")
    return kept


def fold(text: str) -> str:
    """The key a word or name is compared by: its kept form (NFC, trimmed, one space between
    words) case-folded and composed again, so that "TRÈS", "très" typed composed and "très"
    typed decomposed (an "e" and U+0300, the combining grave accent) have one key. ``text`` is
    not checked (:func:`clean` checks)."""
    kept = _SPACES.sub(" ", unicodedata.normalize("NFC", text)).strip()
    return unicodedata.normalize("NFC", kept.casefold())


def same(a: str, b: str) -> bool:
    """Whether ``a`` and ``b`` are one word or name (:func:`fold` equal)."""
    return fold(a) == fold(b)
