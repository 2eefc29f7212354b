"""The review's state and every decision the window makes, without Qt.

The controller is composed of parts, each a class of its own file with declared fields:

* :class:`~.store_session.StoreSession` (``session``): the open store, whether it answers, the
  verdicts kept while it does not, and what to say about it; the one place that catches the store
  going away, so that every failure warns alike.
* :class:`~.catalog.Catalog` (``catalog``): every candidate's summary, and details on demand.
* :class:`~.review_statuses.ReviewStatuses` (``statuses``): every target's status and this
  reviewer's verdict, shown as no peeking allows.
* :class:`~.cursor.Cursor` (``cursor``): the targets in order and the one on screen.
* :class:`~.display.Display` (``display``): view, heat map, neutral face, player.
* :class:`~.render_plan.RenderPlan` (``plan``): which faces to render, in which order, with
  which values and keys (the window asks it directly).
* :class:`~.drawn_faces.Drawings` (``drawings``): what the head draws of each set of values.
* :class:`~.wording.Wording` (``wording``): the header and the words about a face.
* :class:`~.comments.CommentBook` (``comments``): each reviewer's drafts, by face.
* :class:`~.reading.Reading` (``reading``): the reviewer's own view of the review, or the lead's.
* :class:`~.undoing.Undoing` (``undoing``): which verdict an undo would take back.

The controller itself holds the decisions that change more than one part (judge, undo, move,
generate, switch stores, take in others' changes) and tells its listeners what changed, so that
the widgets only display its state and call its methods.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import replace

from ...core import generate as gen
from ...core.errors import FapreviewError, RuleError
from ...core.lexicon import Lexicon
from ...core.library import Library
from ...core.players import Player
from ...core.review_terms import Target, TargetStatus, Verdict, View
from .blinding import status_text
from .catalog import Catalog
from .comments import CommentBook
from .cursor import Cursor
from .display import Display
from .drawn_faces import Drawings
from .fap_rows import FapRow, fap_rows
from .filters import FILTERS, NoStoreError
from .outbox import Act
from .ports import (AlreadyStoredError, CandidateItem, CandidateSummary, SampleItem,
                    StorePort, sample_keys)
from .reading import Reading
from .render_plan import RenderPlan
from .review_statuses import ReviewStatuses
from .store_session import StoreSession
from .undoing import PendingUndo, Undoing, undo_words
from .wording import Wording

class ReviewController:
    """One reviewer's review session over one store (see the module's docstring for its parts).

    The controller owns the store it is given: switching databases closes the one it replaces and
    :meth:`close` the last; the render queue reads the store's PNG cache through ``session``.

    Listeners get a set of what changed: ``items``, ``statuses``, ``position``, ``display``
    (view, heat map, neutral), ``head`` (what the head cannot show), ``library``, ``connection``
    (the store went out of reach, or came back: :meth:`connection_text`)."""

    def __init__(self, lexicon: Lexicon, library: Library, store: StorePort | None = None,
                 reviewer: str | None = None, *, clock: Callable[[], float] = time.monotonic,
                 ahead: int = 2, load_library: Callable[[], Library] | None = None) -> None:
        self.lexicon = lexicon
        self.library = library
        #: How to read the library again (the files given and this database's corrected
        #: profiles); None: the library is fixed.
        self.load_library = load_library
        self.reviewer = reviewer
        self.session = StoreSession(self.describe, store)
        self.catalog = Catalog()
        self.statuses = ReviewStatuses(self.catalog)
        self.cursor = Cursor(clock)
        self.display = Display()
        self.plan = RenderPlan(self.catalog, self.cursor, self.display, self.session, ahead)
        self.wording = Wording(self.catalog, self.cursor, self.statuses, self.display,
                               self.session, self.candidate, lambda: self.reviewer)
        self.comments = CommentBook(lambda: self.reviewer)
        self.reading = Reading(self.session, self.statuses, lambda: self.reviewer)
        self.undoing = Undoing(self.session, lambda: self.reviewer)
        self.drawings = Drawings()  # what the head draws (the window gives it the render port)
        self._listeners: list[Callable[[set[str]], None]] = []
        self._seen_version: int | None = None  # the store's data_version when last synced
        if store is not None:
            self.reading.read_as(reviewer)  # the store shows this reviewer what they may see
            self.reload()

    # -- what the widgets read -------------------------------------------------------------------

    @property
    def store(self) -> StorePort | None:
        return self.session.store

    @store.setter
    def store(self, store: StorePort | None) -> None:
        """Read from ``store`` from now on, without closing the one before (a test's port around
        the same database); :meth:`set_store` switches databases."""
        self.session.store = store

    @property
    def items(self) -> list[CandidateSummary]:
        """Every candidate of the review, as the list shows it, in id order."""
        return self.catalog.entries

    @property
    def targets(self) -> list[Target]:
        return self.cursor.targets

    @property
    def position(self) -> int | None:
        return self.cursor.position

    @property
    def current_target(self) -> Target | None:
        return self.cursor.current

    @property
    def current_candidate(self) -> CandidateItem | None:
        target = self.cursor.current
        return None if target is None else self.candidate(target.candidate_id)

    @property
    def current_sample(self) -> SampleItem | None:
        target, cand = self.cursor.current, self.current_candidate
        return None if target is None or cand is None else cand.sample(target.sample_index)

    def status(self, target: Target) -> TargetStatus:
        """The target's status as this reviewer may see it (no peeking, unless the lead view)."""
        return self.statuses.shown(target)

    def visible(self, target: Target, filter_name: str) -> bool:
        return FILTERS[filter_name](self.status(target))

    def candidate(self, candidate_id: int) -> CandidateItem | None:
        """The candidate's details (fetched from the store the first time); None when the
        review does not hold it, or the store cannot be reached to say."""
        if candidate_id not in self.catalog.by_id:
            return None
        if self.catalog.cached(candidate_id):
            return self.catalog.detail(candidate_id)
        return self.session.call(lambda _: self.catalog.detail(candidate_id), None)

    def loaded(self, candidate_id: int) -> bool:
        """Whether the candidate can be shown now (its details kept, or the store in reach)."""
        return self.catalog.cached(candidate_id) or self.session.link.down is None

    def describe(self, target: Target) -> str:
        return self.wording.describe(target)

    def header(self) -> str:
        return self.wording.header(self.plan.sample_values)

    # -- listeners -------------------------------------------------------------------------------

    def subscribe(self, fn: Callable[[set[str]], None]) -> None:
        self._listeners.append(fn)

    def _changed(self, *what: str) -> None:
        if "position" in what:
            self.plan.prefetch_around()  # so that a store going away leaves the next ones at hand
        for fn in list(self._listeners):
            fn(set(what))

    # -- store, reviewer, library ----------------------------------------------------------------

    def require_store(self) -> StorePort:
        if self.session.store is None:
            raise NoStoreError()
        return self.session.store

    def set_store(self, store: StorePort | None) -> None:
        """Switch databases: review and render cache move to ``store`` at once, and the store it
        replaces is closed (the controller owns what it is given)."""
        if self.session.outbox and store is not self.session.store:
            raise FapreviewError(f"{len(self.session.outbox)} verdict(s) have not reached the open "
                                 "review yet (its store is out of reach): open another once they "
                                 "are sent")
        if store is not self.session.store:
            self.reading.end_lead()  # (recorded in the review it was on)
        old = self.session.open(store)
        self.cursor.position = None
        self._seen_version = None
        problem = None
        if store is not None:  # the store shows this reviewer what they may see only
            self.reviewer, problem = self.reading.open(store, self.reviewer)
        self.reload()
        if self.load_library is not None:  # the corrected profiles of the database now open
            self.reload_library()
        if old is not None and old is not store:
            old.close()
        if problem is not None:
            raise problem

    def close(self) -> None:
        """Close the open database (the app is quitting)."""
        self.session.close()

    def set_reviewer(self, name: str) -> None:
        name = name.strip()
        if not name:
            raise FapreviewError("a reviewer needs a name: every verdict is recorded under it")
        if self.session.store is not None:
            name = self.session.store.ensure_reviewer(name) or name
        self.reading.end_lead()  # a lead's view is theirs: the next reviewer starts with their own
        self.reading.read_as(name)  # (refused on a server for another name than the role's)
        self.reviewer = name  # and with their own drafts (CommentBook)
        self.wording.forget()
        self._take_changes()
        if self.cursor.targets:  # a reviewer starts at their queue: the first they have not judged
            self.cursor.position = self._first_unjudged_from(0)
            self.cursor.restart()
        self._changed("statuses", "position")

    def reload(self) -> None:
        """Read every candidate (as the list shows it) and this reviewer's statuses again."""
        current = self.cursor.current
        store = self.session.store
        # Read the version first: a write that lands while we read is noticed next time.
        self._seen_version = store.data_version() if store is not None else None
        delta = store.changes(self.reviewer, None) if store is not None else None
        self.catalog.replace(delta.added if delta else (),
                             store.candidate_items if store is not None else None)
        self.cursor.targets = sample_keys(self.catalog.entries)
        self.cursor.position = None
        self.statuses.replace(delta)
        self.wording.forget()  # their readings and comments too: read again when shown
        if current in self.cursor.targets:
            self.cursor.position = self.cursor.targets.index(current)
        elif self.cursor.targets:
            self.cursor.position = self._first_unjudged_from(0)
        self.cursor.restart()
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

    # -- others' changes -------------------------------------------------------------------------

    def sync(self) -> bool:
        """Take in what another window, process or machine stored since we last looked (its
        candidates, colleagues' verdicts), reading only what changed; True when something did.
        Nothing is asked of a store that is out of reach (:meth:`tick` probes it)."""
        version = self.session.call(lambda store: store.data_version(), None)
        if version is None or version == self._seen_version:
            return False
        self._seen_version = version
        what = self._take_changes()
        if what is None:
            return False
        if self.load_library is not None:  # a colleague may have corrected a library profile
            self.session.call(lambda _: self.reload_library(only_if_changed=True), None)
        self._changed(*what)
        return True

    def tick(self) -> bool:
        """The window's timer: take in others' changes, or, while the store is out of reach,
        probe it (off the GUI thread) and catch up once it answers. True when something changed."""
        if self.session.store is None:
            return False
        if self.session.link.down is None:
            return self.sync()
        self.session.probe(self._probed)
        return False

    def _probed(self, back: bool) -> None:
        if not back:
            self._changed("connection")
            return
        self._seen_version = None
        if not self.sync():
            self._changed("connection")

    def _take_changes(self) -> set[str] | None:
        """Read what changed since the mark and take it in (statuses, new candidates): what
        changed, for the listeners (None: the store could not be read)."""
        if self.session.store is None:
            self.statuses.replace(None)
            return {"statuses"}
        delta = self.session.call(lambda store: store.changes(self.reviewer, self.statuses.mark),
                                  None)
        if delta is None:
            return None
        self.wording.forget(self.statuses.take(delta))
        what = {"statuses"}
        current = self.cursor.current
        if self.catalog.add(delta.added):
            self.cursor.targets = sample_keys(self.catalog.entries)
            self.statuses.touched = None
            if current in self.cursor.targets:
                self.cursor.position = self.cursor.targets.index(current)
            elif self.cursor.targets and self.cursor.position is None:
                self.cursor.position = self._first_unjudged_from(0)
            what |= {"items", "position"}
        return what

    # -- generation ------------------------------------------------------------------------------

    def generate(self, request: gen.Request,
                 confirm: Callable[[str], bool] | None = None) -> list[CandidateItem]:
        """Generate, store, and move to the first new candidate; the new candidates ([], nothing
        stored, when ``confirm``, told first what the head must reduce, says no)."""
        store = self.require_store()
        if self.reviewer is None:
            raise FapreviewError("choose a reviewer first (File > Reviewer...)")
        result = gen.generate(request, self.lexicon, self.library)
        if not result.candidates:
            raise RuleError("the request gave no candidate (the library holds no profile for it)")
        if not self.drawings.confirmed(result, confirm):
            return []
        try:
            ids = store.add_result(result, self.reviewer)
        except AlreadyStoredError as err:  # never a silent duplicate: say where the first one is
            stored = [self.catalog.by_id[i] for i in err.candidate_ids if i in self.catalog.by_id]
            err.target = sample_keys(stored[:1])[0] if stored else None
            raise
        self.reload()
        listed = [i for i in ids if i in self.catalog.by_id]
        self.plan.prefetch(listed)
        new = [c for c in map(self.candidate, listed) if c is not None]
        if new:
            self.go_to(sample_keys(new[:1])[0])
        return new

    # -- moving ----------------------------------------------------------------------------------

    def go_to(self, target: Target | None) -> None:
        if target is None or target not in self.cursor.targets:
            return
        self.require_loaded(target.candidate_id)
        self.cursor.move_to(self.cursor.targets.index(target))
        self._changed("position")

    def go(self, delta: int) -> None:
        """Previous / next sample (across candidates), stopping at the ends."""
        self.go_to(self.cursor.step(delta))

    def go_candidate(self, delta: int) -> None:
        """First sample of the previous / next candidate."""
        target = self.cursor.current
        if target is None:
            self.go(0)
            return
        ids = [c.id for c in self.catalog.entries]
        index = min(max(ids.index(target.candidate_id) + delta, 0), len(ids) - 1)
        self.go_to(sample_keys([self.catalog.entries[index]])[0])

    def require_loaded(self, candidate_id: int) -> None:
        if not self.loaded(candidate_id):
            raise FapreviewError(f"candidate {candidate_id} is not loaded yet and the review "
                                 "store is out of reach: it shows once the store is back")

    def _first_unjudged_from(self, start: int) -> int:
        targets = self.cursor.targets
        return next((i for i in range(start, len(targets)) if self.statuses.mine(targets[i]) is None),
                    start)

    # -- verdicts --------------------------------------------------------------------------------

    def judge(self, verdict: Verdict, comment: str | None = None,
              target: Target | None = None, *, advance: bool = True) -> Target:
        """Record a verdict on ``target`` or the current one: committed before this returns, or,
        while the store is out of reach, kept with its UUID and sent once it is back; when it was
        the current one and ``advance``, move on to the next (the compare grid keeps its
        selection where the reviewer put it, unless set to move on)."""
        self.require_store()
        if self.reviewer is None:
            raise FapreviewError("choose a reviewer first (File > Reviewer...)")
        current = self.cursor.current
        target = target or current
        if target is None:
            raise FapreviewError("nothing to judge yet: generate candidates for a word first")
        seconds = self.cursor.judging_seconds() if target == current else None
        typed = self.comments.take(target)  # the comment typed on this target, and no other
        comment = typed if comment is None else comment
        act = Act("verdict", self.reviewer, target, verdict, (comment or "").strip() or None,
                  seconds, before=self.statuses.raw(target))
        self.undoing.given.add(act.uuid)
        try:
            what = self._deliver(act)
        except BaseException:
            self.comments.give_back(target, typed)
            raise
        self.wording.note = None
        after = self.cursor.next_one()
        if advance and target == current and after is not None and self.loaded(after.candidate_id):
            self.cursor.move_to((self.cursor.position or 0) + 1)
            what.add("position")
        self._changed(*what)
        return target

    def _deliver(self, act: Act) -> set[str]:
        """Send a verdict, or keep it (shown as given) to send once the store is back."""
        sent, _ = self.session.send(act)
        what = self._take_changes() if sent else None
        if what is None:  # kept, or stored while what changed could not be read: shown as given
            assert act.target is not None
            self.statuses.show_kept(act.target, act.verdict)
            return {"statuses", "connection"}
        return what

    def undo(self, expect: PendingUndo | None = None) -> Target | None:
        """Undo this reviewer's latest verdict and go back to what it was on: at once, or, while
        the store is out of reach, by taking back a verdict that never left (certainly not
        stored) or by keeping the undo to send later (its target is not known until then).
        ``expect``: the verdict the reviewer was told of (``undoing.pending()``); refused when
        another is the latest by now. The header says which verdict was undone."""
        self.require_store()
        if self.reviewer is None:
            return None
        told = self.undoing.still(expect)
        if not self.session.reachable:
            dropped = self.session.outbox.take_back(self.reviewer)
            if dropped is not None and dropped.target is not None:
                self.statuses.show_kept(dropped.target, None, dropped.before)
                self.comments.give_back(dropped.target, dropped.comment)
                self._changed("statuses", "connection")
                return self._back_to(dropped.target, told)
        sent, undone = self.session.send(Act("undo", self.reviewer))
        what = (self._take_changes() if sent else None) or {"connection"}
        if undone is not None:
            self.comments.give_back(undone.target, undone.comment)
        self._changed(*what)
        return None if undone is None else self._back_to(undone.target, told)

    def _back_to(self, target: Target, told: PendingUndo | None = None) -> Target:
        if target not in self.cursor.targets and target.candidate in self.cursor.targets:
            target = target.candidate
        if told is not None and told.target is not None:
            self.wording.note = (target, f"Undone: {undo_words(told, self.describe)}")
        self.go_to(target)
        return target

    # -- no peeking ------------------------------------------------------------------------------

    def set_lead_view(self, on: bool) -> None:
        """Show every status and verdict (a lead's, recorded: :class:`Reading`), or only what
        this reviewer may see; every status is read again, as the store now shows it."""
        if not self.reading.turn_lead(bool(on)):
            return
        self.statuses.mark = None  # read everything again
        self.wording.forget()
        self._take_changes()
        self.statuses.touched = None  # every shown status may change, not only the last verdict's
        self._changed("statuses", "position")

    # -- display ---------------------------------------------------------------------------------

    def set_view(self, view: View) -> None:
        self.display.set_view(view)
        self._changed("display")

    def toggle_view(self) -> None:
        self.set_view(self.display.next_view())

    def set_heatmap(self, on: bool) -> None:
        self.display.heatmap = bool(on)
        self._changed("display")

    def set_neutral(self, on: bool) -> None:
        if self.display.neutral != bool(on):
            self.display.neutral = bool(on)
            self._changed("display")

    def set_player(self, player: Player) -> None:
        """Draw the faces as ``player`` shows them ("xface": its lip partner rule applied)."""
        self.display.set_player(player)
        self._changed("display")

    def set_cannot_show(self, cannot_show: Mapping[int, str]) -> None:
        """What the render service's head cannot show (FAP -> why), once the service is up: the
        FAP table marks those FAPs and the header names the current candidate's."""
        self.display.cannot_show = dict(cannot_show)
        self._changed("head")

    def fap_rows(self) -> list[FapRow]:
        cand, target = self.current_candidate, self.cursor.current
        if cand is None or target is None:
            return []
        review = f"\n\nReview status: {status_text(self.status(target).status)}"
        drawn = self.drawings.of(self.plan.shown_values(target), ask=False)
        return [replace(r, detail=r.detail + review)
                for r in fap_rows(cand, self.current_sample, self.display.cannot_show, drawn)]
