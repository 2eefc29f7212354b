"""The store's typed rows as the app model's plain types (Qt-free, like the store adapter that
uses them): a candidate's details, the list's summaries, a change since a mark; and the store's
"out of reach" as the model's :class:`~..model.ports.StoreOffline`."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import wraps
from typing import Any, TypeVar

from ...review import CandidateDetail, CandidateRow, StatusChanges, StoreUnavailableError
from ..model.ports import (CandidateItem, CandidateSummary, SampleRef, StatusDelta,
                           StoreOffline)

F = TypeVar("F", bound=Callable[..., Any])


@contextmanager
def reaching() -> Iterator[None]:
    """The store's :class:`StoreUnavailableError` (a server out of reach) as the model's
    :class:`StoreOffline`, the message kept."""
    try:
        yield
    except StoreUnavailableError as err:
        raise StoreOffline(str(err)) from err


def reaches(method: F) -> F:
    """A port method whose store calls may find the server out of reach (:func:`reaching`)."""
    @wraps(method)
    def call(*args: Any, **kwargs: Any) -> Any:
        with reaching():
            return method(*args, **kwargs)
    return call  # type: ignore[return-value]


def item(d: CandidateDetail) -> CandidateItem:
    """A candidate's details as the review shows them: the core's candidate as the store keeps
    it, with its id and its request's label."""
    return CandidateItem(d.row.id, d.row.label, d.candidate)


def summary(row: CandidateRow, seeds: tuple[int, ...]) -> CandidateSummary:
    """A candidate as the list shows it (its samples by index, as targets name them)."""
    return CandidateSummary(row.id, row.label, row.key,
                            tuple(SampleRef(i, seed) for i, seed in enumerate(seeds)))


def delta(changes: StatusChanges) -> StatusDelta:
    """What changed since a mark, as the model takes it."""
    added = set(changes.added)
    return StatusDelta(changes.mark, changes.statuses,
                       tuple(summary(r, changes.seeds.get(r.id, ())) for r in changes.rows
                             if r.id in added), changes.everything)
