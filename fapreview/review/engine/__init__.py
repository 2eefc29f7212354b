"""What the store needs from a database, one module per engine, chosen by what the user names
(:mod:`.location`): a path opens an SQLite file (:mod:`.sqlite`, the embedded default: one file,
nothing to set up), a ``postgresql://`` URL a server (:mod:`.postgresql`, for a panel on several
machines). Both give the same :class:`~.base.Engine` API, run the same review SQL (with what the
engines say differently in :mod:`.dialect`) and the same migrations.

psycopg is imported only when a URL is opened, so the SQLite path pays nothing for it; SQLite's
engine (the standard library's) is imported with the store.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..db import PATIENCE
from .base import Engine
from .location import parse
from .sqlite import Database as SqliteDatabase


def open_database(target: str | os.PathLike[str], *, readonly: bool = False,
                  patience: float = PATIENCE) -> Engine:
    """The engine for ``target``: a path (SQLite) or a ``postgresql://`` URL (a server)."""
    where = parse(target)
    if isinstance(where, Path):
        return SqliteDatabase.open(where, readonly=readonly, patience=patience)
    from .postgresql import Database as ServerDatabase
    return ServerDatabase.open(where, readonly=readonly, patience=patience)
