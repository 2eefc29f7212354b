"""The study mode without Qt: one reviewer taking one recognition study, trial by trial, as a
perception experiment runs (PsychoPy, jsPsych): the face alone, the keys, the answer committed
before the next face appears, the time taken from the face's appearance to the last key.

Blind phase, per trial: a number key picks the label (1-9, 0 for the tenth choice), then 1-5 the
intensity, then 1-5 the confidence, and the answer is stored. Informed phase: the intended word is
shown and 1-7 rates the similarity. Backspace undoes the last key of the trial on screen or, at its
first key, brings back the blind trial answered last to correct it (until the informed phase
begins: the words have not been shown yet). Everything is stored as it is given, so closing the
window, or killing the app, resumes where the reviewer was.
"""

from __future__ import annotations

import time
import uuid as uuids
from collections.abc import Callable

from ...core.review_terms import View
from .player import Player
from .ports import RenderKey
from .study_ports import StudyPort, StudyState, TrialView

#: The steps of a trial in each phase, and each rating's scale: (lowest, highest, question, the
#: lowest's word, the highest's word).
STEPS = {"blind": ("label", "intensity", "confidence"), "informed": ("similarity",)}
SCALES = {
    "intensity": (1, 5, "How intense is it?", "barely", "extreme"),
    "confidence": (1, 5, "How sure are you of the emotion?", "guessing", "certain"),
    "similarity": (1, 7, "How similar is this face to {word}?", "not at all", "the same"),
}
#: The study mode's face: large, front view, the review's render size.
SIZE = 512
VIEW: View = "front"


class StudySession:
    """The trial on screen, the keys given so far for it, and where the reviewer stands.

    Listeners get a set of what changed: ``trial`` (a new face), ``step`` (a key taken back or
    given), ``done``."""

    def __init__(self, port: StudyPort, study_id: int, reviewer: str, *,
                 clock: Callable[[], float] = time.monotonic,
                 new_uuid: Callable[[], str] = lambda: str(uuids.uuid4())) -> None:
        self.port = port
        self.study_id = study_id
        self.reviewer = reviewer
        self.clock = clock
        self.new_uuid = new_uuid
        self.state: StudyState = port.start(study_id, reviewer)
        self.player = Player(self.state.info.timing)
        self._listeners: list[Callable[[set[str]], None]] = []
        self._show(self.state.next, correcting=False)

    # -- listeners ---------------------------------------------------------------------------

    def subscribe(self, fn: Callable[[set[str]], None]) -> None:
        self._listeners.append(fn)

    def _changed(self, *what: str) -> None:
        for fn in list(self._listeners):
            fn(set(what))

    # -- what is on screen -------------------------------------------------------------------

    def _show(self, trial: TrialView | None, correcting: bool) -> None:
        self.trial = trial
        self.correcting = correcting
        self.picked: dict[str, int | str] = {}
        self.shown_since = self.clock()
        self.uuid = self.new_uuid()  # the same answer sent again after a failure stores once
        if trial is not None and self.clip:
            self.player.load(trial.values, VIEW, SIZE)
            self.player.play(self.clock())

    @property
    def done(self) -> bool:
        return self.trial is None

    @property
    def clip(self) -> bool:
        return self.state.info.mode == "clip"

    @property
    def steps(self) -> tuple[str, ...]:
        return () if self.trial is None else STEPS[self.trial.phase]

    @property
    def step(self) -> str | None:
        """The answer the next key gives (None when done)."""
        left = [s for s in self.steps if s not in self.picked]
        return left[0] if left else None

    def options(self) -> list[tuple[str, str]]:
        """(key, text) of what the next key may pick."""
        step = self.step
        if step is None:
            return []
        if step == "label":
            return [(str((i + 1) % 10), c) for i, c in enumerate(self.state.info.choices)]
        lo, hi, *_ = SCALES[step]
        return [(str(n), str(n)) for n in range(lo, hi + 1)]

    def prompt(self) -> str:
        """The question on screen; the intended word appears in the informed phase only."""
        if self.trial is None:
            total = self.state.blind_total + self.state.informed_total
            return f"Thank you: all {total} answers are stored. You may close this window."
        step = self.step or "label"
        if step == "label":
            return "Which emotion does this face show?"
        lo, hi, question, low_word, high_word = SCALES[step]
        text = question.format(word=f"“{self.trial.intended}”")
        return f"{text}  {lo} = {low_word} … {hi} = {high_word}"

    def progress(self) -> tuple[int, int, str]:
        """(answered, total, words) over both phases."""
        s = self.state
        done, total = s.blind_done + s.informed_done, s.blind_total + s.informed_total
        phase = "done" if self.trial is None else (
            f"blind phase: face {min(s.blind_done + 1, s.blind_total)} of {s.blind_total}"
            if self.trial.phase == "blind" else
            f"informed phase: face {min(s.informed_done + 1, s.informed_total)} of {s.informed_total}")
        if self.correcting:
            phase += " (correcting your last answer)"
        return done, total, f"{self.state.info.name}: {phase}"

    def picked_text(self) -> str:
        return "  ·  ".join(f"{k}: {v}" for k, v in self.picked.items())

    def render_keys(self) -> list[RenderKey]:
        """What to render for the face on screen: the still, or the clip's frames."""
        if self.trial is None:
            return []
        if self.clip:
            return self.player.render_keys()
        return [self.still_key()]

    def still_key(self) -> RenderKey:
        assert self.trial is not None
        values = {f: v for f, v in self.trial.values.items() if v}
        return RenderKey.of(values, VIEW, SIZE, "plain") if values else RenderKey.neutral(VIEW, SIZE)

    def face_key(self) -> RenderKey | None:
        """The picture to show now (the clip's frame that is due and rendered)."""
        if self.trial is None:
            return None
        return self.player.shown_key() if self.clip else self.still_key()

    # -- keys --------------------------------------------------------------------------------

    def press(self, key: str) -> bool:
        """A number key: picks the step's answer; the last one stores the answer and shows the
        next face. False when the key means nothing here."""
        step = self.step
        if step is None or len(key) != 1 or not key.isdigit():
            return False
        choice = dict(self.options()).get(key)
        if choice is None:
            return False
        self.picked[step] = choice if step == "label" else int(choice)
        if self.step is not None:
            self._changed("step")
            return True
        self._commit()
        return True

    def _commit(self) -> None:
        """Store the answer of the trial on screen; only then the next face. A failure (a lost
        server, say) leaves the keys given, so the last key again sends the same answer."""
        assert self.trial is not None
        seconds = max(0.0, self.clock() - self.shown_since)
        last = self.steps[-1]
        try:
            self.state = self.port.answer(
                self.study_id, self.trial.number, self.reviewer, seconds=round(seconds, 3),
                correct=self.correcting, uuid=self.uuid,
                **{k: v for k, v in self.picked.items()})  # type: ignore[arg-type]
        except BaseException:
            self.picked.pop(last, None)
            self._changed("step")
            raise
        self._show(self.state.next, correcting=False)
        self._changed("trial", *(("done",) if self.done else ()))

    def back(self) -> bool:
        """Backspace: take back the trial's last key, or bring back the blind trial answered last
        to correct it. False when there is nothing to take back."""
        if self.picked:
            self.picked.popitem()
            self._changed("step")
            return True
        if self.correcting:
            self.cancel_correction()
            return True
        last = self.state.last_blind
        if last is None:
            return False
        self._show(last, correcting=True)
        self._changed("trial")
        return True

    def cancel_correction(self) -> None:
        """Leave a correction unmade: back to the face that was next."""
        if self.correcting:
            self._show(self.state.next, correcting=False)
            self._changed("trial", *(("done",) if self.done else ()))
