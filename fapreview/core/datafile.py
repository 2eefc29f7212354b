"""Reading and writing fapreview's JSON data (lexicons, libraries, candidate sets, the review
store's columns): one kind of message for every way a file can be wrong, and one canonical text
for every value, so that equal data gives equal bytes wherever it is written or hashed."""

from __future__ import annotations

import hashlib
import json
import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .errors import FapreviewError, brief


#: The most a JSON data file (lexicon, library, candidates file) may hold: far more than any
#: fapreview writes, and a stop for an endless stream (``--library /dev/zero``).
MAX_JSON_BYTES = 64 * 2**20
#: How deeply a JSON file may nest arrays and objects (fapreview's own files nest 8 deep or less).
MAX_DEPTH = 100

Fail = Callable[[str], FapreviewError]


def _size(n: int) -> str:
    return f"{n / 2**20:g} MiB" if n >= 2**20 else f"{n} bytes"


def read_bytes(path: str | Path, what: str, fail: Fail, limit: int | None = None) -> bytes:
    """The bytes of ``path``, at most ``limit`` of them (:data:`MAX_JSON_BYTES` by default), so
    that an endless or huge stream is refused instead of read for ever; ``fail(message)`` makes
    the error (the message names no file, so that each kind of file can say where its way)."""
    limit = MAX_JSON_BYTES if limit is None else limit
    try:
        with open(path, "rb") as fh:
            data = fh.read(limit + 1)
    except OSError as err:
        raise fail(f"cannot read the {what} ({err.strerror or err})") from None
    if len(data) > limit:
        raise fail(f"the {what} is larger than {_size(limit)}, the most fapreview reads "
                   "(is it an endless stream?)")
    return data


def read_text(path: str | Path, what: str, error: type[FapreviewError],
              limit: int | None = None) -> str:
    """The UTF-8 text of ``path``; ``what`` names the kind of file in the message."""
    file = Path(path)
    data = read_bytes(file, what, lambda message: error(f"{file}: {message}"), limit)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise error(f"{file}:{line}: not a UTF-8 text file") from None


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in pairs:
        if key in out:
            raise _JsonProblem(f"the key {brief(key)} appears twice in one object (the later "
                               "one would silently win)")
        out[key] = value
    return out


def _finite_float(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise _JsonProblem(f"{brief(text)} is not a finite number")
    return value


def _no_constant(text: str) -> Any:
    raise _JsonProblem(f"{text} is not a finite number (JSON has no {text})")


class _JsonProblem(ValueError):
    """What the JSON hooks find wrong (raised inside json.loads, turned into the caller's error)."""


#: A JSON escape of a UTF-16 surrogate (``\ud800``): the only way a parsed text can hold one.
_SURROGATE_ESCAPE = re.compile(r"\\u[dD][89a-fA-F]")


def _check_tree(data: Any, text: str) -> None:
    r"""Refuse nesting deeper than :data:`MAX_DEPTH` and text that is not Unicode (a lone
    surrogate such as ``"\ud800"``, which no UTF-8 file can hold), without recursion. The walk
    is skipped when ``text`` shows it cannot find either (no surrogate escape, and too few
    brackets to nest that deep, or no nesting that deep, :func:`_deeper_than`): the store reads
    thousands of small columns."""
    strings = _SURROGATE_ESCAPE.search(text) is not None or not _encodes(text)
    if not strings and (text.count("[") + text.count("{") <= MAX_DEPTH
                        or not isinstance(data, (dict, list))
                        or not _deeper_than(data, MAX_DEPTH)):
        return
    stack = [(data, 1)]
    while stack:
        node, depth = stack.pop()
        if isinstance(node, (dict, list)):
            if depth > MAX_DEPTH:
                raise _JsonProblem(f"arrays and objects nested more than {MAX_DEPTH} deep")
            items = list(node.items()) if isinstance(node, dict) else [(None, v) for v in node]
            for key, value in items:
                if key is not None and strings:
                    _check_text(key)
                if strings or isinstance(value, (dict, list)):
                    stack.append((value, depth + 1))
        elif isinstance(node, str):
            _check_text(node)


def _deeper_than(data: Any, limit: int) -> bool:
    """Whether ``data`` nests arrays and objects more than ``limit`` deep: a walk level by level
    over the containers alone (several times quicker than the full walk, which also looks at
    every string; the store reads thousands of columns, traces of a hundred brackets among
    them)."""
    level, depth = [data], 0
    while level:
        depth += 1
        if depth > limit:
            return True
        inner = []
        for node in level:
            for value in node.values() if type(node) is dict else node:
                if type(value) is dict or type(value) is list:
                    inner.append(value)
        level = inner
    return False


def _encodes(text: str) -> bool:
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def _check_text(text: str) -> None:
    if not _encodes(text):
        raise _JsonProblem(f"the text {brief(text)} is not valid Unicode (a lone surrogate)")


def loads(text: str, origin: str, error: type[FapreviewError]) -> Any:
    """The JSON value of ``text``, refusing what would be lost or silently changed on the way in:
    duplicate keys, numbers that are not finite (NaN, 1e400), integers of thousands of digits,
    nesting deeper than :data:`MAX_DEPTH`, text that is not Unicode."""
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicates, parse_float=_finite_float,
                          parse_constant=_no_constant)
        _check_tree(data, text)
        return data
    except json.JSONDecodeError as err:
        raise error(f"{origin}:{err.lineno}: not valid JSON ({err.msg})") from None
    except _JsonProblem as err:
        raise error(f"{origin}: not usable JSON: {err}") from None
    except RecursionError:
        raise error(f"{origin}: not usable JSON: arrays and objects nested more than "
                    f"{MAX_DEPTH} deep") from None
    except ValueError as err:  # e.g. an integer of more digits than Python converts
        raise error(f"{origin}: not usable JSON: {brief(str(err), 120)}") from None


def parse_json(text: str, origin: str, fmt: str, what: str,
               error: type[FapreviewError]) -> dict[str, Any]:
    """A JSON object whose ``"format"`` is ``fmt``."""
    data = loads(text, origin, error)
    if not isinstance(data, dict) or data.get("format") != fmt:
        raise error(f"{origin}: not a {what} (expected \"format\": \"{fmt}\")")
    return data


def dumps(obj: Any, indent: int | None = 1, *, ascii: bool = False) -> str:
    """Canonical JSON text (sorted keys, no NaN, UTF-8 as is), so equal data gives equal bytes:
    the one JSON writer of fapreview, for every file it writes and every column it stores.

    Indented with a final newline for files people read and diff; ``indent=None`` gives the compact
    one-line form the review store keeps in its columns. ``ascii`` escapes non-ASCII text (the form
    the recorded digests were always taken of, :func:`canonical_sha256`). A number that is not
    finite is refused by the encoder itself (``allow_nan=False``), in the one pass that writes the
    text.
    """
    try:
        if indent is None:
            return json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False,
                              ensure_ascii=ascii)
        return json.dumps(obj, sort_keys=True, indent=indent, allow_nan=False,
                          ensure_ascii=ascii) + "\n"
    except ValueError as err:  # NaN or an infinity ("Out of range float values..."), a cycle
        raise FapreviewError(f"cannot write to JSON: {err} (NaN and infinities have no JSON "
                             "form)" if "Out of range" in str(err) else
                             f"cannot write to JSON: {err}") from None


def canonical_sha256(obj: Any) -> str:
    """sha256 of ``obj`` in canonical compact form, recorded with every request to say which data
    made it. Non-ASCII text is escaped here, as it always was: another form would give every
    recorded digest of such data a different value for the same data."""
    return hashlib.sha256(dumps(obj, None, ascii=True).encode()).hexdigest()
