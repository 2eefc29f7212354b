"""Who may do what in a review on a PostgreSQL server (``fapreview db init-server`` and ``db
grant``). Each reviewer connects as their own role, and the server, not the client, holds them to
it:

* ``fapreview_reviewer`` (a group role): reads everything; inserts verdicts only under their own
  name (row-level security: the verdict's reviewer is the ``reviewers`` row named as the role),
  registers only themselves, writes the render cache; updates and deletes no verdict of anybody's
  (no such right, and triggers refuse it even to the owner).
* ``fapreview_lead``: reads everything and adds requests with their candidates and samples.
  ``grant NAME --lead`` makes a role both, so that a lead may judge too.
* The database's owner (who runs ``init-server``) owns the schema and bypasses row-level security:
  it copies whole reviews in (``db copy``) and may record under any name, as a script on a file does.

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
        before = db.inspect()
        created = db.write(_ensure_roles, doing="creating the panel's roles on")
        version = db.migrate()
        db.write(_close_to_public, doing="closing to PUBLIC")
    finally:
        db.close()
    return InitReport(db.location, before, version, created)


def _ensure_roles(tx: Tx) -> tuple[str, ...]:
    created = []
    for role in (REVIEWER_ROLE, LEAD_ROLE):
        if tx.execute("SELECT 1 FROM pg_roles WHERE rolname = ?", (role,)).fetchone() is None:
            tx.execute(f"CREATE ROLE {role} NOLOGIN")
            created.append(role)
    return tuple(created)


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


def _grant(tx: Tx, name: str, lead: bool) -> bool:
    from psycopg import sql
    role = sql.Identifier(name)
    found = tx.execute("SELECT rolsuper OR rolbypassrls, rolcanlogin FROM pg_roles WHERE rolname = ?",
                       (name,)).fetchone()
    if found and found[0]:
        raise StoreRightsError(f"{name} is a superuser or bypasses row-level security, so the server "
                               "would not hold it to its own verdicts; grant another role")
    if found is None:
        tx.raw.execute(sql.SQL("CREATE ROLE {} LOGIN").format(role))
    elif not found[1]:
        tx.raw.execute(sql.SQL("ALTER ROLE {} LOGIN").format(role))
    for group in (REVIEWER_ROLE, LEAD_ROLE) if lead else (REVIEWER_ROLE,):
        tx.raw.execute(sql.SQL("GRANT {} TO {}").format(sql.Identifier(group), role))
    tx.raw.execute(sql.SQL("GRANT CONNECT ON DATABASE {} TO {}").format(
        sql.Identifier(_database(tx)), role))
    tx.execute("INSERT INTO reviewers (name, created) VALUES (?, ?) ON CONFLICT (name) DO NOTHING",
               (name, utc_now()))
    return found is None
