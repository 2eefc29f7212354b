"""Whether the review store answers, and asking it again while it does not.

A server restarted or out of reach makes store calls fail (:class:`~.ports.StoreOffline`). From
then on the window makes no store call of its own (acts wait in the outbox), and a probe asks the
store again, at most one at a time, in a background thread: reaching a server that is out of
reach can take its whole connect timeout (10 s), which the window must not wait for. The answer
comes back through ``post`` (the GUI thread's queue), or at once when there is none (tests).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

from .ports import StoreOffline

Post = Callable[[Callable[[], None]], None]


class Link:
    """The store's reachability: :attr:`down` is the error that said it went away (None: up)."""

    def __init__(self, post: Post | None = None) -> None:
        self.post = post
        self.down: StoreOffline | None = None
        #: When it went down (``time.time()``), to say so.
        self.since: float | None = None
        self._probing = False

    def lost(self, err: StoreOffline) -> bool:
        """The store did not answer; True when it was up until now (news to tell)."""
        news = self.down is None
        self.down = err
        if news:
            self.since = time.time()
        return news

    def up(self) -> None:
        self.down = None
        self.since = None

    def probe(self, ping: Callable[[], Any], answer: Callable[[StoreOffline | None], None]) -> None:
        """Ask the store once, off this thread, unless a probe is under way; ``answer(None)``
        when it answered, ``answer(err)`` when it did not, on the ``post`` thread."""
        if self._probing:
            return
        self._probing = True

        def then(outcome: Any) -> None:
            self._probing = False
            if isinstance(outcome, BaseException) and not isinstance(outcome, StoreOffline):
                outcome = StoreOffline(str(outcome))  # anything else: still not usable
            answer(outcome if isinstance(outcome, StoreOffline) else None)

        in_background(ping, self.post, then)

    def text(self, kept: int) -> str | None:
        """What the window says while the store is away (None while it answers)."""
        if self.down is None:
            return None
        when = time.strftime("%H:%M:%S", time.localtime(self.since or time.time()))
        waiting = (f"; {kept} verdict{'s' if kept != 1 else ''} kept, sent when it is back"
                   if kept else "")
        return f"the review store is out of reach since {when}, reconnecting...{waiting}"


def in_background(work: Callable[[], Any], post: Post | None,
                  then: Callable[[Any], None]) -> None:
    """Run ``work()`` in a thread of its own and hand ``then`` its result, or the exception it
    raised, on the ``post`` thread (at once, on this thread, when there is no ``post``): for
    what may wait for the network, which the window must not."""
    def run() -> None:
        try:
            outcome = work()
        except Exception as err:  # handed over, not swallowed
            outcome = err
        if post is None:
            then(outcome)
        else:
            post(lambda: then(outcome))

    if post is None:
        run()
    else:
        threading.Thread(target=run, name="fapreview-store", daemon=True).start()
