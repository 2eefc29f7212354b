"""A progress bar on the terminal for work that takes a while (the renders of a long clip): how
far it has got and how long it should still take, redrawn in place on stderr. Where stderr is
not a terminal (a script's log), nothing is drawn: a log of carriage returns helps nobody."""

from __future__ import annotations

import sys
import time
from typing import TextIO

#: Characters of the bar itself.
WIDTH = 30
#: The least time between two redraws, in seconds (thousands of small renders would flicker).
EVERY = 0.2


class Bar:
    """``bar(done, total)`` redraws ``what`` at ``done`` of ``total``; :meth:`close` ends the
    line. Draws only on a terminal (or with ``force``)."""

    def __init__(self, what: str, stream: TextIO | None = None, force: bool = False) -> None:
        self.what = what
        self.stream = stream or sys.stderr
        self.shown = force or self.stream.isatty()
        self.started = time.monotonic()
        self._drawn = 0.0
        self._open = False

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if not self.shown or (now - self._drawn < EVERY and done < total):
            return
        self._drawn = now
        filled = WIDTH * done // max(total, 1)
        elapsed = now - self.started
        left = elapsed / done * (total - done) if done else 0.0
        eta = f", about {_duration(left)} left" if done < total and done else ""
        self.stream.write(f"\r{self.what} [{'#' * filled}{'.' * (WIDTH - filled)}] "
                          f"{done}/{total}{eta}\033[K")
        self.stream.flush()
        self._open = True

    def close(self) -> None:
        if self._open:
            self.stream.write("\n")
            self.stream.flush()
            self._open = False


def _duration(seconds: float) -> str:
    if seconds >= 3600:
        return f"{seconds / 3600:.1f} h"
    if seconds >= 60:
        return f"{seconds / 60:.0f} min"
    return f"{seconds:.0f} s"
