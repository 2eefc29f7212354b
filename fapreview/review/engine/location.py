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


def parse(target: str | os.PathLike[str]) -> Path | ServerUrl:
    """A path, or a server URL checked to hold no password (refused with the password masked)."""
    if not is_url(target):
        return Path(target)
    url = str(target).strip()
    if has_password(url):
        raise StoreError(
            f"{mask(url)} holds a password, and fapreview never takes one in a URL (it would stay in "
            "shell history, process lists and settings): give the URL without it and put the "
            "password in ~/.pgpass (host:port:database:user:password, mode 0600) or $PGPASSWORD"
        )
    return ServerUrl(url)
