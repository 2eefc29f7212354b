"""The record of the lead's view (``migrations/0007``): every time a lead turned on the view of
everything (every verdict, status and answer, also of what they have not judged themselves) or
turned it off again, who and when, append-only; on a server only a lead adds such a row, under
their own name. The app asks before it shows the lead view and records it through
:meth:`fapreview.review.store.Store.record_lead_view`; ``--all`` on the command line does.

Who leads: on a server, a role in ``fapreview_lead`` (the server's membership decides). An SQLite
file has no roles, so there the rule is the code's: the lead of a review is the reviewer who stored
its first request, who made the review; a study's lead is this lead too (``study close``,
``export-web``, ``import`` and an open study's report take the lead's view). (A file's reader can read all of it anyway; the rule keeps the app and the command line
from showing everything to a reviewer mid-review.)"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .engine.base import Rights, Tx
from .errors import StoreError, StoreRightsError
from .records import LeadViewRow
from .verdicts import reviewer_id

_ROWS = ("SELECT v.id, p.name, v.shown, v.created, v.uuid FROM lead_views v"
         " JOIN reviewers p ON p.id = v.reviewer_id")


def check_rights(rights: Rights) -> None:
    """Refuse, before anything is written, a connection whose role is not a lead's (a file has
    no roles: anyone who can write it records the lead view under the name they give)."""
    if rights.role is not None and not (rights.lead or rights.superuser):
        raise StoreRightsError(
            f"only a lead of the panel reads everything; the role {rights.role} is not one "
            + ("(it owns the review, so it reads everything as it is, but it is not a reviewer)"
               if rights.owner else f"(fapreview db grant {rights.role} --lead)"))


_FIRST_REQUEST_BY = ("SELECT p.name FROM requests q JOIN reviewers p ON p.id = q.created_by"
                     " ORDER BY q.id LIMIT 1")


def refusal(tx: Tx, rights: Rights, name: str) -> str | None:
    """Why ``name`` (as stored) may not turn the lead view on, in one line (None: they lead this
    review; see the module's docstring)."""
    if rights.role is not None:
        try:
            check_rights(rights)
        except StoreRightsError as err:
            return str(err)
        return None
    first = tx.execute(_FIRST_REQUEST_BY).fetchone()
    if first is None:
        return ("this review holds no request yet, so it has no lead: on a file the lead is the "
                "reviewer who stored its first request")
    if first[0] == name:
        return None
    return (f"only the lead of this review reads everything: on a file the lead is the reviewer "
            f"who stored its first request ({first[0]}), and {name} is not")


def add(tx: Tx, rights: Rights, name: str, shown: bool, uid: str, created: str) -> LeadViewRow:
    """Append ``name``'s turning the lead view on (``shown``) or off; a row sent again with the
    same ``uid`` is stored once. Refused to a reviewer who is not a lead (:func:`refusal`)."""
    why = refusal(tx, rights, name)
    if why is not None:
        raise StoreRightsError(why)
    found = tx.rows(_ROWS + " WHERE v.uuid = ?", (uid,))
    if not found:
        tx.execute("INSERT INTO lead_views (reviewer_id, shown, created, uuid) VALUES (?, ?, ?, ?)"
                   " ON CONFLICT (uuid) DO NOTHING", (reviewer_id(tx, name), int(shown), created, uid))
        found = tx.rows(_ROWS + " WHERE v.uuid = ?", (uid,))
    if not found or (found[0][1], bool(found[0][2])) != (name, shown):
        raise StoreError(f"the id {uid} is already used by another record; make a new UUID for "
                         "every lead view")
    return _row(found[0])


def rows(tx: Tx) -> list[LeadViewRow]:
    return [_row(r) for r in tx.rows(_ROWS + " ORDER BY v.id")]


def _row(r: Sequence[Any]) -> LeadViewRow:
    return LeadViewRow(int(r[0]), str(r[1]), bool(r[2]), str(r[3]), str(r[4]))
