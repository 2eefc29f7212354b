"""Who stands where around a study: its lead (who closes it, reads its interim report and imports
its online runs), and the panel members who made or approved one of its items (who do not judge
it blind).

The lead is held by the server where there is one: a role in ``fapreview_lead`` (or the database's
owner); the server's own rights refuse the closing and the import to anyone else. An SQLite file
has no roles (whoever can write it reviews under any name), so there the rule is the code's: the
lead of a study is the reviewer who made it.
"""

from __future__ import annotations

from ..engine.base import Tx
from ..engine.dialect import LEAD_ROLE
from .protocol import StudyError
from .records import OwnItem, Study

_SERVER_LEAD = (
    f"SELECT pg_has_role(current_user, '{LEAD_ROLE}', 'MEMBER')"
    " OR (SELECT rolsuper FROM pg_roles WHERE rolname = current_user)"
    " OR current_user = (SELECT pg_get_userbyid(datdba) FROM pg_database"
    "                    WHERE datname = current_database())"
)


def is_lead(tx: Tx, study: Study, name: str) -> bool:
    """Whether ``name`` (as stored) leads ``study``: on a server, whether the connected role is a
    lead; on a file, whether ``name`` made the study."""
    if tx.dialect.name == "postgresql":
        return bool(tx.execute(_SERVER_LEAD).fetchone()[0])
    return name == study.created_by


def require_lead(tx: Tx, study: Study, name: str, doing: str) -> None:
    """Refuse ``doing`` (a phrase: "close it") to anyone but the study's lead, in one line."""
    if not is_lead(tx, study, name):
        who = "a lead of the panel" if tx.dialect.name == "postgresql" else study.created_by
        raise StudyError(f"only the lead of study {study.id} ({who}) may {doing}; "
                         f"{name} is not")


def own_items(tx: Tx, study: Study, names: set[str] | None = None) -> list[OwnItem]:
    """Who among ``names`` (default: the study's panel) made an item (stored its request, or the
    revision it comes from) or approved it (a current approval of the item or its candidate), in
    the order of the study's trials."""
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
    for trial in study.items:
        target = trial.target
        assert target is not None
        for who in sorted(names & made.get(target.candidate_id, set())):
            out.append(OwnItem(who, str(target), "created"))
        by = approved.get((target.candidate_id, None), set()) | (
            approved.get((target.candidate_id, target.sample_index), set())
            if target.sample_index is not None else set())
        for who in sorted((names & by) - made.get(target.candidate_id, set())):
            out.append(OwnItem(who, str(target), "approved"))
    return out


def own_items_line(study_id: int, found: list[OwnItem]) -> str:
    """One line naming who made or approved which items of the study."""
    parts = [f"{o.name} {o.how} item {o.item}" for o in found]
    return (f"on the panel of study {study_id}, {'; '.join(parts)}: they know what those faces are "
            "meant to show, so their blind answers to them are not blind")
