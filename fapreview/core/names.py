"""Names that leave fapreview with its files: ASCII tokens for `.fap` headers and file names.

A player reads a `.fap` header's name as one ASCII token (``%s``, ``>>``), and VREng reads the
whole header into 80 bytes; file names must mean the same on every file system. So a word such as
"très inquiet" becomes ``tres_inquiet`` (accents dropped, every other unsafe run made ``_``), a
name too long for a header is cut and ends in a digest of the whole (so that names cut to fit stay
distinct), and a sample's file says what it holds: ``depressed_fear0+sadness0_sample1.fap``.
"""

from __future__ import annotations

import hashlib
import re
import unicodedata
from collections.abc import Container

#: Letters that Unicode does not decompose into an ASCII letter and a mark.
_SPELLED = {"ß": "ss", "æ": "ae", "Æ": "AE", "œ": "oe", "Œ": "OE", "ø": "o", "Ø": "O",
            "đ": "d", "Đ": "D", "ł": "l", "Ł": "L", "þ": "th", "Þ": "Th", "ð": "d", "Ð": "D"}
_UNSAFE = re.compile(r"[^A-Za-z0-9_.+-]+")
#: Hex digits of the digest that ends a name cut to fit, or a name with no ASCII left.
DIGEST = 8


def file_token(text: str) -> str:
    """``text`` with every run of characters unsafe in a file name or a header token made ``_``."""
    return _UNSAFE.sub("_", text)


def digest(text: str, n: int = DIGEST) -> str:
    """The first ``n`` hex digits of the SHA-256 of ``text``: what keeps shortened names apart."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:n]


def transliterate(text: str) -> str:
    """``text`` with accents dropped and a few letters spelled out (très -> tres, Straße ->
    Strasse); characters with no ASCII form stay as they are (:func:`ascii_token` replaces them)."""
    spelled = "".join(_SPELLED.get(c, c) for c in text)
    return "".join(c for c in unicodedata.normalize("NFKD", spelled) if not unicodedata.combining(c))


def ascii_token(text: str) -> str:
    """``text`` as one ASCII token, safe in a file name and a header: transliterated, unsafe runs
    made ``_``, no leading dot (a hidden file) or underscore. A word with nothing ASCII left
    (a word in another script) becomes ``w`` and the digest of the word, so it stays distinct."""
    token = file_token(transliterate(text.strip())).lstrip("._")
    if not any(c.isalnum() for c in token):
        return f"w{digest(text)}"
    return token


def cut_to(token: str, limit: int) -> str:
    """``token`` if it fits in ``limit`` characters, else its start and ``-`` and its digest:
    two long names that share their start stay distinct."""
    if len(token) <= limit:
        return token
    keep = max(limit - DIGEST - 1, 1)
    return f"{token[:keep]}-{digest(token)}"[:limit]


def sample_stem(label: str, key: str, number: int) -> str:
    """The file stem of sample ``number`` (counted from 1, as people count) of candidate ``key``
    of the request called ``label``: ``depressed_fear0+sadness0_sample1``."""
    return f"{ascii_token(label)}_{ascii_token(key)}_sample{number}"


def unique_name(token: str, taken: Container[str]) -> str:
    """``token``, or ``token-2``, ``token-3``... the first one not ``taken``: requests that share
    a name (the same word asked twice, or two words with one ASCII form) get distinct files, and
    the earlier request keeps the plain name."""
    name, k = token, 2
    while name in taken:
        name, k = f"{token}-{k}", k + 1
    return name
