"""The candidates of the open review as the window holds them: the list's summaries of all of
them (what 10,000 candidates cost to load), and each one's details (profile, trace, sample
values) fetched from the store when first needed and kept.

A stored candidate never changes (a correction makes a new one), so a detail once fetched stays
true; the cache is bounded all the same, for a long session over a large review.
"""

from __future__ import annotations

from bisect import insort
from collections import OrderedDict
from collections.abc import Callable, Iterable, Sequence
from typing import Any

from .ports import CandidateItem, CandidateSummary

#: How many candidates' details stay in memory (a compare grid's worth many times over).
CAPACITY = 512

Fetch = Callable[[Sequence[Any]], list[CandidateItem]]
#: What an entry answers from its summary, and what from its details.
_SUMMARY = frozenset(("id", "request_label", "key", "label", "samples"))
_DETAIL = frozenset(("faps", "trace", "pair", "parents"))


class CandidateEntry:
    """A candidate of the list: its summary at once, its details (:attr:`detail`) on demand. It
    answers as a :class:`CandidateItem` does, so that what reads one reads the other."""

    __slots__ = ("summary", "_catalog")

    def __init__(self, summary: CandidateSummary, catalog: Catalog) -> None:
        self.summary = summary
        self._catalog = catalog

    def __repr__(self) -> str:
        return f"<candidate {self.summary.id} {self.summary.label}>"

    def __lt__(self, other: CandidateEntry) -> bool:  # id order, for insort
        return self.summary.id < other.summary.id

    def __getattr__(self, name: str) -> Any:
        """``id``, ``request_label``, ``key``, ``label``, ``samples`` from the summary;
        ``faps``, ``trace``, ``pair``, ``parents`` from the details (:attr:`detail`)."""
        if name in _SUMMARY:
            return getattr(self.summary, name)
        if name in _DETAIL:
            return getattr(self.detail, name)
        raise AttributeError(f"a candidate entry has no {name!r}")

    @property
    def detail(self) -> CandidateItem:
        """Profile, trace and sample values, from the store the first time."""
        return self._catalog.detail(self.summary.id)


class Catalog:
    """Every candidate's entry in id order, and a bounded cache of details."""

    def __init__(self, fetch: Fetch | None = None, capacity: int = CAPACITY) -> None:
        self.fetch = fetch
        self.capacity = capacity
        self.entries: list[CandidateEntry] = []
        self.by_id: dict[Any, CandidateEntry] = {}
        self._details: OrderedDict[Any, CandidateItem] = OrderedDict()

    def replace(self, summaries: Iterable[CandidateSummary], fetch: Fetch | None) -> None:
        """Another review (or the same, read again): new entries; details are kept only for the
        same store (``fetch`` unchanged)."""
        if fetch is not self.fetch:
            self._details.clear()
        self.fetch = fetch
        self.entries = sorted(CandidateEntry(s, self) for s in summaries)
        self.by_id = {e.id: e for e in self.entries}

    def add(self, summaries: Iterable[CandidateSummary]) -> bool:
        """Entries for candidates stored since (by another window, or by this one); whether any
        was new. They take their place in id order (a server may commit them out of order)."""
        added = False
        for summary in summaries:
            if summary.id not in self.by_id:
                entry = CandidateEntry(summary, self)
                self.by_id[entry.id] = entry
                if self.entries and entry.id < self.entries[-1].id:
                    insort(self.entries, entry)
                else:
                    self.entries.append(entry)
                added = True
        return added

    def cached(self, candidate_id: Any) -> bool:
        return candidate_id in self._details

    def detail(self, candidate_id: Any) -> CandidateItem:
        """The candidate's details, fetched (with nothing else) when not kept; the store's
        errors pass through (:class:`~.ports.StoreOffline` among them)."""
        found = self._details.get(candidate_id)
        if found is None:
            self.prefetch([candidate_id])
            found = self._details[candidate_id]
        else:
            self._details.move_to_end(candidate_id)
        return found

    def prefetch(self, ids: Iterable[Any]) -> None:
        """Fetch, in one call, the details of those of ``ids`` not kept yet."""
        missing = [i for i in dict.fromkeys(ids) if i not in self._details]
        if not missing or self.fetch is None:
            return
        for item in self.fetch(missing):
            self._details[item.id] = item
        while len(self._details) > self.capacity:
            self._details.popitem(last=False)
