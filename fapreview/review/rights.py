"""Who may do what in a review on a PostgreSQL server (``fapreview db init-server`` and ``db
grant``). Each reviewer connects as their own role, and the server, not the client, holds them to
it:

* ``fapreview_reviewer`` (a group role): inserts verdicts, undos, revisions, corrected profiles
  and study answers only under their own name (row-level security: the row's reviewer is the
  ``reviewers`` row named as the login role), registers only themselves, keeps their own render
  cache; updates and deletes no verdict of anybody's (no such right, and triggers refuse it even to
  the owner); reads blind (others' verdicts, comments and tallies only on what they have judged;
  a study's intended words once they have answered it blind, the others' answers once they have
  finished it: ``migrations/0007`` and ``docs/server.md``).
* ``fapreview_lead``: reads everything and adds requests with their candidates and samples, and
  studies, under their own name; writes the shared render cache. ``grant NAME --lead`` makes a role
  both, so that a lead may judge too.
* The database's owner (who runs ``init-server``) owns the schema: it reads everything, copies
  whole reviews in (``db copy``) and grants; row-level security is forced on it, so it records no
  verdict or answer, and ``grant`` refuses to make it a reviewer.

The group roles belong to the whole server, so ``init-server`` closes each database to
``PUBLIC`` and ``grant`` opens it (``CONNECT``) to each role it adds: a reviewer of one panel cannot
connect to another panel's database on the same server. Passwords are the server's business: set
one with ``psql`` (``\\password NAME``) and keep it in ``~/.pgpass``; fapreview never handles one.

An SQLite file has no rights (whoever can write it reviews under any name): these functions say
so with a :class:`StoreRightsError`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from ..core.words import fold
from .db import utc_now
from .engine.base import Tx
from .engine.dialect import LEAD_ROLE, REVIEWER_ROLE
from .engine.location import ServerUrl, parse
from .errors import StoreRightsError
from .verdicts import check_name

#: libpq's longest role name (NAMEDATALEN - 1 bytes); longer ones would be cut short silently.
MAX_ROLE_BYTES = 63


@dataclass(frozen=True)
class InitReport:
    location: str
    version_before: int | None
    version: int
    roles_created: tuple[str, ...]


@dataclass(frozen=True)
class GrantReport:
    location: str
    name: str
    created: bool
    lead: bool


def _server(target: str | os.PathLike[str], command: str) -> ServerUrl:
    where = parse(target)
    if isinstance(where, Path):
        raise StoreRightsError(
            f"{where} is an SQLite file, where rights are not a thing (one file: whoever can write "
            f"it reviews under any name); `fapreview db {command}` needs the postgresql:// URL of a "
            "server")
    return where


def init_server(target: str | os.PathLike[str]) -> InitReport:
    """Make ``target`` (an empty database, or one fapreview made) a current review store: the
    panel's group roles, the schema with its triggers and row-level security, the database closed
    to ``PUBLIC``. Idempotent: run again, it changes nothing (or migrates an older schema)."""
    from .engine.postgresql import Database
    db = Database(_server(target, "init-server"))
    try:
        db.read(_require_owner)
        before = db.inspect()
        created = db.write(_ensure_roles, doing="creating the panel's roles on")
        db.read(_check_can_grant, doing="reading who may grant the panel's roles on")
        version = db.migrate()
        db.write(_close_to_public, doing="closing to PUBLIC")
    finally:
        db.close()
    return InitReport(db.location, before, version, created)


def _require_owner(tx: Tx) -> None:
    """Refuse, before anything is done, a role that neither owns the database nor is a
    superuser: it could not close the database to ``PUBLIC`` (the server only warns), migrate
    the schema or make the panel's roles, and must not be told it did."""
    who, owner, superuser = tx.execute(
        "SELECT current_user, pg_get_userbyid(d.datdba), r.rolsuper FROM pg_database d"
        " JOIN pg_roles r ON r.rolname = current_user WHERE d.datname = current_database()"
    ).fetchone()
    if who != owner and not superuser:
        raise StoreRightsError(
            f"the role {who} does not own the database {_database(tx)} (its owner is {owner}): "
            f"`fapreview db init-server` is for the owner, or a superuser; nothing was changed "
            f"(connect as {owner})")


def _ensure_roles(tx: Tx) -> tuple[str, ...]:
    created = []
    for role in (REVIEWER_ROLE, LEAD_ROLE):
        if tx.execute("SELECT 1 FROM pg_roles WHERE rolname = ?", (role,)).fetchone() is None:
            tx.execute(f"CREATE ROLE {role} NOLOGIN")
            created.append(role)
    return tuple(created)


def _check_can_grant(tx: Tx) -> None:
    """Refuse, in words and with the remedy, a role that could not grant the panel's groups.
    Up to PostgreSQL 15 CREATEROLE is enough; from 16 only a role holding a group with ADMIN may
    grant it. The role that made the groups holds them so, but the groups are the whole server's:
    when another role made them (a superuser, or the owner of another review on this server), the
    server refuses every grant with a message that names no remedy."""
    from .engine.postgresql import server_version
    if server_version(tx) < 160000:
        return
    me, superuser = tx.execute("SELECT current_user, rolsuper FROM pg_roles"
                               " WHERE rolname = current_user").fetchone()
    if superuser:
        return
    lacking = [group for group in (REVIEWER_ROLE, LEAD_ROLE) if not tx.execute(
        "SELECT pg_has_role(?, 'MEMBER WITH ADMIN OPTION')", (group,)).fetchone()[0]]
    if lacking:
        groups = ", ".join(lacking)
        raise StoreRightsError(
            f"the role {me} may not grant {groups} on this server: from PostgreSQL 16 only a role "
            f"holding a group with ADMIN may grant it, and {groups} was made by another role (a "
            "superuser, or the owner of another review on this server); as a superuser, run "
            f"GRANT {groups} TO \"{me}\" WITH ADMIN OPTION, INHERIT FALSE, SET FALSE")


def _close_to_public(tx: Tx) -> None:
    from psycopg import sql
    tx.raw.execute(sql.SQL("REVOKE CONNECT, TEMPORARY ON DATABASE {} FROM PUBLIC").format(
        sql.Identifier(_database(tx))))


def _database(tx: Tx) -> str:
    return str(tx.execute("SELECT current_database()").fetchone()[0])


def grant(target: str | os.PathLike[str], name: str, lead: bool = False) -> GrantReport:
    """Add the reviewer ``name`` to the panel at ``target``: a login role of that name (made if
    missing, without a password), a member of ``fapreview_reviewer`` (and of ``fapreview_lead``
    with ``lead``), allowed to connect, and registered as a reviewer. Idempotent."""
    from .engine.postgresql import Database
    url = _server(target, "grant")
    clean = check_name(name)
    if len(clean.encode("utf-8")) > MAX_ROLE_BYTES:
        raise StoreRightsError(f"reviewer name {clean!r} is longer than the server's {MAX_ROLE_BYTES} "
                               "bytes for a role name; choose a shorter one")
    db = Database.open(url)
    try:
        created = db.write(lambda tx: _grant(tx, clean, lead), doing=f"granting {clean} on")
    finally:
        db.close()
    return GrantReport(db.location, clean, created, lead)


def _other_spelling(tx: Tx, name: str) -> str | None:
    """A role or reviewer of the server that is ``name`` spelled another way (letter case,
    Unicode form), or None: names are compared as words are (:func:`fold`), so granting "Alice"
    beside "alice" would give one person two names, and two votes."""
    known = {n for (n,) in tx.rows("SELECT rolname FROM pg_roles")} | {
        n for (n,) in tx.rows("SELECT name FROM reviewers")}
    return next((n for n in sorted(known) if n != name and fold(n) == fold(name)), None)


def _grant(tx: Tx, name: str, lead: bool) -> bool:
    from psycopg import sql
    _refuse_unheld(tx, name)
    other = _other_spelling(tx, name)
    if other is not None:
        raise StoreRightsError(
            f"the server has {other!r} already, which is {name!r} spelled another way (names are "
            f"compared without case and in one Unicode form, so the two would be one person with "
            f"two votes); grant {other!r} itself, or choose another name")
    role = sql.Identifier(name)
    found = tx.execute("SELECT rolsuper OR rolbypassrls, rolcanlogin FROM pg_roles WHERE rolname = ?",
                       (name,)).fetchone()
    if found is None:
        tx.raw.execute(sql.SQL("CREATE ROLE {} LOGIN").format(role))
    elif not found[1]:
        tx.raw.execute(sql.SQL("ALTER ROLE {} LOGIN").format(role))
    _check_can_grant(tx)
    for group in (REVIEWER_ROLE, LEAD_ROLE) if lead else (REVIEWER_ROLE,):
        tx.raw.execute(sql.SQL("GRANT {} TO {}").format(sql.Identifier(group), role))
    tx.raw.execute(sql.SQL("GRANT CONNECT ON DATABASE {} TO {}").format(
        sql.Identifier(_database(tx)), role))
    tx.execute("INSERT INTO reviewers (name, created) VALUES (?, ?) ON CONFLICT (name) DO NOTHING",
               (name, utc_now()))
    return found is None


def _refuse_unheld(tx: Tx, name: str) -> None:
    """Refuse a role the server would not hold to its own verdicts: a superuser or one that
    bypasses row-level security, the review's owner (who owns the rules and records nothing), a
    group role (the panel's own, or any role with members, who could SET ROLE to it and vote under
    its name too) and the server's reserved pg_ roles."""
    from .engine.postgresql import acting
    if fold(name) in (REVIEWER_ROLE, LEAD_ROLE) or fold(name).startswith("pg_"):  # any case
        raise StoreRightsError(f"{name} is a group role of the server, not a person: grant each "
                               "reviewer a role of their own")
    found = tx.execute(
        "SELECT r.rolsuper OR r.rolbypassrls, c.relowner = r.oid,"
        f" EXISTS (SELECT 1 FROM pg_auth_members m WHERE m.roleid = r.oid{acting(tx, 'm')})"
        " FROM pg_roles r, pg_class c WHERE r.rolname = ? AND c.oid = to_regclass('migrations')",
        (name,)).fetchone()
    if found is None:
        return
    if found[0]:
        raise StoreRightsError(f"{name} is a superuser or bypasses row-level security, so the server "
                               "would not hold it to its own verdicts; grant another role")
    if found[1]:
        raise StoreRightsError(f"{name} owns the review's tables, and the owner is not a reviewer "
                               "(it reads everything and records nothing); grant the lead a role "
                               f"of their own: fapreview db grant NAME --lead")
    if found[2]:
        raise StoreRightsError(f"{name} is a group role (other roles are its members, who could "
                               "act under its name): grant each reviewer a role of their own")
