"""The words of the review, which the store, the app and the command line share: what a verdict is,
what it judges (a :class:`Target`), what a target's review comes to (a :class:`TargetStatus`), the
views a face is shown in, and the bounds every entry point holds them to.

They live in the core because the app's model may import nothing else: written once here, the
store hands the app the same objects it keeps (no second "Target" to convert to and from).
"""

from __future__ import annotations

import re
from typing import Literal, NamedTuple, get_args

from .errors import UnknownTargetError
from .numbers import whole_in

Verdict = Literal["approve", "reject", "skip"]
VERDICTS: tuple[Verdict, ...] = get_args(Verdict)

#: A target's review under an approval policy, over every reviewer's latest verdict.
Status = Literal["approved", "rejected", "pending"]
STATUSES: tuple[Status, ...] = get_args(Status)

#: The two views a face is drawn and judged in.
View = Literal["front", "three-quarter"]
VIEWS: tuple[View, ...] = get_args(View)

#: The largest row id the store's engines hold (a signed 64-bit integer).
MAX_ID = 2**63 - 1

#: The most time spent on one verdict that counts as time spent judging (a day): the store refuses
#: more (a clock or typing error), and the app records none for a reviewer away that long.
MAX_SECONDS = 86_400.0


def check_id(value: int, what: str = "candidate") -> int:
    """``value`` as a row id (or sample index) the store can hold: a whole number from 0 to
    :data:`MAX_ID`; a larger one names no row, and the engines would refuse it with a traceback,
    so it is refused here with one line (``what``: "candidate", "request")."""
    if not whole_in(value, 0, MAX_ID):
        raise UnknownTargetError(
            f"there is no {what} {value}: ids are whole numbers from 0 to {MAX_ID} (2^63 - 1)")
    return value


class Target(NamedTuple):
    """What a verdict judges: candidate ``12`` as a whole, or one of its samples. A named tuple,
    so ``(12, 0)`` names the same target and a window can key its list by either.

    ``sample_index`` is the store's index, from 0 (the ``samples.idx`` column). A target has two
    textual forms, because people and files count differently and stored text must keep its
    meaning:

    * ``str(target)`` and :meth:`parse` are people's numbering, samples counted from 1 as the app,
      ``summary.csv`` and the export's file names count them: ``12/1`` is candidate 12's first
      sample. The command line, listings and messages use it.
    * :attr:`key` and :meth:`parse_key` are the machine form, the index itself: ``12/0`` is the
      first sample. It is what the store writes into its own JSON columns (a revision's
      ``edited_sample``, a study trial's ``target``) and what the export writes into
      ``profiles.json``, which were all written so before people's numbering reached the command
      line; rows stored then keep their meaning, and exports keep their bytes.
    """

    candidate_id: int
    sample_index: int | None = None

    @classmethod
    def parse(cls, text: TargetLike) -> Target:
        """``"12"`` or ``12`` (a candidate), ``"12/1"`` (its first sample: text counts samples
        from 1) or ``(12, 0)`` (the same sample: a tuple or a Target holds the index)."""
        if isinstance(text, Target):
            return cls._checked(*text)
        if isinstance(text, tuple) and len(text) == 2:  # (candidate id, sample index or None)
            return cls._checked(int(text[0]), None if text[1] is None else int(text[1]))
        if isinstance(text, int) and not isinstance(text, bool):
            return cls._checked(text)
        candidate_id, number = cls._split(text, "write 12 for candidate 12, 12/1 for its first "
                                                "sample")
        if number == 0:
            raise UnknownTargetError(
                f"{str(text).strip()!r}: samples are counted from 1 ({candidate_id}/1 is "
                f"candidate {candidate_id}'s first sample)")
        if number is not None and number > MAX_ID + 1:
            check_id(candidate_id)
            raise UnknownTargetError(
                f"candidate {candidate_id} has no sample {number}: samples are counted from 1 "
                f"to {MAX_ID + 1} (2^63)")
        return cls._checked(candidate_id, None if number is None else number - 1)

    @classmethod
    def parse_key(cls, text: str) -> Target:
        """The target a stored :attr:`key` names (``"12/0"``: candidate 12's first sample)."""
        candidate_id, index = cls._split(text, "a stored target is 12 or 12/0 (the index)")
        return cls._checked(candidate_id, index)

    @staticmethod
    def _split(text: object, hint: str) -> tuple[int, int | None]:
        match = re.fullmatch(r"\s*c?(\d+)\s*(?:[/:]\s*s?(\d+)\s*)?", str(text))
        if not match:
            raise UnknownTargetError(f"{text!r} is not a candidate or sample id: {hint}")
        return int(match[1]), None if match[2] is None else int(match[2])

    @classmethod
    def _checked(cls, candidate_id: int, sample_index: int | None = None) -> Target:
        check_id(candidate_id)
        if sample_index is not None and not 0 <= sample_index <= MAX_ID:
            raise UnknownTargetError(
                f"candidate {candidate_id} has no sample index {sample_index}: sample indexes are "
                f"whole numbers from 0 to {MAX_ID} (2^63 - 1)")
        return cls(candidate_id, sample_index)

    @property
    def is_sample(self) -> bool:
        return self.sample_index is not None

    @property
    def candidate(self) -> Target:
        """The whole candidate this target belongs to (itself when it is one)."""
        return Target(self.candidate_id)

    @property
    def key(self) -> str:
        """The machine form stored in JSON columns and exported files: ``12`` or ``12/0`` (the
        index), read back by :meth:`parse_key`."""
        return str(self.candidate_id) if self.sample_index is None else f"{self.candidate_id}/{self.sample_index}"

    @property
    def number(self) -> int | None:
        """The sample as people count it, from 1 (None for a candidate)."""
        return None if self.sample_index is None else self.sample_index + 1

    def __str__(self) -> str:
        """People's form: ``12`` or ``12/1`` (its first sample)."""
        return str(self.candidate_id) if self.sample_index is None else f"{self.candidate_id}/{self.number}"


#: What names a target where one is asked for: a Target (or a ``(12, 0)`` tuple: the index), or
#: people's text ``"12/1"``, or a candidate's id (:meth:`Target.parse` reads each).
TargetLike = Target | str | int | tuple[int, int | None]


class TargetStatus(NamedTuple):
    """One reviewer's current verdict on a target (``mine``, None: none yet) and the target's
    status over every reviewer (pending when nobody has judged it; "hidden" where no peeking,
    :mod:`fapreview.core.blinding`, shows that word instead of it)."""

    mine: Verdict | None = None
    status: Status | Literal["hidden"] = "pending"
