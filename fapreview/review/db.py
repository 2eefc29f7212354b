"""Where the review database lives, how long a write waits for another program, and the one time
format it records: what every engine under the store shares (``engine/``: SQLite and PostgreSQL)."""

from __future__ import annotations

import os
import time
from pathlib import Path

ENV_VAR = "FAPREVIEW_DB"
DEFAULT_NAME = "fapreview.sqlite3"
#: How long, in all, a write waits for another program before giving up with a clear message.
PATIENCE = 30.0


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


def default_target() -> str | Path:
    """What ``Store.open()`` opens without a target: ``$FAPREVIEW_DB`` as given when it is a
    ``postgresql://`` URL, else :func:`default_db_path`."""
    env = os.environ.get(ENV_VAR, "").strip()
    if env.lower().startswith(("postgresql://", "postgres://")):
        return env
    return default_db_path()


def utc_now() -> str:
    """UTC time in ISO 8601 with milliseconds, the one time format of the database."""
    now = time.time()
    return time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(now)) + f".{int(now * 1000) % 1000:03d}Z"
