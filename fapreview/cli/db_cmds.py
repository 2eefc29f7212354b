"""``fapreview db ...``: the review database itself. On a file or a server alike: ``check``,
``backup`` (a new SQLite file), ``path`` and ``copy SRC DST`` (either engine to either, verified);
on a server only: ``init-server URL`` (schema, roles, row-level security) and ``grant NAME
[--lead]`` (a reviewer's role). An SQLite path given to these two gets a one-line explanation."""

from __future__ import annotations

import argparse
import getpass
import os
from pathlib import Path

from ..core.errors import FapreviewError
from ..review.copy import backup
from ..review.db import default_target
from ..review.engine.sqlite_check import advice, file_damage
from ..review.errors import DamagedStoreError
from ..review.store import Store


#: Who is reviewing, when --reviewer is not given.
REVIEWER_ENV = "FAPREVIEW_REVIEWER"


def db_target(args: argparse.Namespace) -> str | Path:
    """``--db`` as given (a path or a URL), else the default (``$FAPREVIEW_DB`` or the file)."""
    return args.db if getattr(args, "db", None) else default_target()


def open_store(args: argparse.Namespace, readonly: bool = False) -> Store:
    """The store ``--db`` names (or the default), as every store command opens it."""
    return Store.open(db_target(args), readonly=readonly)


def named_reviewer(args: argparse.Namespace) -> str | None:
    """``--reviewer``, else ``$FAPREVIEW_REVIEWER``, else None. An empty ``--reviewer`` is
    refused: it would name somebody else without a word."""
    given = getattr(args, "reviewer", None)
    if given is not None and not given.strip():
        raise FapreviewError("--reviewer is empty: give the name every verdict is recorded under")
    return given or os.environ.get(REVIEWER_ENV) or None


def reviewer(args: argparse.Namespace, store: Store | None = None) -> str:
    """Who records: :func:`named_reviewer`, else on a server the connecting role (whose name is
    the only one it records under), else the login name."""
    name = named_reviewer(args) or (store.role if store is not None else None)
    if not name:
        try:
            name = getpass.getuser()
        except (KeyError, OSError):
            raise FapreviewError(f"who is reviewing? pass --reviewer NAME or set ${REVIEWER_ENV}") from None
    return name


def register(sub: argparse._SubParsersAction, common: argparse.ArgumentParser) -> None:
    db = sub.add_parser("db", help="the review database: check, backup, copy, path; a server's "
                                   "init-server and grant")
    dsub = db.add_subparsers(dest="db_command", metavar="ACTION", required=True)
    p = dsub.add_parser("check", parents=[common], help="integrity, foreign keys and schema version")
    p.set_defaults(func=cmd_check)
    p = dsub.add_parser("backup", parents=[common],
                        help="an online copy as a new SQLite file (safe while others write)")
    p.add_argument("out", metavar="OUT", help="the new file to write")
    p.set_defaults(func=cmd_backup)
    p = dsub.add_parser("path", parents=[common], help="print where the database is")
    p.set_defaults(func=cmd_path)
    p = dsub.add_parser("copy", help="copy a whole review between a file and a server, verified")
    p.add_argument("source", metavar="SRC", help="an SQLite file or a postgresql:// URL")
    p.add_argument("dest", metavar="DST", help="a new SQLite file, or an empty database that "
                                               "`db init-server` prepared")
    p.add_argument("--salvage", action="store_true",
                   help="SRC is a damaged SQLite file: copy every row that can still be read")
    p.set_defaults(func=cmd_copy)
    p = dsub.add_parser("init-server", help="make an empty PostgreSQL database a review store "
                                            "(schema, roles, row-level security; idempotent)")
    p.add_argument("url", metavar="URL", help="postgresql://OWNER@HOST:PORT/DATABASE")
    p.set_defaults(func=cmd_init_server)
    p = dsub.add_parser("grant", parents=[common], help="add a reviewer (a server role) to the panel")
    p.add_argument("name", metavar="NAME", help="the reviewer's name, which is their role's")
    p.add_argument("--lead", action="store_true", help="also a lead: may add requests")
    p.set_defaults(func=cmd_grant)


def cmd_check(args: argparse.Namespace) -> int:
    target = db_target(args)
    try:
        with Store.open(target, readonly=True) as store:
            report = store.check()
    except DamagedStoreError:  # SQLite cannot even read its schema: look at the file alone
        return _damaged(Path(target), *file_damage(Path(target)))
    counts = ", ".join(f"{v} {k}" for k, v in report.counts.items())
    print(f"{report.location}: schema version {report.schema_version} "
          f"(this fapreview: {report.latest_version})")
    for note in report.notes:
        print(f"note: {note}")
    if report.problems:
        print(f"integrity: {len(report.problems)} problems")
        for problem in report.problems[:20]:
            print(f"  {problem}")
        if len(report.problems) > 20:
            print(f"  ... and {len(report.problems) - 20} more")
        if report.damaged and store.engine == "sqlite":
            print(f"what to do: {advice(report.location)}")
        return 1
    print(f"integrity: ok; {counts}")
    return 0


def _damaged(path: Path, problems: list[str], tables: list[str]) -> int:
    print(f"{path}: damaged: SQLite cannot read its schema")
    print(f"integrity: {len(problems)} problems")
    for problem in problems[:20]:
        print(f"  {problem}")
    if tables:
        print(f"  tables that cannot be read whole: {', '.join(tables)}")
    print(f"what to do: {advice(str(path))}")
    return 1


def cmd_backup(args: argparse.Namespace) -> int:
    with Store.open(db_target(args), readonly=True) as store:
        out = backup(store, args.out)
    print(f"backed up {store.location} to {out}")
    return 0


def cmd_path(args: argparse.Namespace) -> int:
    print(db_target(args))
    return 0


def cmd_copy(args: argparse.Namespace) -> int:
    from ..review.copy import copy_review
    if args.salvage:
        return _salvage(args)
    with Store.open(args.source, readonly=True) as source:
        report = copy_review(source, args.dest)
    counts = ", ".join(f"{n} {t}" for t, n in report.counts.items())
    print(f"copied {report.source} to {report.target}: {counts}; both read the same "
          f"(digest {report.digest[:16]})")
    return 0


def _salvage(args: argparse.Namespace) -> int:
    from ..review.engine.location import is_url
    from ..review.salvage import salvage_review
    if is_url(args.source):
        raise FapreviewError("--salvage reads a damaged SQLite file; a server is not damaged "
                             "that way: copy it without --salvage")
    report = salvage_review(Path(args.source), args.dest)
    counts = ", ".join(f"{n} {t}" for t, n in report.copy.counts.items())
    lost = ", ".join(f"{n} {t}" for t, n in report.lost.items() if n) or "nothing"
    print(f"salvaged {args.source} into {report.copy.target}: {counts}; lost: {lost}"
          + (f"; {report.unlinked} verdicts no longer name the verdict they replaced"
             if report.unlinked else ""))
    return 0


def cmd_init_server(args: argparse.Namespace) -> int:
    from ..review.rights import init_server
    report = init_server(args.url)
    if report.version_before is None:
        state = f"created at schema {report.version}"
    elif report.version_before < report.version:
        state = f"migrated from schema {report.version_before} to {report.version}"
    else:
        state = f"already at schema {report.version}, nothing to do"
    roles = ", ".join(report.roles_created) or "none (fapreview_reviewer and fapreview_lead exist)"
    print(f"{report.location}: review store {state}; roles created: {roles}; the database is "
          "closed to PUBLIC")
    print(f"next, for each reviewer: fapreview db grant NAME [--lead] --db {report.location}")
    return 0


def cmd_grant(args: argparse.Namespace) -> int:
    from ..review.rights import grant
    report = grant(db_target(args), args.name, args.lead)
    what = "lead and reviewer" if report.lead else "reviewer"
    made = "new role" if report.created else "existing role"
    print(f"{report.name} is a {what} of {report.location} ({made} {report.name}, which the server "
          "holds to its own verdicts)")
    print(f"set a password with psql: \\password {report.name} (fapreview never handles one); "
          f"they connect with --db postgresql://{report.name}@HOST:PORT/DATABASE and keep the "
          "password in ~/.pgpass")
    return 0
