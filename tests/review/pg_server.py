"""A throwaway PostgreSQL server for the store's tests and benchmark: Debian's ``postgresql``
binaries (``/usr/lib/postgresql/NN/bin``, NN found at run time), a cluster made by ``initdb`` in a
temporary folder, serving only on a Unix socket in that folder (no TCP port to collide with), run
as an unprivileged user (``initdb`` refuses root: as root the ``postgres`` system user runs it),
stopped and removed at the end.

Not a test itself; ``conftest.py`` starts one per session and ``tools/bench_store.py`` one per run.
Every role logs in without a password over the socket (``-A trust``), which is what tests of
row-level security want (connect as each reviewer's role), except the roles named in
``password_roles``, which must give a password (scram-sha-256), to test ``~/.pgpass``.
"""

from __future__ import annotations

import itertools
import os
import pwd
import re
import shutil
import subprocess
import tempfile
from collections.abc import Sequence
from pathlib import Path
from urllib.parse import quote

ADMIN = "fapadmin"
#: The database the test session's ``init-server`` prepares, which each test's database copies.
TEMPLATE = "fapreview_template"
#: A role that must give a password (scram-sha-256), for the tests of ~/.pgpass and $PGPASSWORD.
PASSWORD_ROLE = "pwuser"


def find_bin() -> Path:
    """The newest ``/usr/lib/postgresql/NN/bin`` that holds initdb (Debian 12: 15, Debian 13: 17)."""
    found = []
    for folder in Path("/usr/lib/postgresql").glob("*/bin"):
        if (folder / "initdb").is_file() and re.fullmatch(r"\d+", folder.parent.name):
            found.append((int(folder.parent.name), folder))
    if not found:
        raise RuntimeError("PostgreSQL's server is not installed (/usr/lib/postgresql/NN/bin/initdb); "
                           "bash tools/setup.sh installs Debian's postgresql package")
    return max(found)[1]


class Server:
    """One throwaway cluster: :meth:`start`, :meth:`url`, :meth:`stop`, :meth:`remove`."""

    def __init__(self, settings: Sequence[str] = ("fsync=off",), password_roles: Sequence[str] = ()) -> None:
        self.bin = find_bin()
        self.version = int(self.bin.parent.name)
        self.user = "postgres" if os.geteuid() == 0 else None
        self.folder = Path(tempfile.mkdtemp(prefix="fapreview-pg-", dir="/tmp"))
        self.data = self.folder / "data"
        self.settings = tuple(settings)
        self.log = self.folder / "server.log"
        if self.user:
            entry = pwd.getpwnam(self.user)
            os.chown(self.folder, entry.pw_uid, entry.pw_gid)
        self.folder.chmod(0o755)  # clients of any user reach the socket
        self._run("initdb", "-D", str(self.data), "-A", "trust", "-U", ADMIN, "--no-sync",
                  "-E", "UTF8", "--locale=C.UTF-8" if _has_c_utf8() else "--locale=C")
        if password_roles:
            hba = self.data / "pg_hba.conf"
            lines = "".join(f"local all {quote_role(r)} scram-sha-256\n" for r in password_roles)
            hba.write_text(lines + hba.read_text())

    def _run(self, tool: str, *args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        command = [str(self.bin / tool), *args]
        if self.user:
            command = ["runuser", "-u", self.user, "--", *command]
        done = subprocess.run(command, capture_output=True, text=True, timeout=120)
        if check and done.returncode != 0:
            raise RuntimeError(f"{tool} failed ({done.returncode}): {done.stderr.strip() or done.stdout.strip()}"
                               + (f"\n{self.log.read_text()[-2000:]}" if self.log.exists() else ""))
        return done

    def start(self) -> None:
        options = f"-k {self.folder} -c listen_addresses='' " + " ".join(f"-c {s}" for s in self.settings)
        self._run("pg_ctl", "-D", str(self.data), "-l", str(self.log), "-o", options, "-w", "-t", "60", "start")

    def stop(self, mode: str = "fast") -> None:
        self._run("pg_ctl", "-D", str(self.data), "-m", mode, "-w", "stop", check=False)

    def remove(self) -> None:
        self.stop("immediate")
        shutil.rmtree(self.folder, ignore_errors=True)

    def url(self, database: str = "postgres", role: str = ADMIN) -> str:
        """A libpq URL for ``role`` on ``database`` through the socket."""
        return (f"postgresql://{quote(role, safe='')}@/{quote(database, safe='')}"
                f"?host={quote(str(self.folder), safe='')}")

    def admin(self, database: str = "postgres"):
        """An autocommit psycopg connection as the cluster's superuser."""
        import psycopg
        return psycopg.connect(self.url(database), autocommit=True)

    def create_database(self, name: str, template: str | None = None) -> str:
        """A new database (a copy of ``template`` if given); its admin URL."""
        from psycopg import sql
        with self.admin() as conn:
            statement = sql.SQL("CREATE DATABASE {}").format(sql.Identifier(name))
            if template:
                statement += sql.SQL(" TEMPLATE {} STRATEGY FILE_COPY" if self.version >= 15 else
                                     " TEMPLATE {}").format(sql.Identifier(template))
            conn.execute(statement)
        return self.url(name)

    def drop_database(self, name: str) -> None:
        from psycopg import sql
        with self.admin() as conn:
            conn.execute(sql.SQL("DROP DATABASE IF EXISTS {} WITH (FORCE)").format(sql.Identifier(name)))


def quote_role(name: str) -> str:
    return '"' + name.replace('"', '""') + '"'


def _has_c_utf8() -> bool:
    done = subprocess.run(["locale", "-a"], capture_output=True, text=True)
    return any(line.lower() in ("c.utf8", "c.utf-8") for line in done.stdout.splitlines())


class Panel:
    """The test session's server: fresh databases copied from the prepared template."""

    def __init__(self, server: Server) -> None:
        self.server = server
        self._names = itertools.count()

    def new_database(self, template: str | None = TEMPLATE) -> str:
        """A new database (a prepared review store unless ``template`` is None); its name."""
        name = f"t{os.getpid()}_{next(self._names)}"
        self.server.create_database(name, template)
        return name

    def url(self, database: str, role: str | None = None) -> str:
        return self.server.url(database) if role is None else self.server.url(database, role)
