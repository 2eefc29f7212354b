"""The review database on a PostgreSQL server, through psycopg 3, for a panel spread over machines.

The same discipline as the SQLite file, by the server's means:

* One connection in autocommit mode; every store method is one explicit transaction (``BEGIN``
  ... ``COMMIT``; reads ``REPEATABLE READ, READ ONLY``, so that several queries see one
  snapshot), or a single statement that the server commits before it answers (a verdict: one
  round trip). A call returns only once the commit was acknowledged, so what it returned is stored.
* A serialisation failure or a deadlock reruns the whole transaction (within the patience).
* A connection found dead when a transaction begins (the server was restarted since the last
  call) is replaced at once, since nothing of that transaction was sent; lost later, the call
  raises :class:`~fapreview.review.errors.StoreUnavailableError` (one line, saying what to do)
  and the next call reconnects. A verdict retried with the same UUID is then stored once.
* The schema is made and migrated by ``fapreview db init-server`` (:mod:`fapreview.review.rights`)
  as the database's owner; opening checks it is there and current, and never changes it.
* Other machines' commits are heard through ``LISTEN``/``NOTIFY`` (:mod:`.pg_listen`).
"""

from __future__ import annotations

import itertools
import time
from functools import partial
from collections.abc import Sequence
from typing import Any

import psycopg
from psycopg import pq
from psycopg.conninfo import conninfo_to_dict

from ..db import PATIENCE
from ..errors import NotAStoreError, StoreError
from ..schema import MIGRATIONS, Migration, append_only_tables, record_step, strict, too_new
from .base import Engine, Rights, Tx
from .dialect import LEAD_ROLE, POSTGRESQL, REVIEWER_ROLE
from .location import ServerUrl, mask
from .pg_errors import connect_error, is_lost, is_passing, reason, translate
from .pg_listen import Listener, close_quietly

#: ``COMMENT ON TABLE migrations`` of every fapreview database on a server (migrations/0001).
MARKER = "fapreview review store"
#: libpq's settings unless the URL gives its own: give up connecting after 10 s, and notice a
#: server or network gone silent within about 20 s (TCP keepalives, unacknowledged sends) rather
#: than the system's two hours.
_DEFAULTS = {"connect_timeout": "10", "application_name": "fapreview", "keepalives_idle": "10",
             "keepalives_interval": "5", "keepalives_count": "2", "tcp_user_timeout": "20000"}
_READ = "BEGIN ISOLATION LEVEL REPEATABLE READ, READ ONLY"
_LOCK = "SELECT pg_advisory_xact_lock(hashtext('fapreview migrations'))"
#: Whether the role ``r`` acts with a group's rights (the parameter, twice): a superuser only when
#: it was granted the group. USAGE, not MEMBER: from PostgreSQL 16 a role that made the groups holds
#: them with ADMIN only (it may grant them, not act as them), as the server's own policies see it.
_MEMBER = ("CASE WHEN r.rolsuper THEN EXISTS (SELECT 1 FROM pg_auth_members m JOIN pg_roles g"
           " ON g.oid = m.roleid WHERE g.rolname = ? AND m.member = r.oid)"
           " ELSE pg_has_role(?, 'USAGE') END")


def server_version(tx: Tx) -> int:
    """The server's version as a number (170002 for 17.2): some rules of roles changed in 16."""
    return int(tx.execute("SELECT current_setting('server_version_num')::int").fetchone()[0])


def acting(tx: Tx, membership: str) -> str:
    """The condition (`` AND ...``, or nothing) on the pg_auth_members row ``membership`` that lets
    its member act as the role: every membership up to PostgreSQL 15; from 16 one that may SET
    ROLE or inherits. The ADMIN-only membership that PostgreSQL 16 gives the role that made a role
    lets it grant the role, not act as it, so it makes nobody a group's member."""
    if server_version(tx) < 160000:
        return ""
    return f" AND ({membership}.set_option OR {membership}.inherit_option)"


def connection_params(url: ServerUrl) -> dict[str, Any]:
    """libpq's parameters for ``url``, with fapreview's defaults where the URL says nothing."""
    try:
        params: dict[str, Any] = dict(conninfo_to_dict(url.url))
    except psycopg.Error as err:
        raise StoreError(f"{mask(url.url)} is not a valid PostgreSQL URL ({reason(err)}); write "
                         "postgresql://USER@HOST:PORT/DATABASE") from None
    if "password" in params:
        raise StoreError("the URL holds a password, and fapreview never takes one in a URL: put it "
                         "in ~/.pgpass or $PGPASSWORD")
    port = str(params.get("port", ""))
    if port and not all(p.strip().isdigit() for p in port.split(",")):
        raise StoreError(f"{mask(url.url)} is not a valid PostgreSQL URL (its port {port!r} is not a "
                         "number); write postgresql://USER@HOST:PORT/DATABASE")
    return {**_DEFAULTS, **params}


class Database(Engine):
    """One connection to a checked, current review database on a server."""

    engine = "postgresql"
    dialect = POSTGRESQL
    driver_errors = (psycopg.Error,)

    def __init__(self, url: ServerUrl, readonly: bool = False, patience: float = PATIENCE) -> None:
        super().__init__(url.url, None, readonly, patience)
        self._params = connection_params(url)
        self._conn: psycopg.Connection | None = None
        self._own_pids: set[int] = set()
        self._role: str | None = None
        self._rights: Rights | None = None
        self._listener = Listener(self._new_connection, lambda: self._own_pids)

    @classmethod
    def open(cls, url: ServerUrl, *, readonly: bool = False, patience: float = PATIENCE,
             migrations: tuple[Migration, ...] = MIGRATIONS) -> Database:
        """Connect and check that the database holds a current fapreview schema."""
        db = cls(url, readonly, patience)
        try:
            version = db.inspect()
            latest = migrations[-1].version
            if version is None:
                raise StoreError(f"{db.location} holds no review yet: its owner runs `fapreview db "
                                 f"init-server {db.location}` first")
            if version > latest:
                raise too_new(db.location, version, "database")
            if version < latest:
                raise StoreError(
                    f"{db.location} has schema version {version} and this fapreview needs {latest}: "
                    f"the database's owner migrates it with `fapreview db init-server {db.location}`")
        except BaseException:
            db.close()
            raise
        return db

    def inspect(self) -> int | None:
        """The schema version of a fapreview database, None for an empty database; a database of
        another program is refused."""
        def look(tx: Tx) -> tuple[Any, ...]:
            row: tuple[Any, ...] = tx.execute(
                "SELECT obj_description(to_regclass('migrations'), 'pg_class'), current_user,"
                " (SELECT count(*) FROM pg_tables WHERE schemaname = current_schema())").fetchone()
            return row

        marker, self._role, tables = self.read(look, doing="opening")
        if marker == MARKER:
            return self.schema_version
        if tables:
            raise NotAStoreError(f"{self.location} is a database of another program ({tables} "
                                 "tables, no fapreview schema); fapreview leaves it alone")
        return None

    # -- connections ----------------------------------------------------------------------------

    def _new_connection(self) -> psycopg.Connection:
        try:
            conn = psycopg.connect(**self._params, autocommit=True)
            conn.execute(f"SET lock_timeout = {int(self.patience * 1000)}")
        except psycopg.Error as err:
            raise connect_error(err, self.location) from None
        return conn

    def _connection(self) -> psycopg.Connection:
        """The live connection, a new one if there is none (or it was lost)."""
        if self._conn is None or self._conn.closed:
            self._conn = self._new_connection()
            self._own_pids.add(self._conn.info.backend_pid)
        return self._conn

    def _drop(self) -> None:
        close_quietly(self._conn)
        self._conn = None

    # -- transactions ---------------------------------------------------------------------------

    def begin(self, write: bool) -> Tx:
        statement = "BEGIN" if write else _READ
        conn = self._connection()
        try:
            conn.execute(statement)
        except psycopg.Error as err:
            if not is_lost(err, conn):
                raise
            self._drop()  # dead since the last call (a server restart): nothing was sent yet
            conn = self._connection()
            conn.execute(statement)
        return Tx(conn, POSTGRESQL, self.location)

    def write_one(self, sql: str, args: Sequence[Any], doing: str = "writing to") -> Any:
        """One statement in autocommit: the server commits it before it answers, so the answer
        is the acknowledgement, and a verdict costs one round trip. A connection lost on the way
        is replaced and the statement sent once more (it is safe to run twice)."""
        if self.readonly:
            return super().write_one(sql, args, doing)  # refused there, with the message
        text = POSTGRESQL.sql(sql)
        with self._lock:
            deadline = time.monotonic() + self.patience
            for attempt in itertools.count():
                conn = self._connection()
                try:
                    cursor = conn.execute(text, args)
                    return cursor.fetchone() if cursor.description else None
                except psycopg.Error as err:
                    if is_lost(err, conn) and attempt == 0:
                        self._drop()
                        continue
                    if self.passing(err) and time.monotonic() < deadline:
                        time.sleep(0.01)
                        continue
                    raise self.translate(err, doing) from err
        raise AssertionError("unreachable")

    def _commit(self) -> None:
        assert self._conn is not None
        self._conn.execute("COMMIT")

    def _rollback(self) -> None:
        conn = self._conn
        if conn is None or conn.closed:
            return
        if conn.info.transaction_status == pq.TransactionStatus.IDLE:
            return
        try:
            conn.execute("ROLLBACK")
        except psycopg.Error:
            self._drop()

    def passing(self, err: BaseException) -> bool:
        return is_passing(err)

    def raced(self, err: BaseException) -> bool:
        # unique_violation: under READ COMMITTED, a row another client committed after this
        # transaction's check (a first answer, a session, a reviewer) and before its insert
        return getattr(err, "sqlstate", None) == "23505"

    def translate(self, err: BaseException, doing: str) -> StoreError:
        lost = is_lost(err, self._conn)
        if lost:
            self._drop()
        return translate(err, self.location, doing, self._role, self.patience, lost)

    # -- schema -------------------------------------------------------------------------------

    @property
    def schema_version(self) -> int:
        return self.read(lambda tx: int(tx.execute(
            "SELECT coalesce(max(version), 0) FROM migrations").fetchone()[0]))

    @property
    def role(self) -> str | None:
        return self._role

    @property
    def rights(self) -> Rights:
        """The role's rights, read once: superuser (or bypassing row-level security), owner of
        the schema, member of the lead's and of the reviewers' group."""
        if self._rights is None:
            def look(tx: Tx) -> Rights:
                row = tx.execute(  # a superuser "has" every role: only a granted one counts
                    "SELECT current_user, rolsuper OR rolbypassrls, fapreview_is_owner(),"
                    f" {_MEMBER}, {_MEMBER} FROM pg_roles r WHERE rolname = current_user",
                    (LEAD_ROLE, LEAD_ROLE, REVIEWER_ROLE, REVIEWER_ROLE)).fetchone()
                return Rights(row[0], bool(row[1]), bool(row[2]), bool(row[3]), bool(row[4]))
            self._rights = self.read(look, doing="reading the rights of the role on")
        return self._rights

    def migrate(self, migrations: tuple[Migration, ...] = MIGRATIONS) -> int:
        """Bring the schema up to the latest, one transaction per step under an advisory lock (two
        owners migrating at once do it once); the version reached."""
        for step in migrations:
            try:
                self.write(partial(_apply, step=step, migrations=migrations),
                           doing=f"migrating (step {step.version}, {step.name})")
            except StoreError as err:
                raise StoreError(f"migration to schema {step.version} ({step.name}) failed, the "
                                 f"database stays at the previous version: {err}") from err
        return self.schema_version

    # -- maintenance ----------------------------------------------------------------------------

    def data_version(self) -> int:
        return self._listener.version()

    def wait_for_change(self, timeout: float, since: int) -> bool:
        return self._listener.wait(timeout, since)

    def integrity_problems(self) -> list[str]:
        """What keeps the log a record on a server: its append-only triggers and row-level
        security, present and enabled (the server itself enforces keys and checks)."""
        def run(tx: Tx) -> list[str]:
            problems = []
            for table in append_only_tables():
                found = {name for (name,) in tx.execute(
                    "SELECT tgname FROM pg_trigger WHERE tgrelid = to_regclass(?) AND tgenabled != 'D'",
                    (table,))}
                for event in ("update", "delete", "truncate"):
                    if f"{table}_no_{event}" not in found:
                        problems.append(f"the trigger {table}_no_{event} that keeps {table} "
                                        "append-only is missing or disabled")
                secured = tx.execute("SELECT relrowsecurity FROM pg_class WHERE oid = to_regclass(?)",
                                     (table,)).fetchone()
                if not (secured and secured[0]):
                    problems.append(f"row-level security is off on {table}")
            return problems + _panel_problems(tx)

        return self.read(run, doing="checking")

    def close(self) -> None:
        with self._lock:
            self._listener.close()
            self._drop()


def _panel_problems(tx: Tx) -> list[str]:
    """What would let a role act beyond its own name (schema 7's rules): row-level security not
    forced on the owner, a group role that can log in or is a reviewer, the owner or a group
    inside a panel group, the trials' intended words readable by every reviewer."""
    problems = []
    for table in ("reviewers", *append_only_tables()):
        forced = tx.execute("SELECT relforcerowsecurity FROM pg_class WHERE oid = to_regclass(?)",
                            (table,)).fetchone()
        if not (forced and forced[0]):
            problems.append(f"row-level security on {table} is not forced on the owner, who could "
                            "then record under any name")
    groups = (REVIEWER_ROLE, LEAD_ROLE)
    for name, login, reviewer in tx.rows(
            "SELECT r.rolname, r.rolcanlogin, EXISTS (SELECT 1 FROM reviewers v WHERE v.name = r.rolname)"
            " FROM pg_roles r WHERE r.rolname IN (?, ?) ORDER BY r.rolname", groups):
        if login or reviewer:
            problems.append(f"the group role {name} can log in or is a registered reviewer (an "
                            f"earlier `db grant {name}`): its members could vote under its name; "
                            f"ALTER ROLE {name} NOLOGIN")
    for member, group in tx.rows(
            "SELECT m.rolname, g.rolname FROM pg_auth_members a JOIN pg_roles m ON m.oid = a.member"
            " JOIN pg_roles g ON g.oid = a.roleid WHERE g.rolname IN (?, ?)" + acting(tx, "a") +
            " AND (m.rolname IN (?, ?) OR m.oid = (SELECT relowner FROM pg_class"
            " WHERE oid = to_regclass('migrations'))) ORDER BY 1, 2", groups + groups):
        problems.append(f"{member} is a member of {group}: a group role or the review's owner is "
                        "not a reviewer (REVOKE it)")
    if tx.execute("SELECT has_table_privilege(?, 'study_trials', 'SELECT')",
                  (REVIEWER_ROLE,)).fetchone()[0]:
        problems.append(f"{REVIEWER_ROLE} may read study_trials, where the intended words are "
                        "(reviewers read study_trials_seen)")
    return problems


def _apply(tx: Tx, step: Migration, migrations: tuple[Migration, ...]) -> None:
    tx.execute(_LOCK)
    exists = tx.execute("SELECT to_regclass('migrations') IS NOT NULL").fetchone()[0]
    current = int(tx.execute("SELECT coalesce(max(version), 0) FROM migrations").fetchone()[0]) if exists else 0
    if current >= step.version:
        return
    if current != step.version - 1:
        raise StoreError(f"{tx.location}: schema {current} cannot be migrated by step {step.version}")
    # a script: no parameters, so no placeholders
    tx.raw.execute(POSTGRESQL.render(step.sql, strict(step, migrations)))
    record_step(tx, step)
