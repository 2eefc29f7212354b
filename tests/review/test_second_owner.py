"""A second review on one server, owned by another ordinary role (#20: identities, on today's
PostgreSQL). The panel's group roles are the whole server's; from PostgreSQL 16 only a role
holding a group with ADMIN may grant it, so the second owner's `db grant` either works (15) or is
refused in words that name the remedy (16 and later) — never the server's bare "permission denied"
— and once a superuser has run that remedy, reviewers are granted, granted again (idempotent) and
held to their own verdicts like any other."""

from __future__ import annotations

import psycopg
import pytest

from owned_panel import give_groups
from fapreview.review.errors import StoreRightsError
from fapreview.review.rights import grant, init_server
from fapreview.review.store import Store

OWNER = "second_keeper"


@pytest.fixture
def second(pg):
    with pg.server.admin() as conn:
        if conn.execute("SELECT 1 FROM pg_roles WHERE rolname = %s", (OWNER,)).fetchone() is None:
            conn.execute(f'CREATE ROLE "{OWNER}" LOGIN CREATEROLE')
        conn.execute(f"REVOKE fapreview_reviewer, fapreview_lead FROM {OWNER}")
        version = conn.info.server_version
    name = pg.new_database(template=None)
    with pg.server.admin() as conn:
        conn.execute(f'ALTER DATABASE "{name}" OWNER TO "{OWNER}"')
    yield pg, name, version
    pg.server.drop_database(name)


def test_a_second_owner_is_told_the_remedy_and_then_grants(second) -> None:
    pg, name, version = second
    url = pg.url(name, OWNER)
    if version >= 160000:  # the groups were made by the session's superuser
        with pytest.raises(StoreRightsError) as refused:
            init_server(url)
        words = str(refused.value)
        assert "fapreview_reviewer, fapreview_lead" in words and "PostgreSQL 16" in words
        assert f'GRANT fapreview_reviewer, fapreview_lead TO "{OWNER}" WITH ADMIN OPTION' in words
        with pg.server.admin() as conn:  # the remedy, as the message spells it
            give_groups(conn, OWNER)
    init_server(url)
    grant(url, "dora")
    again = grant(url, "dora")  # the owner made dora and holds her with ADMIN: she is no group
    assert (again.name, again.created) == ("dora", False)
    with psycopg.connect(pg.url(name, "dora"), autocommit=True) as dora:
        assert dora.execute("SELECT pg_has_role('fapreview_reviewer', 'USAGE')").fetchone() == (True,)
    with Store.open(pg.url(name, "dora")) as dora_store:
        assert dora_store.rights.reviewer and not dora_store.rights.lead
    with Store.open(url) as owner:  # ADMIN on the groups only: the owner is no reviewer or lead
        assert owner.rights.owner and not owner.rights.lead and not owner.rights.reviewer
