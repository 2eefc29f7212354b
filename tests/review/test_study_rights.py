"""Studies on a server: the lead creates them (``@lead-inserts``), a reviewer answers only under
their own name and edits nothing, as the server enforces (each connects as their own role)."""

from __future__ import annotations

import psycopg
import pytest

from pg_server import Panel
from study_helpers import two_words
from fapreview.review.errors import StoreRightsError
from fapreview.review.rights import grant
from fapreview.review.store import Store
from fapreview.review.study.protocol import StudyError


@pytest.fixture
def panel(pg: Panel) -> dict[str, str]:
    name = pg.new_database()
    url = pg.url(name)
    with Store.open(url) as owner:
        two_words(owner)
    for who, lead in (("anna", False), ("bob", False), ("lena", True)):
        grant(url, who, lead=lead)
    return {"admin": url, **{who: pg.url(name, who) for who in ("anna", "bob", "lena")}}


def test_only_the_lead_creates_a_study(panel: dict[str, str]) -> None:
    with Store.open(panel["anna"]) as anna, pytest.raises(StoreRightsError):
        anna.studies.create("mine", "anna", ["1"])
    with Store.open(panel["lena"]) as lena:
        assert lena.studies.create("pilot", "lena", ["1", "2"], panel=["anna", "bob"], seed=4) == 1


def test_a_reviewer_answers_only_as_themselves_and_edits_nothing(panel: dict[str, str]) -> None:
    with Store.open(panel["lena"]) as lena:
        sid = lena.studies.create("pilot", "lena", ["1", "2"], panel=["anna", "bob"], seed=4)
    with Store.open(panel["anna"]) as anna:
        anna.studies.answer(sid, 1, "anna", label="depressed", intensity=3, confidence=3)
        with pytest.raises(StoreRightsError):
            anna.studies.answer(sid, 2, "bob", label="depressed", intensity=3, confidence=3)
        with pytest.raises(StoreRightsError):
            anna.studies.start(sid, "bob")  # nor record another's order
    with psycopg.connect(panel["anna"], autocommit=True) as raw:
        for sql in ("UPDATE study_answers SET label = 'joy'", "DELETE FROM study_answers",
                    "UPDATE study_sessions SET seed = 0", "UPDATE studies SET seed = 0",
                    "DELETE FROM study_trials", "INSERT INTO study_panel (study_id, name) VALUES (1, 'x')"):
            with pytest.raises(psycopg.errors.InsufficientPrivilege):
                raw.execute(sql)
    with Store.open(panel["bob"]) as bob:  # the others' answers: once bob has finished it
        with pytest.raises(StudyError, match="until you .bob. have finished it"):
            bob.studies.answers(sid)
        assert bob.check().ok
    with Store.open(panel["lena"]) as lena:
        assert [a.reviewer for a in lena.studies.answers(sid)[1]] == ["anna"]  # the lead reads
