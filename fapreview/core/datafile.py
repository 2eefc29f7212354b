"""Reading fapreview's JSON data files (lexicons, libraries, candidate sets) with one kind of
message for every way a file can be wrong: which file, which line, what was expected."""

from __future__ import annotations

import json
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
