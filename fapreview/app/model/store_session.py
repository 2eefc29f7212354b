"""The review's store as one session: the store (or none), whether it answers, the acts kept while
it does not, and what the window must say about it once.

Every call the review makes to the store goes through :meth:`StoreSession.call` (or
:meth:`StoreSession.send` for a verdict or an undo), which is the one place that catches the store
going away (:class:`~.ports.StoreOffline`): whichever call finds it first, the reviewer is told
once that the store is out of reach and that their verdicts are kept, and from then on no call
reaches for the store (they answer from what the window holds) until a probe finds it back.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, TypeVar

from ...core.review_terms import Target
from .link import Link
from .outbox import Act, Outbox, Sent
from .ports import RenderKey, StoreOffline, StorePort

T = TypeVar("T")
NoticeKind = Literal["warning", "info"]

#: What the reviewer is told when the store goes away, after the store's own words.
KEPT_WARNING = "Verdicts you give meanwhile are kept and sent when it is back."


@dataclass
class StoreSession:
    """One open store (or none) and its reachability. ``describe`` names a target as people do
    (the controller's words), for the notices about kept acts."""

    describe: Callable[[Target], str]
    store: StorePort | None = None
    link: Link = field(default_factory=Link)
    #: Verdicts and undos not yet acknowledged by the store, in the order they were given.
    outbox: Outbox = field(default_factory=Outbox)
    #: What the window says once (:meth:`take_notices`): ("warning", text) stays until read,
    #: ("info", text) goes to the status bar.
    notices: list[tuple[NoticeKind, str]] = field(default_factory=list)

    @property
    def reachable(self) -> bool:
        """A store is open and, as far as the review knows, answers."""
        return self.store is not None and self.link.down is None

    def open(self, store: StorePort | None) -> StorePort | None:
        """Use ``store`` from now on (reachable until a call says otherwise); the one it
        replaces, for the caller to close."""
        old, self.store = self.store, store
        self.link.up()
        return old

    # -- the one place that catches the store going away -----------------------------------------

    def call(self, fn: Callable[[StorePort], T], default: T) -> T:
        """``fn(store)``, or ``default`` when no store is open, when it is known to be out of
        reach, or when this call finds it gone (said once, :meth:`went_away`)."""
        store = self.store
        if store is None or self.link.down is not None:
            return default
        try:
            return fn(store)
        except StoreOffline as err:
            self.went_away(err)
            return default

    def went_away(self, err: StoreOffline) -> None:
        """The store did not answer: the first time since it last did, the reviewer is told,
        whatever call found it out."""
        if self.link.lost(err):
            self.notices.append(("warning", f"{err}. {KEPT_WARNING}"))

    def send(self, act: Act) -> tuple[bool, Any]:
        """Send a verdict or an undo now: (True, the store's answer) once it is stored, or
        (False, None) when the store is out of reach, the act then kept to send again with its
        UUID (:meth:`reconnect`)."""
        store = self.store
        if store is not None and self.link.down is None:
            try:
                return True, act.send(store)
            except StoreOffline as err:
                self.went_away(err)
        self.outbox.keep(act)
        return False, None

    # -- while it is away --------------------------------------------------------------------------

    def probe(self, answered: Callable[[bool], None]) -> None:
        """Ask the store once, off the window's thread; on the answer (on the window's thread)
        reconnect and call ``answered(True)``, or ``answered(False)`` while it is still away."""
        store = self.store
        if store is None:
            return

        def back(err: StoreOffline | None) -> None:
            if store is not self.store:
                return  # another review was opened meanwhile
            if err is not None:
                self.link.down = err  # still away: nothing new to tell
                answered(False)
                return
            self.reconnect(store)
            answered(True)

        self.link.probe(store.ping, back)

    def reconnect(self, store: StorePort) -> Sent:
        """The store answers again: send the kept acts in order and say what came of them."""
        self.link.up()
        sent = self.outbox.flush(store)
        for act, why in sent.refused:
            self.notices.append(("warning", f"{act.text(self.describe)} was not stored, and is "
                                            f"not sent again: {why}"))
        self.notices.append(("info", f"reconnected to {store.location}"
                             + (f": {len(sent.stored)} kept act(s) stored" if sent.stored else "")))
        if sent.offline is not None:
            self.went_away(sent.offline)
        return sent

    def connection_text(self) -> str | None:
        """The status bar's line while the store is out of reach (None while it answers)."""
        return self.link.text(len(self.outbox))

    def take_notices(self) -> list[tuple[NoticeKind, str]]:
        """What the window should say once, and then forget."""
        out, self.notices = self.notices, []
        return out

    # -- the render cache (the render queue's PngCache) ------------------------------------------

    def cached_png(self, key: RenderKey, head: str) -> bytes | None:
        return self.call(lambda store: store.cached_png(key, head), None)

    def cache_png(self, key: RenderKey, head: str, png: bytes) -> None:
        self.call(lambda store: store.cache_png(key, head, png), None)

    def close(self) -> None:
        if self.store is not None:
            self.store.close()
