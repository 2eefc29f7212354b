"""The review controller's side that talks to a store which may change under it and may go away:
statuses refreshed from what changed since the last look, acts sent with their UUIDs (or kept
while the store is out of reach), and the link watched and probed until the store is back.

A mixin of :class:`~.controller.ReviewController` (which owns the attributes used here: ``store``,
``reviewer``, ``statuses``, ``targets``, ``position``, ``catalog``, ``outbox``, ``link``), so that
the controller keeps the review's decisions and this module the traffic with the store.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from ...core.errors import FapreviewError
from .outbox import Act
from .ports import (CandidateItem, RenderKey, StoreOffline, StorePort, Target, TargetStatus,
                    Undone, sample_keys)

class Syncing:
    """Refreshing, sending and reconnecting (see the module's docstring)."""

    # -- what changed -----------------------------------------------------------------------------

    def sync(self) -> bool:
        """Take in what another window, process or machine stored since we last looked (its
        candidates, colleagues' verdicts), reading only what changed; True when something did.
        Nothing is asked of a store that is out of reach (:meth:`tick` probes it)."""
        if self.store is None or self.link.down is not None:
            return False
        try:
            version = self.store.data_version()
            if version == self._seen_version:
                return False
            self._seen_version = version
            what = self._apply_changes()
            if self.load_library is not None:  # a colleague may have corrected a library profile
                self.reload_library(only_if_changed=True)
        except StoreOffline as err:
            self._went_away(err)
            return False
        self._changed(*what)
        return True

    def _apply_changes(self) -> set[str]:
        """Read what changed since the mark and take it in (statuses, new candidates): what
        changed, for the listeners. ``touched`` names the targets whose status was read."""
        if self.store is None:
            self.statuses, self.touched = {}, None
            return {"statuses"}
        delta = self.store.changes(self.reviewer, self._mark)
        self._mark = delta.mark
        if delta.everything:
            self.statuses, self.touched = dict(delta.statuses), None
            self._notes.clear()
        else:
            self.statuses.update(delta.statuses)
            self.touched = set(delta.statuses)
            for target in delta.statuses:  # their reasons and comments are read again when shown
                self._notes.pop(target[0], None)
        what = {"statuses"}
        current = self.current_target
        if self.catalog.add(delta.added):
            self.targets = sample_keys(self.items)
            self.touched = None
            if current in self.targets:
                self.position = self.targets.index(current)
            elif self.targets and self.position is None:
                self.position = self._first_unjudged_from(0)
            what |= {"items", "position"}
        return what

    # -- acts -----------------------------------------------------------------------------------

    def send(self, store: StorePort, act: Act) -> set[str]:
        """Send a verdict; while the store is out of reach, keep it (shown as given) to send
        again with its UUID. What changed, for the listeners."""
        act.before = self.statuses.get(act.target, TargetStatus())
        if self.link.down is None:
            try:
                act.send(store)
                return self._apply_changes()
            except StoreOffline as err:
                self._went_away(err)
        self.outbox.keep(act)
        self._show_kept(act.target, act.verdict)
        return {"statuses", "connection"}

    def send_undo(self, store: StorePort) -> tuple[Undone | None, set[str]]:
        """Undo the reviewer's latest verdict: at once, or, while the store is out of reach,
        by taking back a verdict that never left (certainly not stored) or by keeping the undo
        to send later. What it undid (its target and comment; None: nothing, or not known yet)
        and what changed."""
        assert self.reviewer is not None
        act = Act("undo", self.reviewer)
        if self.link.down is None:
            try:
                undone = act.send(store)
                return undone, self._apply_changes()
            except StoreOffline as err:
                self._went_away(err)
                self.outbox.keep(act)
                return None, {"connection"}
        dropped = self.outbox.take_back(self.reviewer)
        if dropped is not None:
            self._show_kept(dropped.target, None, dropped.before)
            assert dropped.target is not None
            return Undone(dropped.target, dropped.comment), {"statuses", "connection"}
        self.outbox.keep(act)
        return None, {"connection"}

    def _show_kept(self, target: Target | None, verdict: Any,
                   before: TargetStatus | None = None) -> None:
        """Show an act kept for later as if stored (``mine``); its overall status follows once
        it is sent."""
        if target is None:
            return
        old = self.statuses.get(target, TargetStatus())
        self.statuses[target] = before if before is not None else TargetStatus(verdict, old.status)
        self.touched = {target}

    # -- the link -------------------------------------------------------------------------------

    def _went_away(self, err: StoreOffline) -> None:
        if self.link.lost(err):
            self.notices.append(("warning", f"{err}. Verdicts you give meanwhile are kept and "
                                 "sent when it is back."))

    def tick(self) -> bool:
        """The window's timer: take in others' changes, or, while the store is out of reach,
        probe it (off the GUI thread) and catch up once it answers. True when something changed."""
        if self.store is None:
            return False
        if self.link.down is None:
            return self.sync()
        store = self.store
        self.link.probe(store.ping, lambda err: self._probed(store, err))
        return False

    def _probed(self, store: StorePort, err: StoreOffline | None) -> None:
        if store is not self.store:
            return  # another review was opened meanwhile
        if err is not None:
            self.link.down = err
            self._changed("connection")
            return
        self.link.up()
        sent = self.outbox.flush(store)
        for act, why in sent.refused:
            self.notices.append(("warning", f"{act.text(self.describe)} was not stored, and is not sent "
                                             f"again: {why}"))
        self.notices.append(("info", f"reconnected to {store.location}"
                             + (f": {len(sent.stored)} kept act(s) stored" if sent.stored else "")))
        if sent.offline is not None:
            self._went_away(sent.offline)
        self._seen_version = None
        if not self.sync():
            self._changed("connection")

    def connection_text(self) -> str | None:
        """The status bar's line while the store is out of reach (None while it answers)."""
        return self.link.text(len(self.outbox))

    def take_notices(self) -> list[tuple[str, str]]:
        """What the window should say once, and then forget: ("warning", text) for a message
        that stays until read, ("info", text) for the status bar."""
        out, self.notices = self.notices, []
        return out

    # -- details on demand, and the render cache ------------------------------------------------

    def candidate(self, candidate_id: Any) -> CandidateItem | None:
        """The candidate's details (fetched from the store the first time); None when the
        store does not hold it, or cannot be reached to say."""
        if candidate_id not in self._by_id:
            return None
        try:
            return self.catalog.detail(candidate_id)
        except StoreOffline as err:
            self.link.lost(err)
            return None

    def cached_png(self, key: RenderKey, head: str) -> bytes | None:
        if self.store is None or self.link.down is not None:
            return None
        try:
            return self.store.cached_png(key, head)
        except StoreOffline as err:
            self.link.lost(err)
            return None

    def cache_png(self, key: RenderKey, head: str, png: bytes) -> None:
        if self.store is not None and self.link.down is None:
            try:
                self.store.cache_png(key, head, png)
            except StoreOffline as err:
                self.link.lost(err)

    def prefetch(self, ids: Iterable[Any]) -> None:
        """Fetch the details of these candidates in one call while the store answers."""
        if self.link.down is None:
            try:
                self.catalog.prefetch(ids)
            except StoreOffline as err:
                self._went_away(err)

    def prefetch_around(self) -> None:
        """The details of the candidates of the current target, of those rendered ahead and
        behind, and of the next candidate, in one call."""
        if self.position is None or not self.targets:
            return
        around = self.targets[max(0, self.position - 1):self.position + 2 + self.ahead]
        ids = [t[0] for t in around]
        later = [t[0] for t in self.targets[self.position:] if t[0] != ids[-1]][:1]
        self.prefetch(ids + later)

    def loaded(self, candidate_id: Any) -> bool:
        """Whether the candidate can be shown now (its details kept, or the store in reach)."""
        return self.catalog.cached(candidate_id) or self.link.down is None

    def require_loaded(self, candidate_id: Any) -> None:
        if not self.loaded(candidate_id):
            raise FapreviewError(f"candidate {candidate_id} is not loaded yet and the review "
                                 "store is out of reach: it shows once the store is back")
