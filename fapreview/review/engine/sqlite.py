"""The review database as one SQLite file: how it is created, opened, migrated and written.

Experts' verdicts are the product of hours of work, so this engine is conservative:

* A file is inspected before SQLite may open it (:mod:`.sqlite_file`), and probed read-only, so a
  refused file is left byte-for-byte as it was.
* A new database is built in a temporary file beside the final name and linked into place only
  once its schema is complete, so no half-initialised database can ever sit at the path.
* WAL journal, ``synchronous=FULL`` (a commit that returned is on disk), foreign keys on, a busy
  timeout, and every write inside ``BEGIN IMMEDIATE ... COMMIT``; a busy database is retried for
  up to :data:`~fapreview.review.db.PATIENCE` seconds so that "database is locked" never reaches a
  user of two windows.
* The schema version is ``PRAGMA user_version``; each migration step runs in one transaction.
"""

from __future__ import annotations

import os
import sqlite3
import tempfile
from functools import partial
from pathlib import Path
from urllib.request import pathname2url

from ..db import PATIENCE
from ..errors import NotAStoreError, ReadOnlyStoreError, StoreError
from ..schema import MIGRATIONS, Migration, record_step, strict, too_new
from .base import Engine, Tx
from .dialect import SQLITE
from .sqlite_check import damage
from .sqlite_errors import is_busy, translate
from .sqlite_file import (APPLICATION_ID, check_new_file, inspect_file, place, remove_leftovers,
                          require_writable, writable_reason)

#: How long one statement waits for a lock inside SQLite before we retry ourselves (milliseconds).
BUSY_TIMEOUT_MS = 2000


def statements(migration: Migration, migrations: tuple[Migration, ...] = MIGRATIONS) -> list[str]:
    """A migration's script (one of ``migrations``), rendered for SQLite, split into single
    statements (triggers included), so that it can run inside a transaction we control;
    ``executescript`` would commit on its own."""
    out: list[str] = []
    pending = ""
    for line in SQLITE.render(migration.sql, strict(migration, migrations)).splitlines(keepends=True):
        pending += line
        if sqlite3.complete_statement(pending):
            if pending.strip():
                out.append(pending.strip())
            pending = ""
    if pending.strip() and not _only_comments(pending):
        raise StoreError(
            f"migration {migration.version} ({migration.name}) ends in an unfinished statement")
    return out


def _only_comments(sql: str) -> bool:
    return all(not line.strip() or line.strip().startswith("--") for line in sql.splitlines())


class Database(Engine):
    """One connection to a checked, current SQLite file, with the transaction discipline above."""

    engine = "sqlite"
    dialect = SQLITE
    driver_errors = (sqlite3.Error,)

    def __init__(self, conn: sqlite3.Connection, path: Path, readonly: bool,
                 patience: float = PATIENCE) -> None:
        super().__init__(str(path), path, readonly, patience)
        self._conn = conn

    # -- opening ----------------------------------------------------------------------------

    @classmethod
    def open(cls, path: str | os.PathLike[str], *, readonly: bool = False,
             migrations: tuple[Migration, ...] = MIGRATIONS,
             patience: float = PATIENCE) -> Database:
        """Open ``path`` (creating it unless ``readonly``), refusing anything that is not a
        fapreview database of this or an older schema; older ones are migrated first."""
        file = Path(path)
        latest = migrations[-1].version
        if not file.exists():
            if readonly:
                raise StoreError(f"there is no review database at {file} yet (`fapreview review add` creates one)")
            _create(file, migrations)
        header = inspect_file(file, latest)
        if header.user_version > latest:
            raise too_new(file, header.user_version)
        probe, version = _probe(file, latest, readonly)
        if readonly and version == latest:
            return cls(probe, file, readonly=True, patience=patience)
        probe.close()
        require_writable(file)
        db = cls(_connect(file, readonly=False), file, readonly=False, patience=patience)
        try:
            if version < latest:
                db.migrate(migrations)
        except BaseException:
            db.close()
            raise
        if readonly:  # migrated on the way: now reopen as asked
            db.close()
            return cls.open(file, readonly=True, migrations=migrations, patience=patience)
        return db

    # -- transactions -----------------------------------------------------------------------

    def begin(self, write: bool) -> Tx:
        """``BEGIN IMMEDIATE`` for a write: it takes the write lock up front, so SQLite's busy
        handler can wait for it (a deferred transaction that must upgrade to a write lock fails at
        once instead); past the busy timeout the engine retries until the patience runs out."""
        self._conn.execute("BEGIN IMMEDIATE" if write else "BEGIN")
        return Tx(self._conn, SQLITE, self.location)

    def _commit(self) -> None:
        self._conn.execute("COMMIT")

    def _rollback(self) -> None:
        try:
            if self._conn.in_transaction:
                self._conn.execute("ROLLBACK")
        except sqlite3.ProgrammingError:  # the connection is closed: nothing is open
            pass

    def passing(self, err: BaseException) -> bool:
        return isinstance(err, sqlite3.Error) and is_busy(err)

    def translate(self, err: BaseException, doing: str) -> StoreError:
        assert isinstance(err, sqlite3.Error)
        return translate(err, self.path or Path(self.location), doing, self.patience)

    # -- schema -------------------------------------------------------------------------------

    @property
    def schema_version(self) -> int:
        return self.read(lambda tx: int(tx.execute("PRAGMA user_version").fetchone()[0]))

    def migrate(self, migrations: tuple[Migration, ...] = MIGRATIONS, target: int | None = None) -> int:
        """Bring the schema up to ``target`` (default: the latest), one transaction per step, and
        return the version reached. The version is re-read inside each transaction, so two
        programs opening an old file at once do not both migrate it."""
        goal = migrations[-1].version if target is None else target
        for step in migrations:
            if step.version > goal:
                break
            try:
                self.write(partial(self._apply, step=step, migrations=migrations),
                           doing=f"migrating (step {step.version}, {step.name})")
            except StoreError as err:
                raise StoreError(
                    f"{self.path}: migration to schema {step.version} ({step.name}) failed, "
                    f"the database stays at the previous version: {err}"
                ) from err
        return self.schema_version

    def _apply(self, tx: Tx, step: Migration, migrations: tuple[Migration, ...]) -> None:
        current = int(tx.execute("PRAGMA user_version").fetchone()[0])
        if current >= step.version:
            return
        if current != step.version - 1:
            raise StoreError(f"{self.path}: schema {current} cannot be migrated by step {step.version}")
        for statement in statements(step, migrations):
            tx.execute(statement)
        record_step(tx, step)
        tx.execute(f"PRAGMA user_version = {int(step.version)}")

    # -- maintenance ------------------------------------------------------------------------

    def data_version(self) -> int:
        """Changes whenever another connection has committed since this one last looked (this
        connection's own writes leave it alone)."""
        return self.read(lambda tx: int(tx.execute("PRAGMA data_version").fetchone()[0]))

    def integrity_problems(self) -> list[str]:
        """``PRAGMA integrity_check`` and ``foreign_key_check``, kept up to where SQLite gives up
        on a damaged page, and the tables that can no longer be read whole: an empty list means
        healthy."""
        with self._lock:
            problems, damaged = damage(self._conn)
        if damaged:
            problems.append(f"tables that cannot be read whole: {', '.join(damaged)}")
        return problems

    def backup(self, out: str | os.PathLike[str]) -> Path:
        """Copy the live database to ``out`` with SQLite's online backup API (safe while others
        write), check the copy, then move it into place, so ``out`` is whole or absent."""
        target = Path(out)
        if target.exists():
            raise StoreError(f"{target} already exists; choose a new name for the backup")
        check_new_file(target, "the backup")
        folder = target.parent if str(target.parent) else Path(".")
        try:
            fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=folder)
        except OSError as err:
            raise StoreError(f"cannot write the backup {target}: {err.strerror or err}") from None
        os.close(fd)
        tmp = Path(tmp_name)
        try:
            dest = sqlite3.connect(tmp, isolation_level=None)
            try:
                with self._lock:
                    self._conn.backup(dest)
                row = dest.execute("PRAGMA quick_check").fetchone()
                if row[0] != "ok":
                    raise StoreError(f"the backup of {self.path} did not pass its check: {row[0]}")
            finally:
                dest.close()
            place(tmp, target)
        except sqlite3.Error as err:
            raise translate(err, target, "backing up to") from err
        except FileExistsError:
            raise StoreError(f"{target} already exists; choose a new name for the backup") from None
        finally:
            remove_leftovers(tmp)
        return target

    def close(self) -> None:
        with self._lock:
            self._conn.close()


# ------------------------------------------------------------------------------------ helpers


def _probe(file: Path, latest: int, readonly: bool) -> tuple[sqlite3.Connection, int]:
    """A read-only connection and the schema version it sees, after checking the file is ours.

    Read-only, because it sees a WAL left by a crash (the header may lag behind it) and, unlike a
    read-write connection, never checkpoints into the file on close, so a refused file stays
    byte-for-byte as it was.
    """
    probe = _connect(file, readonly=True)
    try:
        version = _pragma_int(probe, file, "user_version")
        if _pragma_int(probe, file, "application_id") != APPLICATION_ID:
            raise NotAStoreError(f"{file} is not a fapreview database")
        if version > latest:
            raise too_new(file, version)
        if version < latest and readonly and writable_reason(file) is not None:
            raise ReadOnlyStoreError(
                f"{file} has schema version {version} and this fapreview needs {latest}, "
                "but the file is read-only, so it cannot be migrated"
            )
    except BaseException:
        probe.close()
        raise
    return probe, version


def _pragma_int(conn: sqlite3.Connection, path: Path, name: str) -> int:
    try:
        return int(conn.execute(f"PRAGMA {name}").fetchone()[0])
    except sqlite3.Error as err:
        raise translate(err, path, "opening") from err


def _configure(conn: sqlite3.Connection, path: Path, readonly: bool) -> None:
    try:
        conn.execute(f"PRAGMA busy_timeout = {BUSY_TIMEOUT_MS}")
        conn.execute("PRAGMA foreign_keys = ON")
        if not readonly:
            mode = conn.execute("PRAGMA journal_mode = WAL").fetchone()[0]
            if str(mode).lower() != "wal":
                raise StoreError(f"{path}: SQLite refused WAL mode (got {mode!r}); is it on a network drive?")
            conn.execute("PRAGMA synchronous = FULL")
    except sqlite3.Error as err:
        raise translate(err, path, "opening") from err


def _connect(path: Path, readonly: bool) -> sqlite3.Connection:
    url = "file:" + pathname2url(str(path.resolve()))
    try:
        if readonly:
            try:
                conn = sqlite3.connect(url + "?mode=ro", uri=True, isolation_level=None,
                                       check_same_thread=False)
                conn.execute("SELECT count(*) FROM sqlite_master").fetchone()
            except sqlite3.OperationalError:
                # A WAL database in a folder we cannot write has nowhere for its -shm index; a file
                # nobody may write cannot change under us, so SQLite may read it as immutable.
                if writable_reason(path) is None:
                    raise
                conn = sqlite3.connect(url + "?immutable=1", uri=True, isolation_level=None,
                                       check_same_thread=False)
        else:
            conn = sqlite3.connect(url + "?mode=rw", uri=True, isolation_level=None,
                                   check_same_thread=False)
    except sqlite3.Error as err:
        raise translate(err, path, "opening") from err
    try:
        _configure(conn, path, readonly)
    except BaseException:
        conn.close()
        raise
    return conn


def _create(path: Path, migrations: tuple[Migration, ...]) -> None:
    """Build a complete database in a temporary file beside ``path``, then link it into place; if
    another program won the race, theirs is kept and ours discarded."""
    folder = path.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise StoreError(f"cannot create the folder {folder} for the review database: {err.strerror}") from None
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".new", dir=folder)
    except OSError as err:
        raise ReadOnlyStoreError(f"cannot create {path}: {err.strerror} ({folder})") from None
    os.close(fd)
    os.unlink(tmp_name)  # SQLite must create the file itself (an empty file would do, but be clear)
    tmp = Path(tmp_name)
    try:
        conn = sqlite3.connect(tmp, isolation_level=None, check_same_thread=False)
        try:
            conn.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            _configure(conn, tmp, readonly=False)
            Database(conn, tmp, readonly=False).migrate(migrations)
        finally:
            conn.close()
        try:
            place(tmp, path)
        except FileExistsError:
            pass  # someone else created it first: use theirs
    except sqlite3.Error as err:
        raise translate(err, path, "creating") from err
    finally:
        remove_leftovers(tmp)
