"""Where the review is: every judgeable target in the list's order, the one on screen, and since
when (the time a reviewer spends on a face is recorded with their verdict)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

from ...core.review_terms import MAX_SECONDS, Target


@dataclass
class Cursor:
    """The targets in order (each sample of each candidate, or a candidate without samples) and
    the position of the one on screen (None: nothing to show)."""

    clock: Callable[[], float] = time.monotonic
    targets: list[Target] = field(default_factory=list)
    position: int | None = None
    #: When the face on screen came on screen (``clock``'s time).
    shown_since: float = 0.0

    def __post_init__(self) -> None:
        self.shown_since = self.clock()

    @property
    def current(self) -> Target | None:
        if self.position is None or not self.targets:
            return None
        return self.targets[self.position]

    def move_to(self, index: int | None) -> bool:
        """Show the target at ``index``; whether it is another face than before (its time on
        screen then starts again)."""
        if index == self.position:
            return False
        self.position = index
        self.shown_since = self.clock()
        return True

    def restart(self) -> None:
        """The face on screen counts as shown from now (a new reviewer, a reload)."""
        self.shown_since = self.clock()

    def seconds_shown(self) -> float:
        return max(0.0, self.clock() - self.shown_since)

    def judging_seconds(self) -> float | None:
        """The time the face on screen was judged in, as a verdict records it: None after a clock
        jump, or a reviewer away for a day (not time spent judging)."""
        seconds = self.seconds_shown()
        return seconds if math.isfinite(seconds) and seconds <= MAX_SECONDS else None

    def step(self, delta: int) -> Target | None:
        """The target ``delta`` places away, stopping at the ends (None: no targets)."""
        if not self.targets:
            return None
        start = 0 if self.position is None else self.position
        return self.targets[min(max(start + delta, 0), len(self.targets) - 1)]

    def around(self, behind: int, ahead: int) -> list[Target]:
        """The targets from ``behind`` places back to ``ahead`` places on (the current one
        included; none when there is no current one)."""
        if self.position is None or not self.targets:
            return []
        return self.targets[max(0, self.position - behind):self.position + 1 + ahead]

    def next_one(self) -> Target | None:
        """The target after the current one (None at the end, or with nothing on screen)."""
        if self.position is None or self.position + 1 >= len(self.targets):
            return None
        return self.targets[self.position + 1]
