"""The candidate list's filters, and the error of an action that needs a database: plain data
the controller and the list share."""

from __future__ import annotations

from collections.abc import Callable

from ...core.errors import FapreviewError
from ...core.review_terms import TargetStatus

#: List filters: label -> predicate on (my verdict, overall status).
FILTERS: dict[str, Callable[[TargetStatus], bool]] = {
    "all": lambda s: True,
    "not judged by me": lambda s: s.mine is None,
    "skipped by me": lambda s: s.mine == "skip",
    "approved": lambda s: s.status == "approved",
    "rejected": lambda s: s.status == "rejected",
    "pending": lambda s: s.status == "pending",
}


class NoStoreError(FapreviewError):
    """An action that needs the database while none is open."""

    def __init__(self) -> None:
        super().__init__("no review database is open: use File > Open database...")
