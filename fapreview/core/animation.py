"""An expression played over time: neutral, a linear onset up to the sample's values, a hold at the
apex, a linear offset back to neutral.

One definition for every consumer, so that what an expert plays in the app, the clip put in a
paper's supplement and the animated `.fap` file a player reads are the same frames, value for value.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from .errors import FapreviewError, brief
from .numbers import real_in, whole_number
from .profile import round_half_away

DEFAULT_FPS = 25
MAX_FPS = 1000
MAX_SECONDS = 60.0
#: The most frames an animation has: three phases of MAX_SECONDS at MAX_FPS.
MAX_FRAMES = 3 * int(MAX_SECONDS) * MAX_FPS


class TimingError(FapreviewError, ValueError):
    """A frame rate or a phase duration no player can use; the message names which."""


def check_fps(fps: object) -> int:
    """The one rule for a frame rate, in the writer, the reader and every animation: a whole
    number of frames per second, 1-1000, since players read it as one."""
    number = whole_number(fps)
    if number is None or not 1 <= number <= MAX_FPS:
        raise TimingError(f"the frame rate (fps) must be a whole number 1-{MAX_FPS} (players read "
                           f"it as one), got {fps if isinstance(fps, str) else brief(fps)}")
    return number


@dataclass(frozen=True)
class Timing:
    """Frame rate (whole frames per second, as players read it) and the three phases in seconds."""

    fps: int = DEFAULT_FPS
    onset: float = 0.5
    apex: float = 1.0
    offset: float = 0.5

    def __post_init__(self) -> None:
        check_fps(self.fps)
        for what, secs in (("onset", self.onset), ("apex", self.apex), ("offset", self.offset)):
            if not real_in(secs, 0, MAX_SECONDS):
                raise TimingError(f"{what} must be 0-{MAX_SECONDS:g} seconds, got {brief(secs)}")

    @property
    def phase_frames(self) -> tuple[int, int, int]:
        """Frames of onset, apex (at least one: the expression is always shown) and offset."""
        n_on, n_apex, n_off = (round_half_away(s * self.fps) for s in (self.onset, self.apex, self.offset))
        return n_on, max(n_apex, 1), n_off

    @property
    def n_frames(self) -> int:
        return sum(self.phase_frames)

    @property
    def apex_frame(self) -> int:
        """The first frame that shows the whole expression."""
        return self.phase_frames[0]

    def envelope(self) -> list[float]:
        """Intensity per frame, 0 (neutral) to 1 (the sample's values) and back."""
        n_on, n_apex, n_off = self.phase_frames
        ramp_up = [i / n_on for i in range(n_on)]
        ramp_down = [1.0 - (i + 1) / n_off for i in range(n_off)]
        return ramp_up + [1.0] * n_apex + ramp_down

    def frames(self, values: Mapping[int, int]) -> list[dict[int, int]]:
        """The FAP values of every frame (integers, rounded half away from zero)."""
        return [{f: round_half_away(v * k) for f, v in values.items()} for k in self.envelope()]

    def seconds(self, frame: int) -> float:
        """When ``frame`` is shown, from the start of the clip."""
        return frame / self.fps
