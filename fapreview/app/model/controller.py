"""The review's state and every decision the window makes, without Qt.

What is current (candidate, sample), what the keys do (judge, undo, move), what to render and in
which order, what the FAP table and the header above the render show, and which database is open
all live here, so that they are tested without a window and the widgets only display the
controller's state and call its methods (the ndv split).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import replace
from typing import Any

from ...core import generate as gen
from ...core.errors import FapreviewError, RuleError
from ...core.lexicon import Lexicon
from ...core.library import Library
from ...core.players import PLAYERS, Player, shown_by
from ...core.profile import centre_value
from .catalog import Catalog, CandidateEntry
from .blinding import status_text
from .comments import CommentBook
from .describing import Describing
from .fap_rows import FapRow, fap_rows
from .link import Link
from .outbox import Act, Outbox
from .ports import (VIEWS, AlreadyStoredError, CandidateItem, CandidateNotes, RenderKey,
                    SampleItem, StorePort, Target, TargetStatus, Verdict, View, sample_keys)
from .syncing import Syncing

#: List filters: label -> predicate on (my verdict, overall status).
FILTERS: dict[str, Callable[[TargetStatus], bool]] = {
    "all": lambda s: True,
    "not judged by me": lambda s: s.mine is None,
    "skipped by me": lambda s: s.mine == "skip",
    "approved": lambda s: s.status == "approved",
    "rejected": lambda s: s.status == "rejected",
    "pending": lambda s: s.status == "pending",
}


#: Size in pixels of the review's large render (the compare grid asks for its own sizes).
MAIN_SIZE = 512
#: Time on one sample beyond which it is not recorded as time spent (the store takes up to a day).
MAX_SECONDS = 86_400.0


class NoStoreError(FapreviewError):
    """An action that needs the database while none is open."""

    def __init__(self) -> None:
        super().__init__("no review database is open: use File > Open database...")


class ReviewController(Describing, Syncing):
    """One reviewer's review session over one store.

    The controller owns the store it is given: switching databases closes the one it replaces and
    :meth:`close` the last, and the render queue reads the store's PNG cache through the
    controller (:meth:`cached_png`), so that one call switches everything.

    Listeners get a set of what changed: ``items``, ``statuses``, ``position``, ``display``
    (view, heat map, neutral), ``head`` (what the head cannot show), ``library``, ``connection``
    (the store went out of reach, or came back: :meth:`connection_text`)."""

    def __init__(self, lexicon: Lexicon, library: Library, store: StorePort | None = None,
                 reviewer: str | None = None, *, clock: Callable[[], float] = time.monotonic,
                 ahead: int = 2, load_library: Callable[[], Library] | None = None) -> None:
        self.lexicon = lexicon
        self.library = library
        self.load_library = load_library
        self.store = store
        self.reviewer = reviewer
        self.clock = clock
        self.main_size = MAIN_SIZE
        self.ahead = ahead
        self.catalog = Catalog()
        self.items: list[CandidateEntry] = self.catalog.entries
        self.targets: list[Target] = []
        self.statuses: dict[Target, TargetStatus] = {}
        self.position: int | None = None
        self.view: View = "front"
        self.heatmap = False
        self.neutral = False
        self.cannot_show: Mapping[int, str] = {}
        #: The faces are drawn as this player shows them ("xface": its lip partner rule applied).
        self.player: Player = "generic"
        self.comments = CommentBook()
        self._notes: dict[Any, CandidateNotes] = {}  # read once per candidate shown
        #: the lead's view: every status, also of what this reviewer has not judged (no peeking
        #: otherwise: model/blinding.py)
        self.lead_view = False
        self._shown_since = clock()
        self._listeners: list[Callable[[set[str]], None]] = []
        self._by_id: dict[Any, CandidateEntry] = self.catalog.by_id
        self._seen_version: int | None = None  # the store's data_version when last synced
        self._mark: Any = None  # the store's mark of what the statuses were read up to
        #: The targets whose status the latest "statuses" change touched (None: any of them).
        self.touched: set[Target] | None = None
        self.outbox = Outbox()  # acts not acknowledged by the store yet
        self.link = Link()
        self.notices: list[tuple[str, str]] = []  # what the window says once (take_notices)
        if store is not None:
            self.reload()

    # -- listeners -------------------------------------------------------------------------------

    def subscribe(self, fn: Callable[[set[str]], None]) -> None:
        self._listeners.append(fn)

    def _changed(self, *what: str) -> None:
        if "position" in what:
            self.prefetch_around()  # so that a store going away leaves the next ones at hand
        for fn in list(self._listeners):
            fn(set(what))

    # -- store and reviewer ----------------------------------------------------------------------

    def require_store(self) -> StorePort:
        if self.store is None:
            raise NoStoreError()
        return self.store

    def set_store(self, store: StorePort | None) -> None:
        """Switch databases: review and render cache move to ``store`` at once, and the store it
        replaces is closed (the controller owns what it is given)."""
        if self.outbox and store is not self.store:
            raise FapreviewError(f"{len(self.outbox)} verdict(s) have not reached the open "
                                 "review yet (its store is out of reach): open another once they "
                                 "are sent")
        old = self.store
        self.store = store
        self.position = None
        self._seen_version = None
        self.link.up()
        problem = None
        if store is not None and self.reviewer is not None:
            try:
                self.reviewer = store.ensure_reviewer(self.reviewer) or self.reviewer
            except FapreviewError as err:  # (a read-only file) the review opens all the same
                problem = err
        self.reload()
        if self.load_library is not None:  # the corrected profiles of the database now open
            self.reload_library()
        if old is not None and old is not store:
            old.close()
        if problem is not None:
            raise problem

    def close(self) -> None:
        """Close the open database (the app is quitting)."""
        if self.store is not None:
            self.store.close()

    def set_reviewer(self, name: str) -> None:
        name = name.strip()
        if not name:
            raise FapreviewError("a reviewer needs a name: every verdict is recorded under it")
        if self.store is not None:
            name = self.store.ensure_reviewer(name) or name
        self.reviewer = name
        self._refresh_statuses_quiet()
        if self.targets:  # a reviewer starts at their queue: the first target they have not judged
            self.position = self._first_unjudged_from(0)
            self._shown_since = self.clock()
        self._changed("statuses", "position")

    def reload(self) -> None:
        """Read every candidate (as the list shows it) and this reviewer's statuses again."""
        current = self.current_target
        # Read the version first: a write that lands while we read is noticed next time.
        self._seen_version = self.store.data_version() if self.store is not None else None
        delta = self.store.changes(self.reviewer, None) if self.store is not None else None
        self.catalog.replace(delta.added if delta else (),
                             self.store.candidate_items if self.store is not None else None)
        self.items, self._by_id = self.catalog.entries, self.catalog.by_id
        self.targets = sample_keys(self.items)
        self.position = None
        self._mark = delta.mark if delta else None
        self.statuses = dict(delta.statuses) if delta else {}
        self.touched = None
        self._notes.clear()  # their readings and comments too: read again when shown
        if current in self.targets:
            self.position = self.targets.index(current)
        elif self.targets:
            self.position = self._first_unjudged_from(0)
        self._shown_since = self.clock()
        self._changed("items", "statuses", "position")

    def reload_library(self, *, only_if_changed: bool = False) -> None:
        """Read the archetype library again (after a profile of it was corrected, the corrected
        one is there too), when the controller was given a way to load it."""
        if self.load_library is not None:
            library = self.load_library()
            if only_if_changed and (library is self.library or library.digest == self.library.digest):
                return  # the same profiles: nothing for the form and the editor to redo
            self.library = library
        self._changed("library")

    def _refresh_statuses_quiet(self) -> None:
        self._notes.clear()
        self._apply_changes()

    def visible(self, target: Target, filter_name: str) -> bool:
        return FILTERS[filter_name](self.status(target))

    # -- generation ------------------------------------------------------------------------------

    def generate(self, request: gen.Request) -> list[CandidateItem]:
        """Generate, store, and move to the first new candidate; the new candidates."""
        store = self.require_store()
        if self.reviewer is None:
            raise FapreviewError("choose a reviewer first (File > Reviewer...)")
        result = gen.generate(request, self.lexicon, self.library)
        if not result.candidates:
            raise RuleError("the request gave no candidate (the library holds no profile for it)")
        try:
            ids = store.add_result(result, self.reviewer)
        except AlreadyStoredError as err:  # never a silent duplicate: say where the first one is
            stored = [self._by_id[i] for i in err.candidate_ids if i in self._by_id]
            err.target = sample_keys(stored[:1])[0] if stored else None
            raise
        self.reload()
        self.catalog.prefetch([i for i in ids if i in self._by_id])
        new = [self._by_id[i] for i in ids if i in self._by_id]
        if new:
            first = sample_keys(new[:1])[0]
            self.go_to(first)
        return new

    # -- where we are ----------------------------------------------------------------------------

    @property
    def current_target(self) -> Target | None:
        if self.position is None or not self.targets:
            return None
        return self.targets[self.position]

    @property
    def current_candidate(self) -> CandidateItem | None:
        t = self.current_target
        return None if t is None else self.candidate(t[0])

    @property
    def current_sample(self) -> SampleItem | None:
        t = self.current_target
        cand = self.current_candidate
        if t is None or t[1] is None or cand is None:
            return None
        return next(s for s in cand.samples if s.id == t[1])

    def go_to(self, target: Target | None) -> None:
        if target is None or target not in self.targets:
            return
        self.require_loaded(target[0])
        index = self.targets.index(target)
        if index != self.position:
            self.position = index
            self._shown_since = self.clock()
        self._changed("position")

    def go(self, delta: int) -> None:
        """Previous / next sample (across candidates), stopping at the ends."""
        if not self.targets:
            return
        start = 0 if self.position is None else self.position
        self.go_to(self.targets[min(max(start + delta, 0), len(self.targets) - 1)])

    def go_candidate(self, delta: int) -> None:
        """First sample of the previous / next candidate."""
        cand = self.current_candidate
        if cand is None:
            self.go(0)
            return
        ids = [c.id for c in self.items]
        index = min(max(ids.index(cand.id) + delta, 0), len(ids) - 1)
        self.go_to(sample_keys([self.items[index]])[0])

    def _first_unjudged_from(self, start: int) -> int:
        for i in range(start, len(self.targets)):
            if self.statuses.get(self.targets[i], TargetStatus()).mine is None:
                return i
        return start

    # -- verdicts --------------------------------------------------------------------------------

    def judge(self, verdict: Verdict, comment: str | None = None,
              target: Target | None = None) -> Target:
        """Record a verdict on ``target`` or the current one: committed before this returns, or,
        while the store is out of reach, kept with its UUID and sent once it is back (see
        :mod:`.syncing`); when it was the current one, move on to the next."""
        store = self.require_store()
        if self.reviewer is None:
            raise FapreviewError("choose a reviewer first (File > Reviewer...)")
        current = self.current_target
        target = target or current
        if target is None:
            raise FapreviewError("nothing to judge yet: generate candidates for a word first")
        seconds = max(0.0, self.clock() - self._shown_since) if target == current else None
        if seconds is not None and not (math.isfinite(seconds) and seconds <= MAX_SECONDS):
            seconds = None  # a clock jump, or a reviewer away for a day: not time spent judging
        typed = self.comments.take(target)  # the comment typed on this target, and no other
        comment = typed if comment is None else comment
        act = Act("verdict", self.reviewer, target, verdict, (comment or "").strip() or None,
                  seconds)
        try:
            what = self.send(store, act)
        except BaseException:
            self.comments.give_back(target, typed)
            raise
        if target == current and self.position is not None \
                and self.position + 1 < len(self.targets) \
                and self.loaded(self.targets[self.position + 1][0]):
            self.position += 1
            self._shown_since = self.clock()
            what.add("position")
        self._changed(*what)
        return target

    def undo(self) -> Target | None:
        """Undo this reviewer's latest verdict and go back to what it was on."""
        store = self.require_store()
        if self.reviewer is None:
            return None
        undone, what = self.send_undo(store)
        target = None if undone is None else undone.target
        if undone is not None:
            self.comments.give_back(undone.target, undone.comment)
        self._changed(*what)
        if target is not None:
            if target not in self.targets and (target[0], None) in self.targets:
                target = (target[0], None)
            self.go_to(target)
        return target

    # -- display ---------------------------------------------------------------------------------

    def set_view(self, view: View) -> None:
        if view not in VIEWS:
            raise FapreviewError(f"unknown view {view!r}")
        self.view = view
        self._changed("display")

    def toggle_view(self) -> None:
        self.set_view(VIEWS[(VIEWS.index(self.view) + 1) % len(VIEWS)])

    def set_heatmap(self, on: bool) -> None:
        self.heatmap = bool(on)
        self._changed("display")

    def set_neutral(self, on: bool) -> None:
        if self.neutral != bool(on):
            self.neutral = bool(on)
            self._changed("display")

    def set_player(self, player: Player) -> None:
        """Draw the faces as ``player`` shows them ("xface": its lip partner rule applied)."""
        if player not in PLAYERS:
            raise FapreviewError(f"unknown player {player!r}")
        self.player = player
        self._changed("display")

    def shown_values(self, target: Target) -> dict[int, int]:
        """The values drawn for a target: its sample's, as the chosen player shows them."""
        return shown_by(self.player, self.sample_values(target))

    def sample_values(self, target: Target) -> Mapping[int, int]:
        """What a target looks like: its sample's values, or the range centres of a candidate
        without samples."""
        cand = self.catalog.detail(target[0])
        if target[1] is not None:
            return next(s for s in cand.samples if s.id == target[1]).values
        return {f: centre_value(r) for f, r in cand.faps.items()}

    def key_for(self, target: Target, size: int | None = None, view: View | None = None,
                heatmap: bool | None = None) -> RenderKey:
        mode = "heatmap" if (self.heatmap if heatmap is None else heatmap) else "plain"
        stored = target[1] is not None and self.player == "generic"  # the store caches as stored
        return RenderKey.of(self.shown_values(target), view or self.view,
                            size or self.main_size, mode, target if stored else None)

    def neutral_key(self, size: int | None = None) -> RenderKey:
        return RenderKey.neutral(self.view, size or self.main_size)

    def shown_key(self) -> RenderKey:
        """What the large view should show now (the neutral face while Space is held)."""
        target = self.current_target
        if self.neutral or target is None:  # nothing generated yet: the neutral head
            return self.neutral_key()
        return self.key_for(target)

    def main_keys(self) -> list[RenderKey]:
        """What to render for the review, most urgent first: the face on screen, the neutral face
        (Space), then the next samples (rendered ahead, so "next" shows at once)."""
        keys = [self.shown_key()]
        target = self.current_target
        if target is not None:
            keys.append(self.key_for(target))
            keys.append(self.neutral_key())
            assert self.position is not None
            ahead = self.targets[self.position + 1:self.position + 1 + self.ahead]
            if self.position > 0:
                ahead.append(self.targets[self.position - 1])
            self.prefetch({t[0] for t in ahead})
            keys.extend(self.key_for(t) for t in ahead if self.catalog.cached(t[0]))
        return list(dict.fromkeys(keys))

    def batch_keys(self, candidate_ids: list[Any]) -> list[RenderKey]:
        """Every sample of these candidates at the review size and view: the background batch
        after a generation."""
        items = [self._by_id[i] for i in candidate_ids if i in self._by_id]
        self.prefetch([c.id for c in items])
        return [self.key_for(t, heatmap=False) for t in sample_keys(items)
                if self.catalog.cached(t[0])]

    def fap_rows(self) -> list[FapRow]:
        cand, target = self.current_candidate, self.current_target
        if cand is None or target is None:
            return []
        review = f"\n\nReview status: {status_text(self.status(target).status)}"
        return [replace(r, detail=r.detail + review)
                for r in fap_rows(cand, self.current_sample, self.cannot_show)]

    # -- the head and its render cache -----------------------------------------------------------

    def set_cannot_show(self, cannot_show: Mapping[int, str]) -> None:
        """What the render service's head cannot show (FAP -> why), once the service is up: the
        FAP table marks those FAPs and the header names the current candidate's."""
        self.cannot_show = dict(cannot_show)
        self._changed("head")
