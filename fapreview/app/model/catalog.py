"""The candidates of the open review as the window holds them: the list's summaries of all of
them (what 10,000 candidates cost to load), and each one's details (the core's candidate: profile,
trace, samples) fetched from the store when first asked for and kept.

A summary is what the list shows; the details are a :class:`~.ports.CandidateItem`, asked for by
id (:meth:`Catalog.detail`), never fetched behind an attribute. A stored candidate never changes
(a correction makes a new one), so a detail once fetched stays true; the cache is bounded all the
same, for a long session over a large review.
"""

from __future__ import annotations

from bisect import insort
from collections import OrderedDict
from collections.abc import Callable, Iterable, Sequence

from .ports import CandidateItem, CandidateSummary

#: How many candidates' details stay in memory (a compare grid's worth many times over).
CAPACITY = 512

Fetch = Callable[[Sequence[int]], list[CandidateItem]]


def _by_id(summary: CandidateSummary) -> int:
    return summary.id


class Catalog:
    """Every candidate's summary in id order, and a bounded cache of details."""

    def __init__(self, fetch: Fetch | None = None, capacity: int = CAPACITY) -> None:
        self.fetch = fetch
        self.capacity = capacity
        self.entries: list[CandidateSummary] = []
        self.by_id: dict[int, CandidateSummary] = {}
        self._details: OrderedDict[int, CandidateItem] = OrderedDict()

    def replace(self, summaries: Iterable[CandidateSummary], fetch: Fetch | None) -> None:
        """Another review (or the same, read again): new summaries; details are kept only for the
        same store (``fetch`` unchanged)."""
        if fetch != self.fetch:
            self._details.clear()
        self.fetch = fetch
        self.entries = sorted(summaries, key=_by_id)
        self.by_id = {s.id: s for s in self.entries}

    def add(self, summaries: Iterable[CandidateSummary]) -> bool:
        """Summaries of candidates stored since (by another window, or by this one); whether any
        was new. They take their place in id order (a server may commit them out of order)."""
        added = False
        for summary in summaries:
            if summary.id not in self.by_id:
                self.by_id[summary.id] = summary
                if self.entries and summary.id < self.entries[-1].id:
                    insort(self.entries, summary, key=_by_id)
                else:
                    self.entries.append(summary)
                added = True
        return added

    def cached(self, candidate_id: int) -> bool:
        return candidate_id in self._details

    def detail(self, candidate_id: int) -> CandidateItem:
        """The candidate's details, fetched (with nothing else) when not kept; the store's
        errors pass through (:class:`~.ports.StoreOffline` among them: the controller asks
        through its store session)."""
        found = self._details.get(candidate_id)
        if found is None:
            self.prefetch([candidate_id])
            found = self._details[candidate_id]
        else:
            self._details.move_to_end(candidate_id)
        return found

    def prefetch(self, ids: Iterable[int]) -> None:
        """Fetch, in one call, the details of those of ``ids`` not kept yet."""
        missing = [i for i in dict.fromkeys(ids) if i not in self._details]
        if not missing or self.fetch is None:
            return
        for item in self.fetch(missing):
            self._details[item.id] = item
        while len(self._details) > self.capacity:
            self._details.popitem(last=False)
