"""The correction editor's state without Qt: an expert's correction of a candidate (or of a profile
of the archetype library) being built, FAP by FAP, and checked as the core checks it.

What the expert changes (ranges set, FAPs added or dropped, values of the sample on screen) is kept
here; :meth:`Editor.correction` turns it into a :class:`fapreview.core.correction.Correction`,
which refuses what the core refuses (a bound against a unidirectional FAP's direction, lo > hi, a
FAP outside 3-68, no reason, a correction that changes nothing), and its message is what the
editor shows. The widgets only display :meth:`Editor.rows` and forward edits.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

from ...core.correction import Correction, CorrectionError, Revised
from ...core.errors import FapreviewError
from ...core.faps import FAPS, LOW_LEVEL, UNIDIRECTIONAL
from ...core.profile import Profile, Range, centre_value, centre_values
from ...core.review_terms import Target, View
from .edit_history import EditHistory, EditStep, Field
from .ports import RenderKey

Kind = Literal["candidate", "archetype"]
#: Slider reach beyond a FAP's practical range (or the range itself when the table has none).
DEFAULT_REACH = 600


@dataclass(frozen=True)
class EditSource:
    """What is corrected: a stored candidate (``target``: the sample on screen, or the candidate
    itself) or a library profile (``profile_name``); ``faps`` its ranges, ``values`` the sample on
    screen (None: none, so the face shows the range centres and values are not edited)."""

    kind: Kind
    label: str
    faps: Mapping[int, Range]
    values: Mapping[int, int] | None = None
    target: Target | None = None
    profile_name: str | None = None

    @property
    def shown_values(self) -> dict[int, int]:
        """What the generated face shows: the sample, or the centres of the ranges."""
        if self.values is not None:
            return dict(self.values)
        return centre_values(self.faps)


@dataclass(frozen=True)
class EditRow:
    """One FAP as the editor shows it: its corrected range and value, the slider's reach, what
    it was, and why the head cannot show it ("" when it can)."""

    fap: int
    name: str
    lo: int
    hi: int
    value: int
    reach: tuple[int, int]
    before: Range | None
    unidirectional: bool
    not_shown: str = ""

    @property
    def state(self) -> str:
        if self.before is None:
            return "added"
        return "changed" if (self.lo, self.hi) != self.before else ""


def slider_reach(fap: int, *ranges: Range | None) -> tuple[int, int]:
    """How far a FAP's slider goes: its practical range, widened to hold the ranges shown, and
    below zero even for a unidirectional FAP, so that a bound against its direction can be asked
    for and refused with the core's message rather than made impossible to ask."""
    practical = FAPS[fap].practical_range
    lo, hi = practical if practical else (-DEFAULT_REACH, DEFAULT_REACH)
    for r in ranges:
        if r is not None:
            lo, hi = min(lo, r[0]), max(hi, r[1])
    span = max(hi - lo, 100)
    lo = min(lo, -span // 10)
    return int(lo), int(hi)


def _plain(message: str) -> str:
    """The core's message without the name of the profile being checked, which the editor's
    rows show already (the core names no flag: its messages are the app's too)."""
    return re.sub(r"^profile 'the correction', ", "", message)


class Editor:
    """One correction being built over :class:`EditSource`."""

    def __init__(self, source: EditSource, cannot_show: Mapping[int, str] | None = None) -> None:
        self.source = source
        self.cannot_show = dict(cannot_show or {})
        self.ranges: dict[int, Range] = dict(source.faps)
        self.values: dict[int, int] = source.shown_values
        self.edited: set[int] = set()  # FAPs whose value the expert set (or a range moved)
        self.reason = ""
        self.showing: Literal["corrected", "generated"] = "corrected"
        self.side_by_side = False
        self.history = EditHistory()  # the editor's own undo (Ctrl+Z in the Correct tab)

    @property
    def edits_values(self) -> bool:
        """Values are edited only on a sample (a library profile or a bare candidate has none)."""
        return self.source.values is not None

    # -- edits -------------------------------------------------------------------------------

    def _remember(self, what: str, fap: int | None = None, part: str | None = None) -> None:
        """Keep the state before an edit, for :meth:`undo` (``part`` of FAP ``fap``: an edit of
        one field, which the next edits of it join)."""
        where: Field = None if part is None or fap is None else (part, fap)
        name = "" if fap is None else f"FAP {fap} ({FAPS[fap].name})"
        self.history.before(EditStep(what.format(fap=name), where, dict(self.ranges),
                                     dict(self.values), frozenset(self.edited)))

    def undo(self) -> str | None:
        """Take back the newest edit (a run of edits of one field at once): what it was, in
        words (None: nothing is left to undo)."""
        step = self.history.back()
        if step is None:
            return None
        self.ranges, self.values = dict(step.ranges), dict(step.values)
        self.edited = set(step.edited)
        return step.what

    def set_range(self, fap: int, lo: int, hi: int) -> None:
        """Set a FAP's range as asked (checked by :meth:`check`, not here); the sample's value
        follows into a range it fell out of."""
        lo, hi = int(lo), int(hi)
        self._remember("the range of {fap}", fap, "range")
        self.ranges[fap] = (lo, hi)
        if lo > hi:
            return
        if not self.edits_values or (fap not in self.source.faps and fap not in self.edited):
            self.values[fap] = centre_value((lo, hi))  # centres follow the range
            return
        value = self.values.get(fap, centre_value((lo, hi)))
        clamped = min(max(value, lo), hi)
        if clamped != value:
            self.edited.add(fap)
        self.values[fap] = clamped

    def set_value(self, fap: int, value: int) -> None:
        if not self.edits_values:
            raise CorrectionError("no sample is on screen: the face shows the centres of the "
                                  "ranges, so set the range instead")
        if fap not in self.ranges:
            raise CorrectionError(f"FAP {fap} ({FAPS[fap].name}) is not in the profile: add it "
                                  "first")
        self._remember("the value of {fap}", fap, "value")
        self.values[fap] = int(value)
        self.edited.add(fap)

    def add(self, key: int | str) -> int:
        """Add a FAP (a number 3-68 or a name) with a small range about zero, as the core checks
        a FAP; the FAP added."""
        try:
            num = next(iter(Correction("adding a FAP", {key: (0, 0)}).ranges))  # type: ignore[dict-item]
        except FapreviewError as err:
            raise CorrectionError(_plain(str(err))) from None
        if num in self.ranges:
            raise CorrectionError(f"FAP {num} ({FAPS[num].name}) is already in the profile")
        self._remember("adding {fap}", num)
        self.ranges[num] = (0, 0)
        self.values[num] = 0
        self.edited.discard(num)
        return num

    def drop(self, fap: int) -> None:
        if fap in self.ranges:
            self._remember("dropping {fap}", fap)
        self.ranges.pop(fap, None)
        self.values.pop(fap, None)
        self.edited.discard(fap)

    def revert(self) -> None:
        """Back to the source, as it was (an edit too: undone, the edits are back)."""
        self._remember("Revert")
        self.ranges = dict(self.source.faps)
        self.values = self.source.shown_values
        self.edited.clear()

    def set_reason(self, text: str) -> None:
        self.reason = text

    # -- what it gives -----------------------------------------------------------------------

    def correction(self) -> Correction:
        """The correction as the core sees it; raises :class:`CorrectionError` (or the core's
        profile error) with the core's message when it refuses."""
        before = self.source.faps
        ranges = {f: r for f, r in self.ranges.items() if before.get(f) != r}
        drop = frozenset(f for f in before if f not in self.ranges)
        values: dict[int, int] = {}
        if self.edits_values:
            original = self.source.values or {}
            values = {f: self.values[f] for f in sorted(self.edited)
                      if f in self.ranges and self.values.get(f) != original.get(f)}
        return Correction(self.reason, ranges, drop, values)

    def revised(self) -> Revised:
        """The correction applied to the source, as the store will apply it: the corrected
        profile, its changes and the edited sample (the core refuses one that changes nothing)."""
        parent = Profile.create(self.source.label, self.source.faps, None, None,
                                {"source": "the profile being corrected"})
        on_screen = dict(self.source.values) if self.source.values is not None else None
        return self.correction().revise(parent, f"{self.source.label} (corrected)",
                                        {"source": "the editor"}, on_screen)

    def verdict(self) -> tuple[str, str]:
        """(:meth:`check`, :meth:`changes_text`) from one application of the correction: the
        panel shows both at every slider tick."""
        try:
            changes = self.revised().changes
        except FapreviewError as err:
            return _plain(str(err)), ""
        return "", "\n".join(str(c) for c in changes)

    def check(self) -> str:
        """"" when the correction can be stored, else the core's reason in words."""
        return self.verdict()[0]

    def changes_text(self) -> str:
        return self.verdict()[1]

    # -- what is shown -----------------------------------------------------------------------

    def preview_values(self) -> dict[int, int]:
        """What the corrected face shows: each kept FAP's value, clamped into its range while a
        range is not valid yet (lo > hi shows the lower bound)."""
        out = {}
        for fap, (lo, hi) in self.ranges.items():
            value = self.values.get(fap, centre_value((lo, hi)) if lo <= hi else lo)
            out[fap] = min(max(value, lo), max(lo, hi))
        return out

    def corrected_key(self, view: View, size: int) -> RenderKey:
        return RenderKey.of(self.preview_values(), view, size, "plain")

    def generated_key(self, view: View, size: int, still: RenderKey | None = None) -> RenderKey:
        """The face before the correction (``still``: the review's own key of the sample)."""
        return still or RenderKey.of(self.source.shown_values, view, size, "plain")

    def difference_key(self, view: View, size: int) -> RenderKey:
        """Heat map of where the corrected face differs from the generated one: the corrected
        face, coloured by how far its skin is from the generated face's."""
        return RenderKey.of(self.preview_values(), view, size, "difference",
                            base=self.source.shown_values)

    def rows(self) -> list[EditRow]:
        before, shown = self.source.faps, self.preview_values()
        return [EditRow(f, FAPS[f].name, lo, hi, shown[f],
                        slider_reach(f, (lo, hi), before.get(f)), before.get(f),
                        f in UNIDIRECTIONAL, self.cannot_show.get(f, ""))
                for f, (lo, hi) in sorted(self.ranges.items())]

    def dropped(self) -> list[int]:
        return sorted(f for f in self.source.faps if f not in self.ranges)

    def fap_choices(self, query: str = "") -> list[tuple[int, str]]:
        """FAPs 3-68 not in the profile, matching ``query`` by number or name: (FAP, label)."""
        needle = query.strip().lower().lstrip("f")
        out = []
        for num in LOW_LEVEL:
            if num in self.ranges:
                continue
            name = FAPS[num].name
            if needle and needle not in str(num) and needle not in name.lower():
                continue
            mark = " (not shown by this head)" if num in self.cannot_show else ""
            out.append((num, f"{num} {name}{mark}"))
        return out
