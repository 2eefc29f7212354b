"""Who stands where around a study: its lead (who closes it, reads its interim report, exports it
for online raters and imports their runs), and the panel members who made or approved one of its
items (who do not judge it blind).

The lead is the panel's lead as the store knows one (:mod:`fapreview.review.sight`): a reader
with no reviewer's sight, the lead's view. On a server that is a role of ``fapreview_lead`` (or,
for what is only read, the review's owner, who reads everything and records nothing), and the
server's own rights refuse a closing or an import to anyone else (the online raters' step,
``migrations/*_online_raters.sql``); a reviewer's role reads as itself only. An SQLite file has no roles: its reader is the lead when
they read without a reviewer's sight (:meth:`Store.as_lead <fapreview.review.store.Store.as_lead>`,
``--all``, or a store opened on the file without one), and what they record is recorded under the
name they give, as the lead view is.
"""

from __future__ import annotations

from ...core.review_terms import Target
from ..engine.base import Rights, Tx
from .protocol import StudyError
from .records import OwnItem, Study


def lead_refusal(rights: Rights, tx: Tx, doing: str, records: bool) -> str | None:
    """Why ``doing`` (a phrase: "closing study 1") is not this reader's, or None when they are
    the lead: a reader with the lead's view, and for what is recorded (``records``: a closure, an
    import) on a server a lead's role, under whose name it is recorded."""
    if tx.sight is not None:
        return (f"{doing} is the lead's, and {tx.sight.name} reads the review as a reviewer "
                "(--all: the lead's view, recorded; on a server a lead's role only)")
    if not rights.reads_all:
        return (f"{doing} is the lead's, and the role {rights.role} is no lead of the panel "
                f"(fapreview db grant {rights.role} --lead)")
    if records and rights.role is not None and not (rights.lead or rights.superuser):
        return (f"{doing} is recorded under a lead's name, and the role {rights.role} owns the "
                "review but is not a reviewer (it reads everything and records nothing): "
                "connect as a lead's own role")
    return None


def require_lead(rights: Rights, tx: Tx, doing: str, records: bool = True) -> None:
    """Refuse ``doing`` to anyone but the lead (:func:`lead_refusal`), in one line."""
    why = lead_refusal(rights, tx, doing, records)
    if why is not None:
        raise StudyError(why)


def own_items(tx: Tx, study: Study, names: set[str] | None = None) -> list[OwnItem]:
    """Who among ``names`` (default: the study's panel) made an item (stored its request, or the
    revision it comes from) or approved it (a current approval of the item or its candidate), in
    the order of the study's trials. Read whoever asks: a reviewer in their blind phase, who may
    not know what the trials show, learns only about faces they made or approve."""
    names = set(study.panel) if names is None else names
    if not names:
        return []
    made: dict[int, set[str]] = {}
    for cid, who in tx.rows(
            "SELECT c.id, p.name FROM candidates c JOIN requests q ON q.id = c.request_id"
            " JOIN reviewers p ON p.id = q.created_by"
            " UNION SELECT c.id, p.name FROM candidates c JOIN revisions r ON r.id = c.revision_id"
            " JOIN reviewers p ON p.id = r.reviewer_id"):
        made.setdefault(int(cid), set()).add(who)
    approved: dict[tuple[int, int | None], set[str]] = {}
    for cid, idx, who in tx.rows(
            "SELECT v.candidate_id, s.idx, p.name FROM current_verdicts v"
            " JOIN reviewers p ON p.id = v.reviewer_id LEFT JOIN samples s ON s.id = v.sample_id"
            " WHERE v.verdict = 'approve'"):
        approved.setdefault((int(cid), None if idx is None else int(idx)), set()).add(who)
    out = []
    for target in _item_targets(tx, study.id):
        for who in sorted(names & made.get(target.candidate_id, set())):
            out.append(OwnItem(who, str(target), "created"))
        by = approved.get((target.candidate_id, None), set()) | (
            approved.get((target.candidate_id, target.sample_index), set())
            if target.sample_index is not None else set())
        for who in sorted((names & by) - made.get(target.candidate_id, set())):
            out.append(OwnItem(who, str(target), "approved"))
    return out


def _item_targets(tx: Tx, study_id: int) -> list[Target]:
    """The study's items' targets in trial order, from ``study_trials`` itself: what the trials
    show, which a reader's sight hides (``study_trials_seen``) until their blind phase is over. A
    file's reader reads the table; on a server a reviewer's role may not, and reads through
    ``fapreview_own_items()`` the items they made or approve a face of, all that this check
    needs."""
    held = tx.dialect.name == "postgresql" and not tx.execute(
        "SELECT has_table_privilege('study_trials', 'SELECT')").fetchone()[0]
    found = tx.rows("SELECT t.number, t.candidate_id, s.idx FROM "
                    + ("fapreview_own_items(?) t" if held else "study_trials t")
                    + " LEFT JOIN samples s ON s.id = t.sample_id"
                    + ("" if held else " WHERE t.study_id = ? AND t.kind = 'item'"), (study_id,))
    return [Target(int(cid), None if idx is None else int(idx)) for _, cid, idx in sorted(found)]


def own_items_line(study_id: int, found: list[OwnItem]) -> str:
    """One line naming who made or approved which items of the study."""
    parts = [f"{o.name} {o.how} item {o.item}" for o in found]
    return (f"on the panel of study {study_id}, {'; '.join(parts)}: they know what those faces are "
            "meant to show, so their blind answers to them are not blind")
