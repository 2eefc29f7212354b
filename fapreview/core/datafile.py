"""Reading and writing fapreview's JSON data (lexicons, libraries, candidate sets, the review
store's columns): one kind of message for every way a file can be wrong, and one canonical text
for every value, so that equal data gives equal bytes wherever it is written or hashed."""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path
from typing import Any

from .errors import FapreviewError


def read_text(path: str | Path, what: str, error: type[FapreviewError]) -> str:
    """The UTF-8 text of ``path``; ``what`` names the kind of file in the message."""
    file = Path(path)
    try:
        return file.read_text("utf-8")
    except OSError as err:
        raise error(f"{file}: cannot read the {what} ({err.strerror})") from None
    except UnicodeDecodeError:
        raise error(f"{file}: not a UTF-8 text file") from None


def parse_json(text: str, origin: str, fmt: str, what: str,
               error: type[FapreviewError]) -> dict[str, Any]:
    """A JSON object whose ``"format"`` is ``fmt``."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise error(f"{origin}:{err.lineno}: not valid JSON ({err.msg})") from None
    if not isinstance(data, dict) or data.get("format") != fmt:
        raise error(f"{origin}: not a {what} (expected \"format\": \"{fmt}\")")
    return data


def _finite(obj: Any) -> Any:
    if isinstance(obj, float) and not math.isfinite(obj):
        raise FapreviewError(f"cannot write {obj} to JSON")
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v) for v in obj]
    return obj


def dumps(obj: Any, indent: int | None = 1) -> str:
    """Canonical JSON text (sorted keys, no NaN, UTF-8 as is), so equal data gives equal bytes.

    Indented with a final newline for files people read and diff; ``indent=None`` gives the compact
    one-line form the review store keeps in its columns.
    """
    if indent is None:
        return json.dumps(_finite(obj), sort_keys=True, separators=(",", ":"), allow_nan=False,
                          ensure_ascii=False)
    return json.dumps(_finite(obj), sort_keys=True, indent=indent, allow_nan=False,
                      ensure_ascii=False) + "\n"


def canonical_sha256(obj: Any) -> str:
    """sha256 of ``obj`` in canonical compact form, recorded with every request to say which data
    made it. Non-ASCII text is escaped here, as it always was: another form would give every
    recorded digest of such data a different value for the same data."""
    canon = json.dumps(obj, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(canon.encode()).hexdigest()
