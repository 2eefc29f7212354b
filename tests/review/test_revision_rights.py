"""Revisions on a server, held to their reviewer by the server: a reviewer's role adds revisions
and corrected profiles under its own name only (row-level security of the append-only tables),
still adds no candidate directly (the trigger makes a revision's candidate as the owner), and
nobody edits or deletes a revision. Tried through the store and behind its back (psycopg as the
reviewer's role)."""

from __future__ import annotations

import psycopg
import pytest

from fapreview.cli.correction_words import parse_correction
from fapreview.core.library import load_library
from fapreview.review.errors import StoreRightsError
from fapreview.review.store import Store

EYES = parse_correction("eyes open too wide", ["19=-150:-50"])


def test_a_reviewer_adds_revisions_under_their_own_name_only(panel: dict[str, str]) -> None:
    with Store.open(panel["anna"]) as anna:
        row = anna.add_revision("anna", "1/1", EYES, samples=2, seed=1)
        assert row.key == "fear0+sadness0.r1" and anna.candidate(row.id).row.n_samples == 2
        again = anna.add_revision("anna", f"{row.id}/1", parse_correction("jaw", ["3=100:200"]))
        assert [s.reviewer for s in anna.lineage(again.id)] == [None, "anna", "anna"]
        with pytest.raises(StoreRightsError, match="a reviewer may add revisions only under their "
                                                   "own name .anna."):
            anna.add_revision("bob", "1/1", EYES)
        with pytest.raises(StoreRightsError, match="may correct library profiles only under their own"):
            anna.correct_archetype("bob", load_library().profiles_of("sadness")[0], EYES)
        mine = anna.correct_archetype("anna", load_library().profiles_of("sadness")[0], EYES)
        assert mine.name == f"sadness-0.r{mine.id}"  # (a refused insert may have used an id)
    with Store.open(panel["bob"]) as bob:  # a colleague judges anna's revision like any candidate
        bob.record_verdict("bob", row.id, "approve")
        assert bob.status(row.id) == "approved" and len(bob.candidates()) == 5
    with Store.open(panel["admin"]) as admin:
        assert admin.check().ok and admin.check().counts["revisions"] == 2


def test_behind_the_stores_back_the_server_refuses_the_rest(panel: dict[str, str]) -> None:
    with Store.open(panel["anna"]) as anna:
        anna.add_revision("anna", "1/1", EYES)
    insert = ("INSERT INTO revisions (reviewer_id, parent_id, root_id, created, reason, correction,"
              " changes, faps, trace, provenance, seed, sigma_divisor, samples, uuid)"
              " SELECT %s, parent_id, root_id, created, reason, correction, changes, faps, trace,"
              " provenance, seed, sigma_divisor, '[]', gen_random_uuid()::text FROM revisions")
    with psycopg.connect(panel["anna"], autocommit=True) as anna:
        ids: dict[str, int] = dict(anna.execute("SELECT name, id FROM reviewers").fetchall())
        with pytest.raises(psycopg.errors.InsufficientPrivilege, match="row-level security"):
            anna.execute(insert, (ids["bob"],))  # under another's name
        anna.execute(insert, (ids["anna"],))  # under their own: allowed, and its candidate is made
        assert anna.execute("SELECT count(*) FROM candidates WHERE revision_id IS NOT NULL"
                            ).fetchone() == (2,)
        for sql in ("UPDATE revisions SET reason = 'x'", "DELETE FROM revisions", "TRUNCATE revisions",
                    "UPDATE profile_revisions SET reason = 'x'", "DELETE FROM profile_revisions",
                    "UPDATE candidates SET faps = '{}'", "DELETE FROM samples"):
            with pytest.raises(psycopg.errors.InsufficientPrivilege):
                anna.execute(sql)
        with pytest.raises(psycopg.errors.InsufficientPrivilege, match="permission denied"):
            anna.execute("INSERT INTO candidates (request_id, key, pair_a1, k, faps, trace, revision_id)"
                         " VALUES (1, 'x', 'fear', 0, '{}', '{}', 1)")
    with psycopg.connect(panel["admin"], autocommit=True) as owner:  # the owner: the triggers
        for sql in ("UPDATE revisions SET reason = 'x'", "TRUNCATE profile_revisions"):
            with pytest.raises(psycopg.errors.RaiseException, match="append-only"):
                owner.execute(sql)
