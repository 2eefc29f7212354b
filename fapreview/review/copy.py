"""A whole review copied from one store to another, either engine to either (``fapreview db copy
SRC DST``; ``db backup`` of a server), and proved: the same row counts and the same digest of what
the review says (every request's result, the verdict log, the export) on both sides.

Rows keep their ids, so the copy exports the very same bytes. The source is read in one snapshot
and the target written in one transaction, into a target that holds nothing yet (a new SQLite
file, built beside its name and linked into place only once verified; or a server database that
``fapreview db init-server`` prepared and nobody wrote to). The tallies and current verdicts are
rebuilt by the target's own triggers as the verdicts arrive in id order.
"""

from __future__ import annotations

import hashlib
import os
import secrets
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..core.datafile import dumps
from ..core.jsonio import result_to_dict
from ..core.library import profile_to_dict
from .engine.base import Tx
from .engine.location import parse
from .engine.sqlite import Database as SqliteDatabase
from .engine.sqlite_file import check_new_file, place, remove_leftovers
from .errors import ExportError, StoreError, StoreRightsError
from .export import build_export
from .policies import parse_policy
from .store import TABLES, Store
from .study import rows as study_rows
from .study.rows import COPIED_COLUMNS as STUDY_COLUMNS

#: The columns of each table a copy carries (the derived tables are rebuilt by triggers).
COLUMNS: Mapping[str, str] = MappingProxyType({
    "reviewers": "id, name, created",
    "requests": "id, created, created_by, term, activation, evaluation, pair_a1, pair_a2, options,"
                " lexicon_sha256, library_sha256, request, context",
    "candidates": "id, request_id, key, name, pair_a1, pair_a2, k, l, faps, trace, provenance, n_samples,"
                  " revision_id",
    "samples": "id, candidate_id, idx, seed, fap_values",
    "verdicts": "id, reviewer_id, candidate_id, sample_id, action, verdict, comment, seconds, created,"
                " supersedes, undoes, uuid",
    "renders": "id, sample_id, digest, owner, view, width, height, head, png, created",
    # after their candidates, which the copy brings along (the trigger then makes none)
    "revisions": "id, reviewer_id, parent_id, root_id, sample_id, created, reason, correction,"
                 " changes, faps, trace, provenance, seed, sigma_divisor, samples, uuid",
    "profile_revisions": "id, reviewer_id, created, parent_name, parent, faps, reason, correction,"
                         " changes, uuid",
    "lead_views": "id, reviewer_id, shown, created, uuid",
    **STUDY_COLUMNS,
    "rule_sets": "id, name, digest, body, created, created_by",
})
assert tuple(COLUMNS) == TABLES


@dataclass(frozen=True)
class CopyReport:
    """What was copied where: rows per table, and the digest both sides gave."""

    source: str
    target: str
    counts: Mapping[str, int]
    digest: str


def review_digest(store: Store) -> str:
    """SHA-256 of what the review says: every request's result, the verdict log, every
    candidate's lineage, the corrected library profiles, the studies with their answers and the
    export under the default policy (or that nothing is approved), in canonical JSON and bytes."""
    digest = hashlib.sha256()
    for request_id in sorted({row.request_id for row in store.candidates()}):
        digest.update(dumps(result_to_dict(store.result(request_id)), None).encode())
    digest.update(dumps([asdict(v) for v in store.history()], None).encode())
    chains = store.lineages(row.id for row in store.candidates())
    digest.update(dumps([[asdict(step) for step in chains[i]] for i in sorted(chains)], None).encode())
    digest.update(dumps([[r.id, r.reviewer, r.created, r.uuid, profile_to_dict(r.profile)]
                         for r in store.corrected_profiles()], None).encode())
    digest.update(dumps(store.db.read(study_rows.everything), None).encode())  # studies, answers
    digest.update(dumps([[r.id, r.name, r.digest, r.created, r.created_by, r.rule_set.to_dict()]
                         for r in store.rule_sets()], None).encode())
    try:
        files = build_export(store, parse_policy(None)).contents
    except ExportError:
        files = {"(nothing approved)": b""}
    for name in sorted(files):
        digest.update(name.encode() + b"\0" + hashlib.sha256(files[name]).digest())
    return digest.hexdigest()


def backup(store: Store, out: str | os.PathLike[str]) -> Path:
    """An online copy of the review in ``store`` as a new SQLite file at ``out``, whole or absent:
    SQLite's backup API for a file, a verified copy (:func:`copy_review`) of a server's snapshot."""
    if isinstance(store.db, SqliteDatabase) and store.viewer is None:
        return store.db.backup(out)  # a reviewer's copy is refused by copy_review, below
    if Path(out).exists():
        raise StoreError(f"{out} already exists; choose a new name for the backup")
    check_new_file(Path(out), "the backup")
    return Path(copy_review(store, out).target)


def copy_review(source: Store, target: str | os.PathLike[str]) -> CopyReport:
    """Copy everything in ``source`` into the empty ``target`` (a new SQLite path or a prepared
    server URL) and verify it; a :class:`StoreError` says why not, leaving no new file behind.
    A whole review is the lead's to copy: a reviewer's role, which reads only what its reviewer
    may see, is refused."""
    if not source.rights.reads_all or source.viewer is not None:
        who = f"the role {source.role}" if source.role else "this store"
        raise StoreRightsError(f"{source.location}: a copy of the whole review is the lead's or "
                               f"the owner's to make; {who} reads only what {source.viewer} "
                               "may see")
    rows = source.db.read(_read_all, doing="copying")
    return copy_rows(rows, target, lambda dest, counts: _verified(source, dest, counts))


Verify = Callable[[Store, dict[str, int]], CopyReport]


def copy_rows(rows: Mapping[str, list[Any]], target: str | os.PathLike[str],
              verify: Verify) -> CopyReport:
    """Write the rows of every table (:data:`COLUMNS`) into the empty ``target``, then
    ``verify(dest, counts)``; a new file is linked into place only once verified."""
    counts = {table: len(found) for table, found in rows.items()}
    where = parse(target)
    if isinstance(where, Path):
        return _copy_to_file(rows, counts, where, verify)
    with Store.open(str(where)) as dest:
        _require_empty(dest)
        dest.db.write(lambda tx: _write_all(tx, rows), doing="copying into")
        return verify(dest, counts)


def _read_all(tx: Tx) -> dict[str, list[Any]]:
    # by id (study_panel, which has none, by its first column)
    return {table: tx.execute(f"SELECT {columns} FROM {table} ORDER BY {columns.split(',')[0]}").fetchall()
            for table, columns in COLUMNS.items()}


def _write_all(tx: Tx, rows: Mapping[str, list[Any]]) -> None:
    """Every row into the empty target, in one transaction. On a server the owner, who inserts
    no verdict or answer (row-level security is forced on it), lifts that for this transaction
    alone: the rows keep their reviewers."""
    forced = tx.dialect.forced_tables(tx)
    for table in forced:
        tx.execute(f"ALTER TABLE {table} NO FORCE ROW LEVEL SECURITY")
    for table, columns in COLUMNS.items():
        if rows[table]:
            marks = ", ".join("?" * len(columns.split(",")))
            tx.executemany(f"INSERT INTO {table} ({columns}) VALUES ({marks})", rows[table])
            follow = tx.dialect.follow_ids(table) if columns.startswith("id,") else None
            if follow:
                tx.execute(follow)
    for table in forced:
        tx.execute(f"ALTER TABLE {table} FORCE ROW LEVEL SECURITY")


def _copy_to_file(rows: Mapping[str, list[Any]], counts: dict[str, int], path: Path,
                  verify: Verify) -> CopyReport:
    if path.exists():
        raise StoreError(f"{path} already exists; choose a new name for the copy")
    check_new_file(path, "the copy")
    tmp = path.with_name(f".{path.name}.copy-{secrets.token_hex(4)}")
    try:
        with Store.open(tmp) as dest:
            dest.db.write(lambda tx: _write_all(tx, rows), doing="copying into")
            report = verify(dest, counts)
        try:
            place(tmp, path)
        except FileExistsError:
            raise StoreError(f"{path} already exists; choose a new name for the copy") from None
    finally:
        remove_leftovers(tmp)
    return CopyReport(report.source, str(path), report.counts, report.digest)


def _require_empty(dest: Store) -> None:
    held = {t: n for t, n in dest.check().counts.items() if n}
    if held:
        listed = ", ".join(f"{n} {t}" for t, n in held.items())
        raise StoreError(f"{dest.location} is not empty ({listed}); copy into a new database: "
                         "`fapreview db init-server URL`, then `fapreview db copy`, then `db grant`")


def _verified(source: Store, dest: Store, counts: dict[str, int]) -> CopyReport:
    checked = dest.check()
    got = dict(checked.counts)
    if checked.problems:
        raise StoreError(f"the copy in {dest.location} fails its check ({checked.problems[0]}); do "
                         "not use it")
    if got != counts:
        raise StoreError(f"the copy in {dest.location} does not hold what {source.location} holds "
                         f"(rows {got} instead of {counts}); do not use it")
    mine, theirs = review_digest(source), review_digest(dest)
    if mine != theirs:
        raise StoreError(f"the copy in {dest.location} does not read as {source.location} does "
                         f"(digest {theirs[:12]} instead of {mine[:12]}); do not use it")
    return CopyReport(source.location, dest.location, MappingProxyType(counts), mine)
