"""Comments in the review: the one being typed belongs to the sample it was typed on, an undone
verdict gives its comment back, and past comments are shown again.

Without this, a comment typed (C) on sample 1 was stored on whichever sample was judged next, an
undo lost what had been typed, and nobody saw a comment once it was stored. Qt-free: the window
puts :meth:`CommentBook.draft` into its comment field and the field's edits into
:meth:`CommentBook.set_draft`; the stored comments come with the candidate's notes
(:meth:`StorePort.candidate_notes`), worded here.
"""

from __future__ import annotations

from collections.abc import Sequence

from ...core.review_terms import Target
from .ports import CommentItem


class CommentBook:
    """The drafts of one window: target -> the text typed on it and not stored yet."""

    def __init__(self) -> None:
        self._drafts: dict[Target, str] = {}

    # -- drafts ----------------------------------------------------------------------------------

    def draft(self, target: Target | None) -> str:
        """What was typed on ``target`` and not stored yet ("" for none)."""
        return "" if target is None else self._drafts.get(target, "")

    def set_draft(self, target: Target | None, text: str) -> None:
        """``text`` typed on ``target`` (an empty text drops the draft)."""
        if target is None:
            return
        if text:
            self._drafts[target] = text
        else:
            self._drafts.pop(target, None)

    def take(self, target: Target) -> str | None:
        """The draft of ``target``, for the verdict given on it now (the draft is gone then)."""
        text = self._drafts.pop(target, "").strip()
        return text or None

    def give_back(self, target: Target, comment: str | None) -> None:
        """An undone verdict's comment, back into its target's draft (what is typed there now,
        if anything, is kept after it)."""
        if comment:
            typed = self._drafts.get(target, "")
            self._drafts[target] = comment if not typed or typed == comment \
                else f"{comment} {typed}"

    # -- stored comments -------------------------------------------------------------------------


def history_text(comments: Sequence[CommentItem]) -> str:
    """The stored comments, one a line, for the header's tooltip ("" when there are none)."""
    if not comments:
        return ""
    return "Comments (oldest first):\n" + "\n".join(f"{c.time[:16]}  {c}" for c in comments)


def latest_line(comments: Sequence[CommentItem]) -> str:
    """The header's line about the comments: the latest, and how many more the tooltip holds."""
    if not comments:
        return ""
    more = f" (and {len(comments) - 1} more: hover here)" if len(comments) > 1 else ""
    return f"Latest comment: {comments[-1]}{more}"
