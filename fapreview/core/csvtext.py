"""CSV files that spreadsheets read as data: what fapreview writes for people to open
(an export's ``summary.csv``, a study report's ``answers.csv``...) holds reviewers' names and
comments, typed by anyone. A cell that starts with ``=``, ``+``, ``-`` or ``@`` (or a tab or a
carriage return) is read by spreadsheets as a formula, which may compute, fetch a URL or run a
command when the file is opened (CSV or formula injection). Such a text is written with a
leading apostrophe, which spreadsheets take as "this is text" and do not show; numbers
(``-0.3``) are left as they are, since they are data a formula cannot hide in.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

#: The first characters that make a spreadsheet read a cell as a formula.
FORMULA_STARTS = ("=", "+", "-", "@", "\t", "\r")


def _is_number(text: str) -> bool:
    try:
        return math.isfinite(float(text))
    except ValueError:
        return False


def safe_cell(value: Any) -> Any:
    """``value`` as a CSV cell a spreadsheet reads as what it is: a text that would start a
    formula gets a leading ``'``; numbers and every other value are unchanged."""
    if isinstance(value, str) and value.startswith(FORMULA_STARTS) and not _is_number(value):
        return "'" + value
    return value


def csv_text(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """A CSV file's text (``\\n`` line ends) of ``header`` and ``rows``, every cell made
    :func:`safe_cell`."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([safe_cell(h) for h in header])
    writer.writerows([safe_cell(v) for v in row] for row in rows)
    return buf.getvalue()


def dict_csv_text(columns: Sequence[str], rows: Iterable[Mapping[str, Any]]) -> str:
    """:func:`csv_text` of rows given as column -> value (a missing column is empty)."""
    return csv_text(columns, ([row.get(c, "") for c in columns] for row in rows))
