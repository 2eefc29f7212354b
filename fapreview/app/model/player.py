"""The review's player without Qt: a sample played as the onset-apex-offset expression that the
animated `.fap` export writes, frame by frame, at the file's frame rate.

The frames are :meth:`fapreview.core.animation.Timing.frames` of the sample's values (one code path
with the export and with ``face.clip``), each as a render key: frames with the same values share a
key, so the render queue (whose cache keys on values) renders the repeated apex once, the neutral
first frame is the review's neutral key and the apex frame is the still render of the sample.

Playback is driven by a clock the caller passes in (the widget's timer in the app, numbers in the
tests): the frame shown is the one due at that moment, so a late timer skips a frame rather than
stretching the clip. Until every frame is rendered the player shows the nearest frame it has and
says how many are ready.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from ...core.animation import Timing
from ...core.review_terms import View
from .ports import RenderKey


def frame_keys(values: Mapping[int, int], timing: Timing, view: View, size: int,
               still: RenderKey | None = None) -> list[RenderKey]:
    """One render key per frame; the apex frames are ``still`` (the review's own key of the
    sample, so its render and its cached PNG are reused) and the neutral frames the neutral key."""
    sample = dict(values)
    keys = []
    for frame in timing.frames(sample):
        if still is not None and frame == sample:
            keys.append(still)
            continue
        shown = {f: v for f, v in frame.items() if v != 0}
        keys.append(RenderKey.of(shown, view, size, "plain") if shown
                    else RenderKey.neutral(view, size))
    return keys


@dataclass(frozen=True)
class PlayerView:
    """What the player bar shows: frame, time, how many frames are ready."""

    position: int
    n_frames: int
    playing: bool
    loop: bool
    ready: int
    text: str


class Player:
    """Frames, which are rendered, where playback is, and whether it plays or loops."""

    def __init__(self, timing: Timing | None = None) -> None:
        self.timing = timing or Timing()
        self.frames: list[RenderKey] = []
        self.position = 0
        self.playing = False
        self.loop = True
        self.active = False  # asked to play this sample: its frames are wanted from the queue
        self._ready: set[RenderKey] = set()
        self._start: float | None = None  # clock time of frame 0 while playing
        self._source: tuple[tuple[tuple[int, int], ...], View, int, RenderKey | None] | None = None

    # -- what is played ----------------------------------------------------------------------

    def load(self, values: Mapping[int, int], view: View, size: int,
             still: RenderKey | None = None) -> None:
        """Play these values from now on (a new sample, view or timing): back to frame 0,
        stopped, inactive until asked to play. The same source again changes nothing."""
        source = (tuple(sorted(values.items())), view, size, still)
        if source == self._source:
            return
        self._source = source
        self.frames = frame_keys(values, self.timing, view, size, still)
        self.position = 0
        self.playing = False
        self.active = False
        self._start = None

    def set_timing(self, timing: Timing) -> None:
        """New frame rate or durations (the app's options): the frames are rebuilt."""
        if timing == self.timing:
            return
        self.timing = timing
        source, self._source = self._source, None
        if source is not None:
            values, view, size, still = source
            self.load(dict(values), view, size, still)

    @property
    def n_frames(self) -> int:
        return len(self.frames)

    def render_keys(self) -> list[RenderKey]:
        """The distinct frames to render, most urgent first: the frame on screen, the apex, then
        the rest in playing order."""
        if not self.frames:
            return []
        order = [self.frames[self.position], self.frames[self.timing.apex_frame], *self.frames]
        return [k for k in dict.fromkeys(order) if k not in self._ready]

    # -- rendered frames ---------------------------------------------------------------------

    def mark_ready(self, key: RenderKey) -> bool:
        """A frame's render is in the cache; True when it is one of this clip's frames."""
        if key in self.frames:
            self._ready.add(key)
            return True
        return False

    def forget_ready(self) -> None:
        """The cache was emptied (another database, say): every frame is rendered again."""
        self._ready.clear()

    @property
    def ready(self) -> int:
        """Frames (not distinct renders) that can be shown."""
        return sum(1 for k in self.frames if k in self._ready)

    @property
    def all_ready(self) -> bool:
        return bool(self.frames) and self.ready == len(self.frames)

    def shown_key(self) -> RenderKey | None:
        """The frame to show now: the frame at the position when it is rendered, else the nearest
        rendered one before it, else after it; None when none is rendered yet."""
        if not self.frames:
            return None
        i = self.position
        for j in [*range(i, -1, -1), *range(i + 1, len(self.frames))]:
            if self.frames[j] in self._ready:
                return self.frames[j]
        return None

    # -- playing -----------------------------------------------------------------------------

    def play(self, now: float) -> None:
        """Start (or go on) from the position; at the last frame without loop, from frame 0."""
        if not self.frames:
            return
        if self.position >= len(self.frames) - 1 and not self.loop:
            self.position = 0
        self.active = True
        self.playing = True
        self._start = now - self.position / self.timing.fps

    def pause(self) -> None:
        self.playing = False
        self._start = None

    def toggle(self, now: float) -> None:
        if self.playing:
            self.pause()
        else:
            self.play(now)

    def set_loop(self, on: bool) -> None:
        self.loop = bool(on)

    def seek(self, frame: int, now: float | None = None) -> None:
        """Go to ``frame`` (clamped); playing goes on from there."""
        if not self.frames:
            return
        self.position = min(max(int(frame), 0), len(self.frames) - 1)
        self.active = True
        if self.playing and now is not None:
            self._start = now - self.position / self.timing.fps

    def due(self, now: float) -> int:
        """The frame due at ``now`` while playing (without moving); the position otherwise."""
        if not self.playing or self._start is None:
            return self.position
        return math.floor((now - self._start) * self.timing.fps + 1e-9)

    def tick(self, now: float) -> int:
        """Move to the frame due at ``now``: past the end, loop back or stop on the last frame.
        The position after the move."""
        if not self.playing or self._start is None or not self.frames:
            return self.position
        n = len(self.frames)
        due = self.due(now)
        if due >= n:
            if self.loop:
                laps = due // n
                self._start += laps * n / self.timing.fps
                due -= laps * n
            else:
                due = n - 1
                self.pause()
        self.position = due
        return due

    def next_due(self) -> float | None:
        """Clock time at which the frame after the one at the position is due (None when not
        playing): from the position, not from a later clock reading, so that a tick that came a
        little early never makes the next one skip a frame."""
        if not self.playing or self._start is None:
            return None
        return self._start + (self.position + 1) / self.timing.fps

    # -- what the bar says -------------------------------------------------------------------

    def view(self) -> PlayerView:
        n = len(self.frames)
        t = self.timing
        if not n:
            return PlayerView(0, 0, False, self.loop, 0, "nothing to play")
        total = n / t.fps
        text = (f"frame {self.position + 1}/{n} · {t.seconds(self.position):.2f} s of "
                f"{total:.2f} s · {t.fps} fps")
        ready = self.ready
        if ready < n:
            text += f" · {ready}/{n} frames ready"
        return PlayerView(self.position, n, self.playing, self.loop, ready, text)
