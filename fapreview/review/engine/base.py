"""What every engine under the store shares: the transaction handle the review SQL runs on, and the
discipline of a transaction (all of it or none, a short wait and a retry when the engine says the
conflict is passing, one clear error otherwise). ``sqlite`` and ``postgresql`` add how they connect,
begin, commit and read their errors."""

from __future__ import annotations

import threading
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from ..db import PATIENCE
from ..errors import ReadOnlyStoreError, StoreError
from .dialect import Dialect

T = TypeVar("T")


class Tx:
    """One open transaction, as the review SQL sees it: ``execute`` and ``executemany`` take the
    store's SQL (``?`` placeholders) and give the driver's cursor; ``insert`` gives the new row's
    id. ``dialect`` renders what the engines say differently; ``sight`` is what the reader the
    store reads for may see (:class:`fapreview.review.sight.Sight`; None: everything)."""

    __slots__ = ("raw", "dialect", "location", "sight")

    def __init__(self, raw: Any, dialect: Dialect, location: str) -> None:
        self.raw = raw
        self.dialect = dialect
        #: Where the database is, for messages (a path, or a URL without a password).
        self.location = location
        self.sight: Any = None

    def execute(self, sql: str, args: Sequence[Any] = ()) -> Any:
        return self.raw.execute(self.dialect.sql(sql), args)

    def rows(self, sql: str, args: Sequence[Any] = ()) -> list[Any]:
        """Every row of a query, fetched at once: iterating a server's cursor row by row costs a
        Python call per row, which a listing of 10,000 candidates cannot afford."""
        rows: list[Any] = self.raw.execute(self.dialect.sql(sql), args).fetchall()
        return rows

    def executemany(self, sql: str, rows: Iterable[Sequence[Any]]) -> None:
        self.dialect.executemany(self.raw, self.dialect.sql(sql), rows)

    def insert(self, sql: str, args: Sequence[Any] = ()) -> int:
        """Run one ``INSERT`` and return the id the engine gave the new row."""
        return self.dialect.inserted_id(self.raw, self.dialect.sql(sql), args)

    def in_ids(self, column: str, ids: Sequence[int] | None) -> tuple[str, tuple[Any, ...]]:
        return self.dialect.in_ids(column, ids)


@dataclass(frozen=True)
class Rights:
    """Who a connection is by a server's rules (``migrations/0007``); a file has no roles
    (``role`` None), and its reader reads and writes everything."""

    role: str | None = None
    superuser: bool = False
    #: owns the review's tables: reads everything, records nothing (it is not a reviewer)
    owner: bool = False
    #: a member of fapreview_lead: reads everything, adds requests and studies
    lead: bool = False
    #: a member of fapreview_reviewer: records under its own name
    reviewer: bool = False

    @property
    def reads_all(self) -> bool:
        """Whether the server lets this connection read every verdict, tally and answer."""
        return self.role is None or self.superuser or self.owner or self.lead

    @property
    def judges(self) -> bool:
        """Whether this connection is a panel member's (a file's reader may be anyone)."""
        return self.role is None or self.lead or self.reviewer


class Engine(ABC):
    """One connection to a checked, current review database. Thread-safe by serialisation (a lock
    around every use), so a worker thread of the app may share it; each window or process should
    still open its own."""

    #: "sqlite" or "postgresql".
    engine: str
    dialect: Dialect
    #: The driver's error classes, which :meth:`translate` turns into a :class:`StoreError`.
    driver_errors: tuple[type[BaseException], ...]

    def __init__(self, location: str, path: Path | None, readonly: bool, patience: float = PATIENCE) -> None:
        self.location = location
        self.path = path
        self.readonly = readonly
        #: How long a write waits for another program before giving up with a clear message; an
        #: interactive window wants seconds, a batch script may wait the default.
        self.patience = patience
        self._lock = threading.RLock()

    def __repr__(self) -> str:
        return f"<fapreview {self.engine} review database {self.location}{' (read-only)' if self.readonly else ''}>"

    # -- transactions ---------------------------------------------------------------------------

    def write(self, fn: Callable[[Tx], T], doing: str = "writing to") -> T:
        """Run ``fn`` in one write transaction: all of it is stored or none; once this returns,
        it is committed."""
        if self.readonly:
            raise ReadOnlyStoreError(f"{self.location} was opened read-only; {doing} it is not possible")
        return self._transaction(fn, doing, write=True)

    def write_one(self, sql: str, args: Sequence[Any], doing: str = "writing to") -> Any:
        """Run one statement of the review SQL as a transaction of its own and return its first
        row (None if it gives none). The statement must be safe to run twice (the verdict's
        insert is, by its UUID): an engine may send it again after a lost connection. A server
        runs it in a single round trip."""
        return self.write(lambda tx: tx.execute(sql, args).fetchone(), doing)

    def read(self, fn: Callable[[Tx], T], doing: str = "reading") -> T:
        """Run ``fn`` in one read transaction, so that several queries see one snapshot."""
        return self._transaction(fn, doing, write=False)

    def _transaction(self, fn: Callable[[Tx], T], doing: str, write: bool) -> T:
        """``fn`` in one transaction, begun and run again while another program holds the
        database or a conflict clears by itself, until the patience runs out."""
        with self._lock:
            deadline = time.monotonic() + self.patience
            delay = 0.005
            while True:
                try:
                    result = fn(self.begin(write))
                    self._commit()
                    return result
                except self.driver_errors as err:
                    self._rollback()  # none open when begin itself failed: nothing to do
                    if self.passing(err) and time.monotonic() < deadline:
                        time.sleep(delay)
                        delay = min(delay * 2, 0.2)
                        continue
                    raise self.translate(err, doing) from err
                except BaseException:
                    self._rollback()
                    raise

    @abstractmethod
    def begin(self, write: bool) -> Tx:
        """Start a transaction (a write one takes the engine's write lock up front if it has one)."""

    @abstractmethod
    def _commit(self) -> None: ...

    @abstractmethod
    def _rollback(self) -> None:
        """Roll back the open transaction, if any, without raising."""

    @abstractmethod
    def passing(self, err: BaseException) -> bool:
        """The error is a conflict that clears by itself (a lock held, a serialisation failure):
        worth waiting for and running the whole transaction again."""

    @abstractmethod
    def translate(self, err: BaseException, doing: str) -> StoreError:
        """The driver's error as one line a reviewer can act on."""

    # -- what each engine answers -----------------------------------------------------------------

    @property
    @abstractmethod
    def schema_version(self) -> int: ...

    @property
    def role(self) -> str | None:
        """The server role this connection acts as (None for a file: rights are not a thing)."""
        return None

    @property
    def rights(self) -> Rights:
        """What the server's rules let this connection do (a file: everything)."""
        return Rights()

    @abstractmethod
    def data_version(self) -> int:
        """A number that changes whenever another connection has committed (this connection's own
        writes leave it alone); cheap, and never blocks."""

    def wait_for_change(self, timeout: float, since: int) -> bool:
        """Block up to ``timeout`` seconds until :meth:`data_version` differs from ``since``."""
        deadline = time.monotonic() + timeout
        while self.data_version() == since:
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            time.sleep(min(0.05, left))
        return True

    @abstractmethod
    def integrity_problems(self) -> list[str]:
        """What is wrong with the database as stored (empty: healthy)."""

    @abstractmethod
    def close(self) -> None: ...
