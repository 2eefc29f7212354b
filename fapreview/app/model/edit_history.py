"""The correction editor's own undo: each edit (a range, a value, a FAP added or dropped, Revert)
can be taken back, newest first, by Ctrl+Z in the Correct tab, which never reaches a verdict.

A step keeps the editor's state from before its edit. Edits of one field in a row (a slider
dragged through a hundred values, a bound typed digit by digit) are one step, as a text editor
keeps the letters of one word; an undo ends that run, so the next edit is a step of its own.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from ...core.profile import Range

#: A field of the editor: ("range", FAP), ("value", FAP); None for an edit that is a step alone.
Field = tuple[str, int] | None


@dataclass(frozen=True)
class EditStep:
    """The editor's state before one edit (``ranges``, ``values``, the FAPs whose values were
    set), and the edit in words ("the range of FAP 3 (open_jaw)")."""

    what: str
    field: Field
    ranges: Mapping[int, Range]
    values: Mapping[int, int]
    edited: frozenset[int]


@dataclass
class EditHistory:
    """The steps of one correction, oldest first."""

    steps: list[EditStep] = field(default_factory=list)
    #: The last step may take in the next edit of its field (not after an undo).
    open_run: bool = False

    def before(self, step: EditStep) -> None:
        """An edit is about to change the editor: keep ``step`` (its state now), unless it goes
        on the run of edits of the same field the last step began."""
        last = self.steps[-1] if self.steps else None
        if self.open_run and last is not None and step.field is not None \
                and last.field == step.field:
            return
        self.steps.append(step)
        self.open_run = True

    def back(self) -> EditStep | None:
        """The newest step, taken off (None: nothing is left to undo)."""
        self.open_run = False
        return self.steps.pop() if self.steps else None
