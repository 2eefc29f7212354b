"""The SQLite file under the review store: where it lives, how it is opened, checked, migrated and
written.

Experts' verdicts are the product of hours of work, so this module is conservative:

* A file is inspected (magic bytes, size against the header's page count, application id, schema
  version) *before* SQLite is allowed to open it, so that a foreign, truncated or newer file is
  refused with a clear message and left byte-for-byte as it was.
* A new database is built in a temporary file beside the final name and linked into place only
  once its schema is complete, so no half-initialised database can ever sit at the path.
* WAL journal, ``synchronous=FULL`` (a commit that returned is on disk), foreign keys on, a busy
  timeout, and every write inside ``BEGIN IMMEDIATE ... COMMIT``; a busy database is retried for
  up to :data:`PATIENCE` seconds so that "database is locked" never reaches a user of two windows.
* The schema is a numbered list of SQL migrations shipped with the package; the database records
  its version in ``PRAGMA user_version``. Older files are migrated (each step in one transaction),
  newer ones refused.
"""

from __future__ import annotations

import os
import re
import sqlite3
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TypeVar
from urllib.request import pathname2url

from .errors import (
    NotAStoreError,
    ReadOnlyStoreError,
    SchemaTooNewError,
    StoreBusyError,
    StoreError,
)

T = TypeVar("T")

#: ``PRAGMA application_id`` of every fapreview database ("FAPR"), so that another program's SQLite
#: file is recognised as such instead of being "migrated" into ours.
APPLICATION_ID = 0x46415052
SQLITE_MAGIC = b"SQLite format 3\x00"
#: How long one statement waits for a lock inside SQLite before we retry ourselves (milliseconds).
BUSY_TIMEOUT_MS = 2000
#: How long, in all, a write waits for another program before giving up with a clear message.
PATIENCE = 30.0
ENV_VAR = "FAPREVIEW_DB"
DEFAULT_NAME = "fapreview.sqlite3"

_BUSY = {5, 6}  # SQLITE_BUSY, SQLITE_LOCKED
_READONLY = 8
_CORRUPT = 11
_FULL = 13
_CANTOPEN = 14
_NOTADB = 26


def default_db_path() -> Path:
    """Where the review database lives unless ``--db`` says otherwise.

    ``$FAPREVIEW_DB`` if set; else ``db/fapreview.sqlite3`` in the source checkout this package runs
    from (git-ignored), so that a clone keeps its reviews beside its code; else, for an installed
    package, ``$XDG_DATA_HOME/fapreview/fapreview.sqlite3`` (``~/.local/share/...``).
    """
    env = os.environ.get(ENV_VAR)
    if env:
        return Path(env).expanduser()
    checkout = Path(__file__).resolve().parents[2]
    if (checkout / "pyproject.toml").is_file() and (checkout / "fapreview").is_dir():
        return checkout / "db" / DEFAULT_NAME
    data_home = os.environ.get("XDG_DATA_HOME") or str(Path.home() / ".local" / "share")
    return Path(data_home) / "fapreview" / DEFAULT_NAME


# --------------------------------------------------------------------------------- migrations


@dataclass(frozen=True)
class Migration:
    """One step of the schema: ``migrations/NNNN_name.sql`` brings version NNNN-1 to NNNN."""

    version: int
    name: str
    sql: str

    def statements(self) -> list[str]:
        """The script split into single statements (triggers included), so that it can run inside
        a transaction we control; ``executescript`` would commit on its own."""
        out: list[str] = []
        pending = ""
        for line in self.sql.splitlines(keepends=True):
            pending += line
            if sqlite3.complete_statement(pending):
                if pending.strip():
                    out.append(pending.strip())
                pending = ""
        if pending.strip() and not _only_comments(pending):
            raise StoreError(f"migration {self.version} ({self.name}) ends in an unfinished statement")
        return out


def _only_comments(sql: str) -> bool:
    return all(not line.strip() or line.strip().startswith("--") for line in sql.splitlines())


_MIGRATION_NAME = re.compile(r"^(\d{4})_([a-z0-9_]+)\.sql$")


def load_migrations() -> tuple[Migration, ...]:
    """The migrations shipped in ``fapreview/review/migrations``, numbered 1, 2, ... without gaps."""
    folder = resources.files("fapreview.review").joinpath("migrations")
    found: list[Migration] = []
    for entry in folder.iterdir():
        match = _MIGRATION_NAME.match(entry.name)
        if match:
            found.append(Migration(int(match[1]), match[2], entry.read_text("utf-8")))
    found.sort(key=lambda m: m.version)
    if [m.version for m in found] != list(range(1, len(found) + 1)):
        raise StoreError(f"the packaged migrations are not numbered 1..N: {[m.version for m in found]}")
    return tuple(found)


MIGRATIONS = load_migrations()
LATEST_VERSION = MIGRATIONS[-1].version


# ------------------------------------------------------------------------------ file inspection


@dataclass(frozen=True)
class FileHeader:
    """What the first 100 bytes of an SQLite file say, read without SQLite touching the file."""

    size: int
    page_size: int
    pages: int | None
    application_id: int
    user_version: int


def inspect_file(path: Path) -> FileHeader:
    """Refuse anything that is not a whole fapreview database, reading only the header.

    The header's schema version can lag behind a WAL that was never checkpointed, but versions only
    grow, so a header that is already newer than this code is conclusive; the connection checks
    again afterwards.
    """
    try:
        size = path.stat().st_size
        with path.open("rb") as fh:
            head = fh.read(100)
    except IsADirectoryError:
        raise NotAStoreError(f"{path} is a folder, not a fapreview database") from None
    except PermissionError:
        raise ReadOnlyStoreError(f"{path}: permission denied; fapreview cannot even read it") from None
    if size == 0:
        raise NotAStoreError(
            f"{path} is an empty file, not a fapreview database "
            "(remove it, or pass another --db, to start a new one)"
        )
    if not head.startswith(SQLITE_MAGIC) and not (len(head) < 16 and SQLITE_MAGIC.startswith(head)):
        raise NotAStoreError(f"{path} is not a fapreview database (it is not an SQLite file)")
    if len(head) < 100:
        raise NotAStoreError(f"{path} is truncated: {size} bytes, shorter than an SQLite header")
    page_size = int.from_bytes(head[16:18], "big")
    page_size = 65536 if page_size == 1 else page_size
    if page_size < 512 or page_size & (page_size - 1):
        raise NotAStoreError(f"{path} is damaged: its header gives an impossible page size")
    pages: int | None = int.from_bytes(head[28:32], "big")
    if head[24:28] != head[92:96] or not pages:
        pages = None  # the in-header size is stale; SQLite then trusts the file size
    if size % page_size or (pages is not None and size < pages * page_size):
        expected = f"{pages * page_size} bytes" if pages else f"a multiple of {page_size} bytes"
        raise NotAStoreError(
            f"{path} is truncated or damaged: it has {size} bytes where its header promises "
            f"{expected}; restore it from a backup (fapreview db backup makes one)"
        )
    app_id = int.from_bytes(head[68:72], "big")
    version = int.from_bytes(head[60:64], "big")
    if app_id != APPLICATION_ID:
        raise NotAStoreError(
            f"{path} is an SQLite database of another program, not a fapreview database "
            f"(application id {app_id:#x}); fapreview leaves it alone"
        )
    if version > LATEST_VERSION:
        raise _too_new(path, version)
    return FileHeader(size, page_size, pages, app_id, version)


def _too_new(path: Path, version: int) -> SchemaTooNewError:
    return SchemaTooNewError(
        f"{path} has schema version {version}, newer than this fapreview understands "
        f"(up to {LATEST_VERSION}); upgrade fapreview to use it. The file was not changed"
    )


# ------------------------------------------------------------------------------- error mapping


def translate(err: sqlite3.Error, path: Path, doing: str = "using",
              patience: float = PATIENCE) -> StoreError:
    """Turn SQLite's terse error into a message a reviewer can act on."""
    code = (getattr(err, "sqlite_errorcode", 0) or 0) & 0xFF
    text = str(err)
    if code in _BUSY or "locked" in text:
        return StoreBusyError(
            f"{path} is busy: another fapreview has held it for more than {patience:g} s "
            f"while {doing} it; try again"
        )
    if code == _READONLY or "readonly" in text:
        return ReadOnlyStoreError(
            f"{path} is read-only (the file or its folder cannot be written); reading commands "
            f"still work, copy it somewhere writable to review"
        )
    if code == _NOTADB or "not a database" in text:
        return NotAStoreError(f"{path} is not a fapreview database ({text})")
    if code == _CORRUPT or "malformed" in text:
        return StoreError(
            f"{path} is damaged ({text}); run `fapreview db check` and restore a backup"
        )
    if code == _FULL or "full" in text:
        return StoreError(f"{path}: the disk is full; nothing was recorded ({text})")
    if code == _CANTOPEN:
        return StoreError(f"{path}: cannot open the database ({text})")
    return StoreError(f"{path}: {doing} the database failed: {text}")


def _is_busy(err: sqlite3.Error) -> bool:
    code = (getattr(err, "sqlite_errorcode", 0) or 0) & 0xFF
    return code in _BUSY or "database is locked" in str(err)


# ------------------------------------------------------------------------------------ database


class Database:
    """One connection to a checked, current database, with the transaction discipline above.

    Thread-safe by serialisation (a lock around every use), so a worker thread of the app may
    share it; each window or process should still open its own.
    """

    def __init__(self, conn: sqlite3.Connection, path: Path, readonly: bool,
                 patience: float = PATIENCE) -> None:
        self._conn = conn
        self.path = path
        self.readonly = readonly
        #: How long a write waits for another process before giving up with a clear message; an
        #: interactive window wants seconds, a batch script may wait the default.
        self.patience = patience
        self._lock = threading.RLock()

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
        header = inspect_file(file)
        if header.user_version > latest:
            raise _too_new(file, header.user_version)
        # Probe through a read-only connection: it sees a WAL left by a crash (the header may lag
        # behind it) and, unlike a read-write one, never checkpoints into the file on close, so a
        # refused file stays byte-for-byte as it was.
        probe = _connect(file, readonly=True)
        try:
            version = _pragma_int(probe, file, "user_version")
            if _pragma_int(probe, file, "application_id") != APPLICATION_ID:
                raise NotAStoreError(f"{file} is not a fapreview database")
            if version > latest:
                raise _too_new(file, version)
            if version < latest and readonly and _writable_reason(file) is not None:
                raise ReadOnlyStoreError(
                    f"{file} has schema version {version} and this fapreview needs {latest}, "
                    "but the file is read-only, so it cannot be migrated"
                )
            if readonly and version == latest:
                return cls(probe, file, readonly=True, patience=patience)
        except BaseException:
            probe.close()
            raise
        probe.close()
        _require_writable(file)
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

    def write(self, fn: Callable[[sqlite3.Connection], T], doing: str = "writing to") -> T:
        """Run ``fn`` in one ``BEGIN IMMEDIATE`` transaction: all of it is stored or none.

        IMMEDIATE takes the write lock up front, so SQLite's busy handler can wait for it (a
        deferred transaction that upgrades later fails at once instead); past the busy timeout we
        retry until :data:`PATIENCE` runs out.
        """
        if self.readonly:
            raise ReadOnlyStoreError(f"{self.path} was opened read-only; {doing} it is not possible")
        with self._lock:
            self._begin("BEGIN IMMEDIATE", doing)
            try:
                result = fn(self._conn)
                self._conn.execute("COMMIT")
            except BaseException as err:
                if self._conn.in_transaction:
                    self._conn.execute("ROLLBACK")
                if isinstance(err, sqlite3.Error):
                    raise translate(err, self.path, doing, self.patience) from err
                raise
            return result

    def read(self, fn: Callable[[sqlite3.Connection], T], doing: str = "reading") -> T:
        """Run ``fn`` in one read transaction, so that several queries see one snapshot."""
        with self._lock:
            deadline = time.monotonic() + self.patience
            while True:
                self._begin("BEGIN", doing)
                try:
                    result = fn(self._conn)
                    self._conn.execute("COMMIT")
                    return result
                except sqlite3.Error as err:
                    if self._conn.in_transaction:
                        self._conn.execute("ROLLBACK")
                    if _is_busy(err) and time.monotonic() < deadline:
                        time.sleep(0.01)
                        continue
                    raise translate(err, self.path, doing, self.patience) from err
                except BaseException:
                    if self._conn.in_transaction:
                        self._conn.execute("ROLLBACK")
                    raise

    def _begin(self, statement: str, doing: str) -> None:
        deadline = time.monotonic() + self.patience
        delay = 0.005
        while True:
            try:
                self._conn.execute(statement)
                return
            except sqlite3.Error as err:
                if _is_busy(err) and time.monotonic() < deadline:
                    time.sleep(delay)
                    delay = min(delay * 2, 0.2)
                    continue
                raise translate(err, self.path, doing, self.patience) from err

    # -- schema -------------------------------------------------------------------------------

    @property
    def schema_version(self) -> int:
        return self.read(lambda c: int(c.execute("PRAGMA user_version").fetchone()[0]))

    def migrate(self, migrations: tuple[Migration, ...] = MIGRATIONS, target: int | None = None) -> int:
        """Bring the schema up to ``target`` (default: the latest), one transaction per step, and
        return the version reached. The version is re-read inside each transaction, so two
        programs opening an old file at once do not both migrate it."""
        goal = migrations[-1].version if target is None else target
        for step in migrations:
            if step.version > goal:
                break

            def apply(conn: sqlite3.Connection, step: Migration = step) -> None:
                current = int(conn.execute("PRAGMA user_version").fetchone()[0])
                if current >= step.version:
                    return
                if current != step.version - 1:
                    raise StoreError(f"{self.path}: schema {current} cannot be migrated by step {step.version}")
                for statement in step.statements():
                    conn.execute(statement)
                conn.execute(
                    "INSERT INTO migrations (version, name, applied) VALUES (?, ?, ?)",
                    (step.version, step.name, utc_now()),
                )
                conn.execute(f"PRAGMA user_version = {int(step.version)}")

            try:
                self.write(apply, doing=f"migrating (step {step.version}, {step.name})")
            except StoreError as err:
                raise StoreError(
                    f"{self.path}: migration to schema {step.version} ({step.name}) failed, "
                    f"the database stays at the previous version: {err}"
                ) from err
        return self.schema_version

    # -- maintenance ------------------------------------------------------------------------

    def integrity_problems(self) -> list[str]:
        """``PRAGMA integrity_check`` and ``foreign_key_check``: an empty list means healthy."""

        def run(conn: sqlite3.Connection) -> list[str]:
            rows = [str(r[0]) for r in conn.execute("PRAGMA integrity_check")]
            problems = [] if rows == ["ok"] else rows
            for table, rowid, parent, _ in conn.execute("PRAGMA foreign_key_check"):
                problems.append(f"{table} row {rowid} points to a missing {parent} row")
            return problems

        return self.read(run, doing="checking")

    def backup(self, out: str | os.PathLike[str]) -> Path:
        """Copy the live database to ``out`` with SQLite's online backup API (safe while others
        write), check the copy, then move it into place, so ``out`` is whole or absent."""
        target = Path(out)
        if target.exists():
            raise StoreError(f"{target} already exists; choose a new name for the backup")
        folder = target.parent if str(target.parent) else Path(".")
        fd, tmp_name = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=folder)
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
            _place(tmp, target)
        except sqlite3.Error as err:
            raise translate(err, target, "backing up to") from err
        except FileExistsError:
            raise StoreError(f"{target} already exists; choose a new name for the backup") from None
        finally:
            for leftover in (tmp, Path(f"{tmp}-wal"), Path(f"{tmp}-shm")):
                leftover.unlink(missing_ok=True)
        return target

    def close(self) -> None:
        with self._lock:
            self._conn.close()

    @contextmanager
    def raw(self) -> Iterator[sqlite3.Connection]:
        """The bare connection, for tests and the benchmark only."""
        with self._lock:
            yield self._conn


# ------------------------------------------------------------------------------------ helpers


def utc_now() -> str:
    """UTC time in ISO 8601 with milliseconds, the one time format of the database."""
    now = time.time()
    return time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(now)) + f".{int(now * 1000) % 1000:03d}Z"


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
                if _writable_reason(path) is None:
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


def _writable_reason(path: Path) -> str | None:
    """Why fapreview could not write ``path`` (None if it can): the file, its -wal/-shm companions
    and, when those do not exist yet, the folder that must hold them."""
    if not os.access(path, os.W_OK):
        return f"{path} is read-only"
    for suffix in ("-wal", "-shm"):
        side = path.with_name(path.name + suffix)
        if side.exists():
            if not os.access(side, os.W_OK):
                return f"{side} is read-only"
        elif not os.access(path.parent, os.W_OK | os.X_OK):
            return f"the folder {path.parent} is read-only (SQLite keeps {side.name} there)"
    return None


def _require_writable(path: Path) -> None:
    reason = _writable_reason(path)
    if reason:
        raise ReadOnlyStoreError(
            f"{reason}: fapreview needs to write to {path.name} for this; reading commands "
            "(review list, review show, export, db check) still work, or copy it somewhere writable"
        )


def _place(tmp: Path, target: Path) -> None:
    """Give the finished file ``tmp`` its name ``target`` without ever replacing an existing file:
    a hard link fails if the name is taken; where links are not supported, rename after a check."""
    try:
        os.link(tmp, target)
    except FileExistsError:
        raise
    except OSError:
        if target.exists():
            raise FileExistsError(target) from None
        os.rename(tmp, target)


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
            _place(tmp, path)
        except FileExistsError:
            pass  # someone else created it first: use theirs
    except sqlite3.Error as err:
        raise translate(err, path, "creating") from err
    finally:
        for leftover in (tmp, Path(f"{tmp}-wal"), Path(f"{tmp}-shm")):
            leftover.unlink(missing_ok=True)
