"""Comments in the review: the one being typed belongs to the reviewer who typed it and to the
sample it was typed on, an undone verdict gives its comment back, and past comments are shown
again.

Without this, a comment typed (C) on sample 1 was stored on whichever sample was judged next, an
undo lost what had been typed, nobody saw a comment once it was stored, and a draft typed by one
reviewer was stored under the next reviewer's name when the window changed hands (Ctrl+Shift+R).
Each reviewer's drafts are kept apart: another reviewer sees none of them, and finds their own
again when they are back. Qt-free: the window puts :meth:`CommentBook.draft` into its comment
field and the field's edits into :meth:`CommentBook.set_draft`; the stored comments come with the
candidate's notes (:meth:`StorePort.candidate_notes`), worded here.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from ...core.review_terms import Target
from .ports import CommentItem


class CommentBook:
    """The drafts of one window: (reviewer, target) -> the text that reviewer typed on it and has
    not stored yet. ``reviewer`` says who is reviewing now: every call reads and writes their
    drafts only."""

    def __init__(self, reviewer: Callable[[], str | None]) -> None:
        self._reviewer = reviewer
        self._drafts: dict[tuple[str | None, Target], str] = {}

    # -- drafts ----------------------------------------------------------------------------------

    def draft(self, target: Target | None) -> str:
        """What the reviewer typed on ``target`` and has not stored yet ("" for none)."""
        return "" if target is None else self._drafts.get((self._reviewer(), target), "")

    def set_draft(self, target: Target | None, text: str) -> None:
        """``text`` typed on ``target`` by the reviewer (an empty text drops the draft)."""
        if target is None:
            return
        if text:
            self._drafts[self._reviewer(), target] = text
        else:
            self._drafts.pop((self._reviewer(), target), None)

    def take(self, target: Target) -> str | None:
        """The reviewer's draft of ``target``, for the verdict they give on it now (the draft is
        gone then)."""
        text = self._drafts.pop((self._reviewer(), target), "").strip()
        return text or None

    def give_back(self, target: Target, comment: str | None) -> None:
        """The reviewer's undone verdict's comment, back into their draft of its target (what
        they type there now, if anything, is kept after it)."""
        if comment:
            key = (self._reviewer(), target)
            typed = self._drafts.get(key, "")
            self._drafts[key] = comment if not typed or typed == comment else f"{comment} {typed}"


def history_text(comments: Sequence[CommentItem]) -> str:
    """The stored comments, one a line, for the header's tooltip ("" when there are none); those
    of undone verdicts say so."""
    if not comments:
        return ""
    return "Comments (oldest first):\n" + "\n".join(f"{c.time[:16]}  {c}" for c in comments)


def latest_line(comments: Sequence[CommentItem]) -> str:
    """The header's line about the comments: the latest of a verdict that still stands (an undone
    verdict's comment is in the tooltip, and back in its reviewer's draft), and how many more the
    tooltip holds."""
    standing = [c for c in comments if not c.undone]
    if not standing:
        return ""
    more = len(comments) - 1
    hint = f" (and {more} more: hover here)" if more else ""
    return f"Latest comment: {standing[-1]}{hint}"
