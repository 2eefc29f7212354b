"""PostgreSQL's errors in words a reviewer can act on: one line, which server, what went wrong and
what to do. The server's own text is quoted only after the URL's password was refused
(:mod:`.location`), so nothing here can show one."""

from __future__ import annotations

import re

import psycopg

from ..errors import (ReadOnlyStoreError, StoreBusyError, StoreError, StoreRightsError,
                      StoreUnavailableError)

_PASSING = {"40001", "40P01"}  # serialization_failure, deadlock_detected
_LOST = re.compile(r"server closed the connection|connection (is )?(lost|closed|bad)|terminating "
                   r"connection|the connection is closed|consuming input failed|sending query",
                   re.IGNORECASE)
_UNREACHABLE = re.compile(r"No such file or directory|Connection refused|could not translate host|"
                          r"Name or service not known|timeout expired|Network is unreachable|"
                          r"No route to host|Is the server running|the database system is (starting|"
                          r"shutting) (up|down)|failed to resolve host", re.IGNORECASE)


def reason(err: BaseException) -> str:
    """The gist of a libpq message, on one line: 'No such file or directory', 'database "x" does
    not exist'."""
    lines = [line.strip() for line in str(err).splitlines() if line.strip()]
    text = lines[0] if lines else type(err).__name__
    text = text.rsplit(" failed: ", 1)[-1]
    text = re.sub(r"^(connection failed: )?(FATAL|ERROR):\s*", "", text)
    return text.rstrip(".")


def connect_error(err: psycopg.Error, location: str) -> StoreError:
    """Why a connection to the server at ``location`` could not be made, and what to do."""
    why = reason(err)
    quoted = re.search(r'"([^"]*)"', why)
    name = quoted[1] if quoted else "?"
    if re.search(r'database ".*" does not exist', why):
        return StoreError(f"there is no database {name} on the review server {location}; check the "
                          "URL's database name (the lead creates it and runs `fapreview db "
                          "init-server URL`)")
    if re.search(r'role ".*" does not exist', why):
        return StoreRightsError(f"the review server {location} has no role {name}; ask the panel's "
                                f"lead to run `fapreview db grant {name}`")
    if "no password supplied" in why or "password authentication failed" in why:
        what = ("refused the password given" if "failed" in why else "wants a password")
        return StoreRightsError(
            f"the review server {location} {what} for this role: put it in ~/.pgpass "
            "(host:port:database:user:password, mode 0600) or $PGPASSWORD; fapreview never takes "
            "a password in the URL")
    if "permission denied for database" in why:
        return StoreRightsError(f"this role may not connect to {location} ({why}); ask the panel's "
                                "lead to run `fapreview db grant NAME` for it")
    if _UNREACHABLE.search(str(err)) or isinstance(err, psycopg.OperationalError) and not quoted:
        return StoreUnavailableError(f"cannot reach the review server at {location} ({why}); check "
                                     "that it is running and that the URL's host and port are "
                                     "right, then try again")
    return StoreError(f"cannot connect to the review server at {location}: {why}")


def is_lost(err: BaseException, conn: psycopg.Connection | None) -> bool:
    """The connection itself failed (server stopped, network gone), not the statement."""
    if conn is not None and (conn.closed or getattr(conn, "broken", False)):
        return True
    state = getattr(err, "sqlstate", None) or ""
    return state.startswith(("08", "57P")) or (
        isinstance(err, psycopg.OperationalError) and not state and bool(_LOST.search(str(err))))


def is_passing(err: BaseException) -> bool:
    return getattr(err, "sqlstate", None) in _PASSING


def translate(err: BaseException, location: str, doing: str, role: str | None,
              patience: float, lost: bool) -> StoreError:
    """A failed statement or commit as one line (``doing``: 'recording a verdict in')."""
    why = reason(err)
    state = getattr(err, "sqlstate", None) or ""
    if lost:
        return StoreUnavailableError(
            f"the connection to the review server was lost while {doing} {location} ({why}); "
            "what was acknowledged is stored: check the server and try again (fapreview "
            "reconnects by itself, and a verdict sent again is stored once)")
    if state == "42501":
        return _refused(why, location, doing, role)
    if state == "55P03":
        return StoreBusyError(f"{location} is busy: another client has held what this needs for "
                              f"more than {patience:g} s while {doing} it; try again")
    if state == "25006":
        return ReadOnlyStoreError(f"{location} is read-only for this connection; {doing} it is "
                                  "not possible")
    if state == "53100":
        return StoreError(f"{location}: the server's disk is full; nothing was recorded ({why})")
    if state == "P0001":  # our triggers: "verdicts are append-only: ..."
        return StoreError(f"{location}: {why}")
    return StoreError(f"{location}: {doing} the database failed: {why}")


#: What a reviewer does only under their own name, by the table whose row-level security says so.
_OWN_ROWS = {"reviewers": "register", "revisions": "add revisions",
             "profile_revisions": "correct library profiles"}


def _refused(why: str, location: str, doing: str, role: str | None) -> StoreRightsError:
    who = role or "this role"
    if "row-level security" in why:
        table = re.search(r'table "([^"]+)"', why)
        what = _OWN_ROWS.get(table[1] if table else "", "record verdicts")
        return StoreRightsError(
            f"the server refused {doing} {location} to the role {who}: a reviewer may {what} only "
            f"under their own name ({who}); record as {who}, or connect as the reviewer named")
    if "requests" in why or "candidates" in why or "samples" in why:
        return StoreRightsError(
            f"the server refused {doing} {location} to the role {who} ({why}): only the panel's "
            f"lead adds requests; ask for `fapreview db grant {who} --lead`")
    return StoreRightsError(f"the server refused {doing} {location} to the role {who} ({why}); "
                            "ask the panel's lead or the database's owner")
