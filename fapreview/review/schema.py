"""The review schema as a numbered list of SQL migrations shipped with the package
(``migrations/NNNN_name.sql``), one set for every engine: each script is written once and rendered
for SQLite or PostgreSQL by :mod:`fapreview.review.engine.dialect` (``migrations/README.md`` says how
to write one). A database records the version it has reached, older ones are brought up step by
step and newer ones refused."""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources
from typing import TYPE_CHECKING

from .db import utc_now
from .errors import SchemaTooNewError, StoreError

if TYPE_CHECKING:
    from .engine.base import Tx


@dataclass(frozen=True)
class Migration:
    """One step of the schema: ``migrations/NNNN_name.sql`` brings version NNNN-1 to NNNN."""

    version: int
    name: str
    sql: str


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


#: The step that brought the panel's rules (``migrations/0007_panel_rules.sql``): the directives of
#: every step from it on render as :meth:`~.engine.dialect.Dialect.render` says for ``strict``.
RULES_STEP = "panel_rules"


def strict(step: Migration, migrations: tuple[Migration, ...] = MIGRATIONS) -> bool:
    """Whether ``step`` comes at or after the panel's rules among ``migrations`` (found by name,
    so that renumbering the steps changes nothing)."""
    first = next((m.version for m in migrations if m.name == RULES_STEP), None)
    return first is not None and step.version >= first


def record_step(tx: Tx, step: Migration) -> None:
    """Note in the ``migrations`` table that ``step`` was applied, inside its transaction."""
    tx.execute("INSERT INTO migrations (version, name, applied) VALUES (?, ?, ?)",
               (step.version, step.name, utc_now()))


_APPEND_ONLY = re.compile(r"^--\s*@append-only\s+(\w+)\s+by\s", re.MULTILINE)


def append_only_tables(migrations: tuple[Migration, ...] = MIGRATIONS) -> tuple[str, ...]:
    """The tables the migrations declare append-only (``-- @append-only TABLE by COLUMN``), whose
    triggers ``fapreview db check`` looks for."""
    return tuple(dict.fromkeys(t for m in migrations for t in _APPEND_ONLY.findall(m.sql)))


def too_new(location: object, version: int, what: str = "file") -> SchemaTooNewError:
    return SchemaTooNewError(
        f"{location} has schema version {version}, newer than this fapreview understands "
        f"(up to {LATEST_VERSION}); upgrade fapreview to use it. The {what} was not changed"
    )
