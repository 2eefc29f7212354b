"""The review schema as a numbered list of SQL migrations shipped with the package
(``migrations/NNNN_name.sql``), one set for every engine: a database records the version it has
reached, older ones are brought up step by step and newer ones refused."""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources

from .errors import StoreError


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
