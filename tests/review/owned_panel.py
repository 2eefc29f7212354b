"""A panel whose review is owned by an ordinary role, as a real deployment's is (the session's
server runs as a superuser, whom row-level security never holds): the role ``keeper`` owns the
tables (it ran ``db init-server``), ``alice``, ``bob`` and ``carol`` are reviewers, ``lena`` a lead.
The review holds candidate 1 (depressed, samples 1/1 and 1/2) and candidate 2 (suspicious, 2/1 and
2/2), by lena, and lena's study 1 of 1/1, 1/2 and 2/1 (panel alice and bob).

Made once per session as a template database; each test gets a copy (the tables stay keeper's).
A module of its own with a name unique in the suite (as review_helpers is)."""

from __future__ import annotations

from dataclasses import dataclass

from pg_server import Panel
from study_helpers import two_words
from fapreview.review.rights import grant, init_server
from fapreview.review.store import Store

OWNER = "keeper"
REVIEWERS = ("alice", "bob", "carol")
LEAD = "lena"
TEMPLATE = "fapreview_owned"


@dataclass(frozen=True)
class Urls:
    """One copy of the owned panel: its database's name and a URL per role."""

    database: str
    admin: str
    keeper: str
    alice: str
    bob: str
    carol: str
    lena: str

    def __getitem__(self, role: str) -> str:
        return str(getattr(self, role))


def make_template(pg: Panel) -> None:
    with pg.server.admin() as conn:
        found = conn.execute("SELECT 1 FROM pg_roles WHERE rolname = %s", (OWNER,)).fetchone()
        if found is None:
            conn.execute(f'CREATE ROLE "{OWNER}" LOGIN CREATEROLE')
    pg.server.create_database(TEMPLATE)
    with pg.server.admin() as conn:  # the database's owner may create in its schema public
        conn.execute(f'ALTER DATABASE "{TEMPLATE}" OWNER TO "{OWNER}"')
    url = pg.url(TEMPLATE, OWNER)
    init_server(url)
    with Store.open(url) as owner:
        two_words(owner)
    for name in REVIEWERS:
        grant(url, name)
    grant(url, LEAD, lead=True)
    with Store.open(pg.url(TEMPLATE, LEAD)) as lena:
        lena.studies.create("pilot", LEAD, ["1/1", "1/2", "2/1"], panel=["alice", "bob"], seed=3)


def copy(pg: Panel) -> Urls:
    """A fresh copy of the template; the caller drops ``database`` at the end."""
    name = pg.new_database(template=TEMPLATE)
    return Urls(name, pg.url(name), *(pg.url(name, r) for r in (OWNER, *REVIEWERS, LEAD)))
