"""Hearing other machines' commits on PostgreSQL: a second connection that ``LISTEN``s on the
channel the store's triggers ``NOTIFY`` on (a new verdict, a new candidate), read without blocking.

:meth:`Listener.version` only drains what has already arrived on the socket (no round trip), so a
GUI may call it on a timer; :meth:`Listener.wait` blocks up to a timeout, for a worker thread.
Notifications sent by this store's own connection are not counted, as SQLite's ``data_version``
ignores a connection's own writes. When the listening connection is lost, the next call opens a
new one and counts one change (what was said meanwhile was not heard).
"""

from __future__ import annotations

import select
import threading
import time
from collections.abc import Callable

import psycopg

from .dialect import CHANNEL


class Listener:
    """Counts notifications from other connections; opened on first use."""

    def __init__(self, connect: Callable[[], psycopg.Connection], own_pids: Callable[[], set[int]]) -> None:
        self._connect = connect
        self._own_pids = own_pids
        self._conn: psycopg.Connection | None = None
        self._count = 0
        self._lock = threading.Lock()

    def version(self) -> int:
        """The number of changes heard so far; never blocks for longer than a local read."""
        with self._lock:
            self._drain(0.0)
            return self._count

    def wait(self, timeout: float, since: int) -> bool:
        """Wait up to ``timeout`` seconds until :meth:`version` differs from ``since``. The lock is
        not held while waiting, so :meth:`version` stays instant for another thread."""
        deadline = time.monotonic() + timeout
        while True:
            with self._lock:
                self._drain(0.0)
                if self._count != since:
                    return True
                fileno = None if self._conn is None or self._conn.closed else self._conn.fileno()
            left = deadline - time.monotonic()
            if left <= 0:
                return False
            try:
                if fileno is None:
                    time.sleep(min(left, 0.25))
                else:
                    select.select([fileno], [], [], min(left, 0.25))
            except (OSError, ValueError):  # closed meanwhile by another thread
                time.sleep(0.01)

    def _drain(self, timeout: float) -> None:
        """Count what has arrived (waiting up to ``timeout`` seconds for it)."""
        if (self._conn is None or self._conn.closed) and not self._open():
            return
        assert self._conn is not None
        own = self._own_pids()
        try:
            for note in self._conn.notifies(timeout=timeout):
                if note.pid not in own:
                    self._count += 1
        except psycopg.Error:  # the server went away: listen again next time
            self._drop()

    def _open(self) -> bool:
        """Listen on a new connection; a reconnection counts as a change (notifications sent while
        nobody listened are lost). False while the server cannot be reached."""
        try:
            conn = self._connect()
            conn.execute(f"LISTEN {CHANNEL}")
        except psycopg.Error:
            return False
        if self._conn is not None:
            self._count += 1
        self._conn = conn
        return True

    def _drop(self) -> None:
        # the closed object stays, so that the next _open knows it reconnects
        close_quietly(self._conn)

    def close(self) -> None:
        with self._lock:
            if self._conn is not None:
                self._conn.close()
                self._conn = None


def close_quietly(conn: psycopg.Connection | None) -> None:
    """Close a connection that may already be dead."""
    if conn is not None:
        try:
            conn.close()
        except psycopg.Error:
            pass
