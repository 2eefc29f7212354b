"""Where a review lives, as the user names it: a path (an SQLite file) or a ``postgresql://`` URL
(a server), told apart by the scheme alone.

Passwords never travel in a URL here: a URL that holds one (``user:secret@host`` or
``?password=``) is refused, since a URL ends up in shell history, in ``ps`` listings, in
``$FAPREVIEW_DB`` and in the app's recent files. The refusal shows the URL with the password
masked, and no message, exception or ``repr`` of the store ever holds it; libpq finds the password
in its usual places instead: ``~/.pgpass`` (or ``$PGPASSFILE``), ``$PGPASSWORD``, or a service file
(``?service=NAME``, ``~/.pg_service.conf``).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from ..errors import StoreError

_SCHEMES = ("postgresql://", "postgres://")
_USERINFO = re.compile(r"^(?P<scheme>postgres(?:ql)?://)(?P<userinfo>[^/?#]*)@", re.IGNORECASE)
_QUERY_PASSWORD = re.compile(r"(?P<key>(?:^|[?&])password=)(?P<value>[^&#]*)", re.IGNORECASE)
MASK = "***"


def is_url(target: str | os.PathLike[str]) -> bool:
    """Whether ``target`` names a PostgreSQL server (else it is the path of an SQLite file)."""
    return isinstance(target, str) and target.strip().lower().startswith(_SCHEMES)


def mask(url: str) -> str:
    """``url`` with any password replaced by ``***`` (user info and query alike)."""
    match = _USERINFO.match(url)
    if match and ":" in match["userinfo"]:
        user = match["userinfo"].split(":", 1)[0]
        url = f"{match['scheme']}{user}:{MASK}@" + url[match.end():]
    return _QUERY_PASSWORD.sub(lambda m: m["key"] + MASK, url)


def has_password(url: str) -> bool:
    match = _USERINFO.match(url)
    if match and ":" in match["userinfo"] and match["userinfo"].split(":", 1)[1]:
        return True
    return any(m["value"] for m in _QUERY_PASSWORD.finditer(url))


@dataclass(frozen=True)
class ServerUrl:
    """A checked ``postgresql://`` URL with no password in it; ``str()`` is safe to show."""

    url: str

    def __str__(self) -> str:
        return self.url

    def __repr__(self) -> str:
        return f"ServerUrl({self.url!r})"


#: A scheme, as a URL starts: ``postgresq://`` (a typo) is one, ``C:\\reviews`` is not.
_ANY_SCHEME = re.compile(r"^\s*(?P<scheme>[A-Za-z][A-Za-z0-9+.-]*):/", re.ASCII)
#: The keywords of a libpq connection string (``host=... dbname=...``), by which one is told
#: from a file's name: a keyword, ``=``, at the start or after a space.
LIBPQ_KEYWORDS = frozenset({
    "host", "hostaddr", "port", "dbname", "user", "password", "passfile", "service",
    "connect_timeout", "client_encoding", "options", "application_name", "sslmode",
    "sslcert", "sslkey", "sslrootcert", "sslpassword", "target_session_attrs", "krbsrvname",
    "gssencmode", "require_auth", "channel_binding", "keepalives", "load_balance_hosts"})
_KEYWORD = re.compile(r"(?:^|\s)(?P<key>[A-Za-z_]+)\s*=")
_PASSWORD_WORD = re.compile(r"password\s*=", re.IGNORECASE)
KNOWN_SCHEMES = ", ".join(_SCHEMES)


def connection_string_problem(text: str) -> str | None:
    """Why ``text`` (a ``--db`` that is not a ``postgresql://`` URL) cannot be the path of a
    review file, or None. A libpq keyword string, or anything holding ``password=``, is refused
    without repeating a character of it (it may hold a password); another scheme than
    postgresql is refused with the list of schemes, since the path it would be taken for
    (``./postgresq:/lena@host/panel``) would make folders and a new file instead."""
    if not text.strip():
        return ("the review database is named by an empty text: give an SQLite file's path or "
                f"a {_SCHEMES[0]}USER@HOST:PORT/DATABASE URL, or name none for the default")
    keys = {m["key"].lower() for m in _KEYWORD.finditer(text)}
    if _PASSWORD_WORD.search(text) or keys & LIBPQ_KEYWORDS:
        return ("the review database given looks like a PostgreSQL connection string "
                "(key=value settings"
                + (", with a password" if _PASSWORD_WORD.search(text) else "")
                + "), which fapreview does not take and does not repeat here: give the server as "
                f"{_SCHEMES[0]}USER@HOST:PORT/DATABASE and keep the password in ~/.pgpass "
                "(host:port:database:user:password, mode 0600) or $PGPASSWORD")
    scheme = _ANY_SCHEME.match(text)
    if scheme and scheme["scheme"].lower() + "://" in _SCHEMES:
        return (f"{scheme['scheme']}:/... is not a server's URL, which starts {_SCHEMES[0]} (two "
                "slashes), nor the path of an SQLite file")
    if scheme and len(scheme["scheme"]) > 1:  # one letter: a Windows drive (C:/reviews)
        return (f"{scheme['scheme']!r} is not a scheme fapreview knows: a review database is "
                f"an SQLite file's path or a server's URL starting {KNOWN_SCHEMES}")
    return None


def parse(target: str | os.PathLike[str]) -> Path | ServerUrl:
    """A path, or a server URL checked to hold no password (refused with the password masked).
    A text that is neither (empty, a connection string, another scheme) is refused:
    :func:`connection_string_problem`."""
    if not is_url(target):
        problem = connection_string_problem(os.fspath(target))  # $FAPREVIEW_DB comes as a Path
        if problem is not None:
            raise StoreError(problem)
        return Path(target)
    url = str(target).strip()
    if has_password(url):
        raise StoreError(
            f"{mask(url)} holds a password, and fapreview never takes one in a URL (it would stay in "
            "shell history, process lists and settings): give the URL without it and put the "
            "password in ~/.pgpass (host:port:database:user:password, mode 0600) or $PGPASSWORD"
        )
    return ServerUrl(url)
