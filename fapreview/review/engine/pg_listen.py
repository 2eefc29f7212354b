"""Hearing other machines' commits on PostgreSQL: a second connection that ``LISTEN``s on the
channel the store's triggers ``NOTIFY`` on (a new verdict, a new candidate), read without blocking.

:meth:`Listener.version` only drains what has already arrived on the socket (no round trip), so a
GUI may call it on a timer; :meth:`Listener.wait` blocks up to a timeout, for a worker thread.
Notifications sent by this store's own connection are not counted, as SQLite's ``data_version``
ignores a connection's own writes. The first call listens at once (the store has just reached the
server); when the listening connection is lost later, a background thread listens again (at most
once a second, so that an unreachable server never blocks the caller) and counts one change, since
what was said meanwhile was not heard.
"""

from __future__ import annotations

import select
import threading
import time
from collections.abc import Callable

import psycopg

from ..errors import StoreError
from .dialect import CHANNEL

#: Seconds between two attempts to listen again after the connection was lost.
RETRY = 1.0


class Listener:
    """Counts notifications from other connections; listens from the first call on."""

    def __init__(self, connect: Callable[[], psycopg.Connection], own_pids: Callable[[], set[int]]) -> None:
        self._connect = connect
        self._own_pids = own_pids
        self._conn: psycopg.Connection | None = None
        self._count = 0
        self._started = False
        self._closed = False
        self._retrying: threading.Thread | None = None
        self._last_try = 0.0
        self._lock = threading.Lock()

    def version(self) -> int:
        """The number of changes heard so far; never waits for the network."""
        with self._lock:
            self._drain()
            return self._count

    def wait(self, timeout: float, since: int) -> bool:
        """Wait up to ``timeout`` seconds until :meth:`version` differs from ``since``. The lock is
        not held while waiting, so :meth:`version` stays instant for another thread."""
        deadline = time.monotonic() + timeout
        while True:
            with self._lock:
                self._drain()
                if self._count != since:
                    return True
                fileno = None if self._conn is None or self._conn.closed else self._conn.fileno()
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            try:
                if fileno is None:
                    time.sleep(min(left, 0.05))
                else:
                    select.select([fileno], [], [], min(left, 0.25))
            except (OSError, ValueError):  # closed meanwhile by another thread
                time.sleep(0.01)

    def _drain(self) -> None:
        """Count what has arrived (under the lock); listen first, or again, if need be."""
        if not self._started:
            self._started = True
            try:
                self._conn = self._listening()
            except (psycopg.Error, StoreError):  # unreachable: a thread tries again
                self._conn = None
        if self._conn is None or self._conn.closed:
            self._listen_again_later()
            return
        own = self._own_pids()
        try:
            for note in self._conn.notifies(timeout=0.0):
                if note.pid not in own:
                    self._count += 1
        except psycopg.Error:  # the server went away
            close_quietly(self._conn)
            self._listen_again_later()

    def _listening(self) -> psycopg.Connection:
        conn = self._connect()
        conn.execute(f"LISTEN {CHANNEL}")
        return conn

    def _listen_again_later(self) -> None:
        if self._closed or (self._retrying is not None and self._retrying.is_alive()):
            return
        if time.monotonic() - self._last_try < RETRY:
            return
        self._last_try = time.monotonic()
        self._retrying = threading.Thread(target=self._listen_again, name="fapreview-listen",
                                          daemon=True)
        self._retrying.start()

    def _listen_again(self) -> None:
        try:
            conn = self._listening()
        except Exception:  # unreachable still: the next call tries again
            return
        with self._lock:
            if self._closed:
                close_quietly(conn)
                return
            self._conn = conn
            self._count += 1  # what was committed while nobody listened is a change

    def close(self) -> None:
        with self._lock:
            self._closed = True
            close_quietly(self._conn)
            self._conn = None


def close_quietly(conn: psycopg.Connection | None) -> None:
    """Close a connection that may already be dead."""
    if conn is not None:
        try:
            conn.close()
        except psycopg.Error:
            pass
