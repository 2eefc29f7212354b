"""Which faces the review needs rendered, in which order, and with which values: the face on
screen first, the neutral face, then the samples next in line (rendered ahead, so that "next"
shows at once), their candidates' details fetched ahead in one call while the store answers."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from ...core.profile import centre_values
from ...core.review_terms import Target, View
from .catalog import Catalog
from .cursor import Cursor
from .display import Display
from .ports import RenderKey, sample_keys
from .store_session import StoreSession


@dataclass
class RenderPlan:
    """The render keys of the review over its parts; ``ahead``: how many targets after the
    current one are rendered (and their details fetched) ahead."""

    catalog: Catalog
    cursor: Cursor
    display: Display
    session: StoreSession
    ahead: int = 2

    def sample_values(self, target: Target) -> Mapping[int, int]:
        """What a target looks like: its sample's values, or the range centres of a candidate
        without samples (its details must be at hand or the store reachable)."""
        cand = self.catalog.detail(target.candidate_id)
        sample = cand.sample(target.sample_index)
        if sample is not None:
            return sample.values
        return centre_values(cand.faps)

    def shown_values(self, target: Target) -> dict[int, int]:
        """The values drawn for a target: its sample's, as the chosen player shows them."""
        return self.display.shown_values(self.sample_values(target))

    def key_for(self, target: Target, size: int | None = None, view: View | None = None,
                heatmap: bool | None = None) -> RenderKey:
        return self.display.key(self.sample_values(target), target, size, view, heatmap)

    def shown_key(self) -> RenderKey:
        """What the large view should show now (the neutral face while Space is held)."""
        target = self.cursor.current
        if self.display.neutral or target is None:  # nothing generated yet: the neutral head
            return self.display.neutral_key()
        return self.key_for(target)

    def main_keys(self) -> list[RenderKey]:
        """What to render for the review, most urgent first: the face on screen, the neutral face
        (Space), then the next samples and the one before."""
        keys = [self.shown_key()]
        target = self.cursor.current
        if target is not None:
            keys.append(self.key_for(target))
            keys.append(self.display.neutral_key())
            ahead = self.cursor.around(0, self.ahead)[1:] + self.cursor.around(1, 0)[:-1]
            self.prefetch({t.candidate_id for t in ahead})
            keys.extend(self.key_for(t) for t in ahead if self.catalog.cached(t.candidate_id))
        return list(dict.fromkeys(keys))

    def batch_keys(self, candidate_ids: list[int]) -> list[RenderKey]:
        """Every sample of these candidates at the review size and view: the background batch
        after a generation."""
        items = [self.catalog.by_id[i] for i in candidate_ids if i in self.catalog.by_id]
        self.prefetch([c.id for c in items])
        return [self.key_for(t, heatmap=False) for t in sample_keys(items)
                if self.catalog.cached(t.candidate_id)]

    def prefetch(self, ids: Iterable[int]) -> None:
        """Fetch the details of these candidates in one call while the store answers."""
        wanted = list(ids)
        self.session.call(lambda _: self.catalog.prefetch(wanted), None)

    def prefetch_around(self) -> None:
        """The details of the candidates of the current target, of those rendered ahead and
        behind, and of the next candidate, in one call."""
        around = self.cursor.around(1, 1 + self.ahead)
        if not around:
            return
        ids = [t.candidate_id for t in around]
        position = self.cursor.position or 0
        later = [t.candidate_id for t in self.cursor.targets[position:]
                 if t.candidate_id != ids[-1]][:1]
        self.prefetch(ids + later)
