"""Issue #21's fuzzing of what people type: lexicon terms (Unicode forms, letter cases, spaces,
control and invisible characters) and ``--db`` strings (connection-string shapes, schemes,
passwords, empty and odd text). A term is loaded in one form and found in every other, or
refused with one line; a ``--db`` is a path, a server URL, or one line that never repeats a
password (or anything of a connection string)."""

from __future__ import annotations

import json
import tempfile
import unicodedata
from pathlib import Path
from typing import Literal

from hypothesis import example, given, settings
from hypothesis import strategies as st

from fapreview.core.errors import LexiconError
from fapreview.core.lexicon import load_lexicon
from fapreview.core.words import REFUSED_CATEGORIES, fold
from fapreview.review.engine.location import LIBPQ_KEYWORDS, ServerUrl, parse
from fapreview.review.errors import StoreError

FAST = settings(max_examples=150)
FEW = settings(max_examples=60)  # each loads a lexicon file and the packaged one
WORK = Path(tempfile.mkdtemp(prefix="fapreview-fuzz-words-"))

#: Letters with accents that have a composed and a decomposed form, and plain ones.
LETTERS = "aeiouyncsz" + "éèêëàâäôöüùçñÉÈÀÇÑ" + "ßæøœ" + "жёйαάΣσς"
ODD = ["\u200b", "\u200c", "\u200d", "\ufeff", "\u202e", "\u2028", "\t", "\n", "\r", "\x00",
       "\x7f", "\ue000", "\u00a0", " ", "\u3000", "\u0301", "\u0308"]
FORMS: tuple[Literal["NFC", "NFD"], ...] = ("NFC", "NFD")


def _spelled(word: str, data: st.DataObject) -> str:
    """``word`` typed another way: another Unicode form, letter case, spaces around it."""
    text = unicodedata.normalize(data.draw(st.sampled_from(FORMS)), word)
    case = data.draw(st.sampled_from(["as is", "upper", "title"]))
    text = text.upper() if case == "upper" else text.title() if case == "title" else text
    return data.draw(st.sampled_from(["", " ", "  ", "\u00a0"])) + text + data.draw(
        st.sampled_from(["", " ", "\u00a0 "]))


def _lexicon(*terms: str) -> Path:
    path = WORK / "lexicon.json"
    entries = [{"term": t, "activation": 0.5 + i / 10, "evaluation": -1.0, "source": "fuzz"}
               for i, t in enumerate(terms)]
    path.write_text(json.dumps({"format": "fapreview-lexicon", "version": 1, "entries": entries},
                               ensure_ascii=False), "utf-8")
    return path


words = st.text(alphabet=LETTERS, min_size=1, max_size=12)
odd_terms = st.lists(st.sampled_from(list(LETTERS) + ODD), min_size=1, max_size=14).map("".join)


@FEW
@given(word=words, data=st.data())
def test_a_word_is_found_however_it_is_typed(word, data):
    try:
        lexicon = load_lexicon(_lexicon(_spelled(word, data)))
    except LexiconError as err:  # a word equal to a packaged one in another form, say
        assert "\n" not in str(err)
        return
    stored = next(t for t in lexicon if fold(t) == fold(word))
    assert stored == unicodedata.normalize("NFC", stored) and stored == stored.strip()
    assert lexicon.lookup(_spelled(word, data)).term == stored


@FEW
@given(word=words, data=st.data())
def test_one_word_twice_in_two_spellings_is_refused(word, data):
    try:
        load_lexicon(_lexicon(_spelled(word, data), _spelled(word, data)))
    except LexiconError as err:
        assert "twice" in str(err) or "removes" in str(err) or "anchors" in str(err), str(err)
        assert "\n" not in str(err)
    else:
        raise AssertionError(f"{word!r} loaded twice")


@FEW
@given(term=odd_terms)
@example("depre\u200bssed")
@example("tab\there")
def test_a_term_loads_clean_or_is_refused_in_one_line(term):
    try:
        lexicon = load_lexicon(_lexicon(term))
    except LexiconError as err:
        message = str(err)
        assert "\n" not in message and "\r" not in message
        hidden = [c for c in term if unicodedata.category(c) in REFUSED_CATEGORIES]
        if hidden:
            assert f"U+{ord(hidden[0]):04X}" in message
        return
    for kept in lexicon:
        assert not any(unicodedata.category(c) in REFUSED_CATEGORIES for c in kept)
        assert kept == unicodedata.normalize("NFC", kept) and kept == kept.strip()
        assert "  " not in kept


# ------------------------------------------------------------------------------ --db strings
SECRET = "Zq9-secret"
values = st.text(alphabet="abcdefghij0123456789.-_/", min_size=1, max_size=10)
keywords = st.sampled_from(sorted(LIBPQ_KEYWORDS) + ["HOST", "DbName", "Password"])


@st.composite
def connection_strings(draw: st.DrawFn) -> str:
    """``key=value`` settings as libpq reads them, in any order and spacing, one of them maybe a
    password."""
    pairs = draw(st.lists(st.tuples(keywords, values), min_size=1, max_size=5))
    if draw(st.booleans()):
        pairs.insert(draw(st.integers(0, len(pairs))), ("password", SECRET))
    sep = draw(st.sampled_from([" ", "  ", "\t"]))
    eq = draw(st.sampled_from(["=", " = ", "= "]))
    return sep.join(f"{k}{eq}{v}" for k, v in pairs)


schemes = st.text(alphabet="abcdefghijklmnopqrstuvwxyz+.-", min_size=2, max_size=10).filter(
    lambda s: s[0].isalpha() and s.lower() not in ("postgresql", "postgres"))


@FAST
@given(db=connection_strings())
def test_a_connection_string_is_refused_and_never_repeated(db):
    try:
        parse(db)
    except StoreError as err:
        message = str(err)
        assert "connection string" in message and "\n" not in message
        assert SECRET not in message and db not in message
    else:
        raise AssertionError(f"{db!r} was taken for a file")


@FAST
@given(scheme=schemes, rest=st.text(max_size=20), secret=st.booleans())
def test_an_unknown_scheme_is_refused_with_the_known_ones(scheme, rest, secret):
    db = f"{scheme}://{'u:' + SECRET + '@' if secret else ''}{rest}"
    try:
        parse(db)
    except StoreError as err:
        message = str(err)
        assert "\n" not in message and SECRET not in message
        assert "postgresql://" in message
    else:
        raise AssertionError(f"{db!r} was taken for a file")


@FAST
@given(db=st.text(max_size=30))
@example("")
@example("   ")
@example(f"reviews password={SECRET}")
@example(f"postgresql://u:{SECRET}@h/d")
@example(f"postgresql://u@h/d?password={SECRET}")
def test_any_text_is_a_path_a_url_or_one_line(db):
    try:
        where = parse(db)
    except StoreError as err:
        message = str(err)
        assert "\n" not in message and SECRET not in message
        return
    except ValueError:  # a NUL in a path: the system's own refusal, before anything opens
        assert "\x00" in db
        return
    if isinstance(where, ServerUrl):
        assert SECRET not in str(where) and SECRET not in repr(where)
    else:
        assert db.strip() and "password=" not in db.lower()
