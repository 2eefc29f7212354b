"""The panel's rules that need no roles, on both engines (an SQLite file, and a server's
superuser, whom only triggers hold): rows linked to another reviewer's rows and rows fapreview
cannot read are refused at insert, `db check` finds such rows stored before the rules, the render
cache shows a picture only for what it is a render of, and the store's API gives a reviewer
named what they may see."""

from __future__ import annotations

import sqlite3
from pathlib import Path
from typing import Any

import pytest

from review_helpers import raw_errors
from study_helpers import two_words
from fapreview.review.copy import backup
from fapreview.review.engine.location import ServerUrl, parse
from fapreview.review.engine.postgresql import Database as ServerDatabase
from fapreview.review.engine.sqlite import Database as FileDatabase
from fapreview.review.errors import StoreError
from fapreview.review.rights import init_server
from fapreview.review.schema import MIGRATIONS, RULES_STEP
from fapreview.review.store import Store
from fapreview.review.study.protocol import StudyError

NOW = "2026-01-01T00:00:00.000Z"
PNG = b"\x89PNG\r\n\x1a\n" + b"face"
BEFORE_RULES = tuple(m for m in MIGRATIONS if m.version < next(
    s.version for s in MIGRATIONS if s.name == RULES_STEP))


class Raw:
    """A driver connection behind the store's back, with the store's ``?`` placeholders."""

    def __init__(self, target: str | Path) -> None:
        if isinstance(target, Path):
            self.conn: Any = sqlite3.connect(target, isolation_level=None)
            self.mark = "?"
        else:
            import psycopg
            self.conn = psycopg.connect(str(target), autocommit=True)
            self.mark = "%s"

    def __call__(self, sql: str, args: tuple[Any, ...] = ()) -> list[Any]:
        cursor = self.conn.execute(sql.replace("?", self.mark), args)
        return cursor.fetchall() if cursor.description else []

    def close(self) -> None:
        self.conn.close()


def _ids(raw: Raw) -> dict[str, int]:
    return dict(raw("SELECT name, id FROM reviewers"))


@pytest.fixture
def review(target: str | Path) -> str | Path:
    """Two words' candidates; study 1 of 1/1 and 2/1 (panel alice and bob), bob's blind answer to
    item 1; bob approved 1, alice rejected 2."""
    with Store.open(target) as store:
        two_words(store)
        store.studies.create("pilot", "lena", ["1/1", "2/1"], panel=["alice", "bob"], seed=3)
        store.record_verdict("bob", "1", "approve", "bob's words")
        store.record_verdict("alice", "2", "reject")
        store.studies.answer(1, 1, "bob", label="depressed", intensity=3, confidence=3)
    return target


FORGED_UNDO = ("INSERT INTO verdicts (reviewer_id, candidate_id, action, verdict, created, supersedes,"
               " undoes, uuid) VALUES (?, 1, 'undo', NULL, ?, NULL, ?, 'f0f0f0f0-0000-4000-8000-000000000001')")
FORGED_ANSWER = ("INSERT INTO study_answers (study_id, trial_id, reviewer_id, phase, label, intensity,"
                 " confidence, created, supersedes, uuid) SELECT 1, trial_id, ?, 'blind', 'suspicious',"
                 " 1, 1, ?, id, 'f0f0f0f0-0000-4000-8000-000000000002' FROM study_answers")
BAD_REVISION = ("INSERT INTO revisions (reviewer_id, parent_id, root_id, created, reason, correction,"
                " changes, faps, trace, provenance, seed, sigma_divisor, samples, uuid) VALUES"
                " (?, 1, 1, ?, 'r', '{}', '[]', '{\"3\": [0, 99999999], \"999\": [1, 2], \"x\": \"y\"}',"
                " '{}', 'not json', 1, 3, '[{\"seed\": 1, \"values\": {\"3\": 200}}]',"
                " 'f0f0f0f0-0000-4000-8000-000000000003')")


def test_links_to_others_rows_and_unreadable_rows_are_refused(review: str | Path) -> None:
    with Store.open(review) as store:
        before = (store.history(), store.studies.answers(1)[1], store.candidates())
    raw = Raw(review)
    try:
        ids = _ids(raw)
        bobs = raw("SELECT id FROM verdicts WHERE reviewer_id = ?", (ids["bob"],))[0][0]
        with pytest.raises(raw_errors(), match="an undo undoes a verdict of its own reviewer"):
            raw(FORGED_UNDO, (ids["alice"], NOW, bobs))
        with pytest.raises(raw_errors(), match="corrects only an earlier answer of its own reviewer"):
            raw(FORGED_ANSWER, (ids["alice"], NOW))
        with pytest.raises(raw_errors(), match="revisions.(faps|provenance) is not what fapreview reads"):
            raw(BAD_REVISION, (ids["alice"], NOW))
    finally:
        raw.close()
    with Store.open(review) as store:
        assert (store.history(), store.studies.answers(1)[1], store.candidates()) == before
        assert store.check().ok


@pytest.fixture
def old_target(engine: str, tmp_path: Path, pg: Any) -> Any:
    """An empty review at the schema before the panel's rules (a file, or a server database)."""
    if engine == "sqlite":
        path = tmp_path / "old.sqlite3"
        FileDatabase.open(path, migrations=BEFORE_RULES).close()
        yield path
        return
    name = pg.new_database(template=None)
    db = ServerDatabase(_server(pg.url(name)))
    try:
        db.migrate(BEFORE_RULES)
    finally:
        db.close()
    yield pg.url(name)
    pg.server.drop_database(name)


def _server(url: str) -> ServerUrl:
    where = parse(url)
    assert isinstance(where, ServerUrl)
    return where


OLD_STUDY = (
    "INSERT INTO studies (id, name, created, created_by, seed, settings) VALUES (1, 'pilot', ?, ?, 3,"
    " '{\"choices\": [\"depressed\", \"suspicious\", \"none of these\"], \"mode\": \"still\"}')",
    "INSERT INTO study_trials (id, study_id, number, kind, candidate_id, sample_id, intended,"
    " fap_values, source) VALUES (1, 1, 1, 'item', 1, 1, 'depressed', '{\"3\": 190}', '{}')",
    "INSERT INTO study_answers (study_id, trial_id, reviewer_id, phase, label, intensity, confidence,"
    " created, uuid) VALUES (1, 1, ?, 'blind', 'depressed', 3, 3, ?, 'f0f0f0f0-0000-4000-8000-000000000009')",
)


def test_db_check_finds_the_rows_an_earlier_schema_let_in(old_target: str | Path) -> None:
    old = Store(FileDatabase.open(old_target, migrations=BEFORE_RULES)
                if isinstance(old_target, Path) else
                ServerDatabase.open(_server(old_target), migrations=BEFORE_RULES))
    with old:  # the store's own writes, as that schema took them
        two_words(old)
        old.record_verdict("bob", "1", "approve")
        old.ensure_reviewer("alice")
    raw = Raw(old_target)
    try:
        ids = _ids(raw)
        bobs = raw("SELECT id FROM verdicts")[0][0]
        raw(OLD_STUDY[0], (NOW, ids["lena"]))
        raw(OLD_STUDY[1])
        raw(OLD_STUDY[2], (ids["bob"], NOW))
        raw(FORGED_UNDO, (ids["alice"], NOW, bobs))  # what a reviewer's psql could add then
        raw(FORGED_ANSWER, (ids["alice"], NOW))
        raw(BAD_REVISION, (ids["alice"], NOW))
    finally:
        raw.close()
    if not isinstance(old_target, Path):
        init_server(old_target)  # a server is migrated by its owner; a file when it is opened
    with Store.open(old_target) as store:
        problems = store.check().problems
    for expected in ("verdict #2 undoes #1, which is not a verdict of its own reviewer",
                     "study answer #2 corrects #1, which is not an earlier answer of its own reviewer",
                     "revision #1 cannot be read", "candidate 3 (fear0+sadness0.r1): the stored "
                     "candidate 3 (fear0+sadness0.r1) cannot be read"):
        assert any(expected in p for p in problems), (expected, problems)


def test_a_render_is_shown_only_for_what_it_is_a_render_of(review: str | Path) -> None:
    with Store.open(review) as store:
        store.cache_render("1/1", "front", (8, 8), "head", PNG)
        store.cache_render("1/2", "front", (8, 8), "head", PNG + b"2")
        assert store.cached_render("1/1", "front", (8, 8), "head") == PNG
        assert store.cached_render("1/1", "front", (8, 8), "other head") is None
    raw = Raw(review)
    try:  # the sample's values changed behind the store's back: the render no longer is of them
        raw("UPDATE samples SET fap_values = '{\"3\": 201, \"19\": -200}' WHERE candidate_id = 1"
            " AND idx = 0")
    finally:
        raw.close()
    with Store.open(review) as store:
        assert store.cached_render("1/1", "front", (8, 8), "head") is None
        assert store.cached_render("1/2", "front", (8, 8), "head") == PNG + b"2"
        assert store.cached_render("1/2", "front", (8, 8), "head", {"light": 2}) is None


def test_a_reviewer_named_gets_what_they_may_see(review: str | Path) -> None:
    with Store.open(review) as store:
        carol = store.as_reviewer("carol")
        assert carol.viewer == "carol" and carol.revealed() == frozenset()
        assert [r.tally.reviewers for r in carol.candidates()] == [0, 0]
        assert carol.history() == [] and carol.candidate(1).history == ()
        assert [t.intended for t in carol.studies.get(1).trials] == [None, None]
        with pytest.raises(StudyError, match="until you .carol. have finished"):
            carol.studies.answers(1)
        assert carol.studies.list()[0].answers == 0
        bob = store.as_reviewer("bob")
        assert [(v.reviewer, str(v.target)) for v in bob.history()] == [("bob", "1")]
        assert [r.tally.reviewers for r in bob.candidates()] == [1, 0]
        assert [s.reviewer for s in bob.studies.status(1)] == ["bob"]
        lead = store.as_lead("lena")
        assert lead.viewer is None and len(lead.history()) == 2
        assert [(v.reviewer, v.shown) for v in store.lead_views()] == [("lena", True)]
        assert store.viewer is None  # the store itself is left as it was
        with pytest.raises(StoreError, match="a copy of the whole review is the lead's"):
            backup(bob, Path(str(review) + ".bak") if isinstance(review, Path) else "/tmp/x.sqlite3")


def test_the_next_undo_is_said_before_it_is_done(review: str | Path) -> None:
    with Store.open(review) as store:
        store.record_verdict("bob", "2/1", "reject")
        shown = store.next_undo("bob")
        assert shown is not None and (shown.reviewer, str(shown.target)) == ("bob", "2/1")
        assert store.undo("bob").undoes == shown.id  # type: ignore[union-attr]
        assert str(store.next_undo("bob").target) == "1"  # type: ignore[union-attr]
        assert store.next_undo("nobody") is None
