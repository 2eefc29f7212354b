"""Hearing other connections' commits, the same way on both engines: ``data_version()`` never
blocks and changes once another connection (window, process, machine) committed a verdict or a
candidate, never for the store's own writes; ``wait_for_change`` blocks a worker up to a timeout.
On a server this is LISTEN/NOTIFY, and it survives the server's restart."""

from __future__ import annotations

from pg_server import Panel
from review_helpers import make_result
from fapreview.review.store import Store


def test_other_writers_are_heard_own_writes_are_not(target) -> None:
    with Store.open(target) as mine, Store.open(target) as theirs:
        v0 = mine.data_version()
        mine.add_result(make_result(), "anna")
        mine.record_verdict("anna", "1", "approve")
        assert not mine.wait_for_change(0.3, since=v0)  # own writes: no change, after a wait
        assert mine.data_version() == v0
        theirs.record_verdict("bob", "1", "reject")
        assert mine.wait_for_change(5.0, since=v0)
        v1 = mine.data_version()
        assert v1 != v0 and mine.status("1") == "rejected"
        theirs.add_result(make_result("suspicious", pair=("anger", "disgust")), "bob")  # candidates too
        assert mine.wait_for_change(5.0, since=v1)


def test_polling_answers_the_same_until_something_changes(target) -> None:
    """A window's timer may ask as often as it likes: the answer stays until another connection
    commits, and a wait with nothing coming says so (what each costs and how long the wait takes:
    tools/bench_store.py)."""
    with Store.open(target) as store:
        v0 = store.data_version()
        assert [store.data_version() for _ in range(200)] == [v0] * 200
        assert not store.wait_for_change(0.2, since=v0)
        assert store.data_version() == v0


def test_a_listener_hears_again_after_the_server_restarts(pg: Panel) -> None:
    url = pg.url(pg.new_database())
    with Store.open(url) as mine:
        v0 = mine.data_version()
        pg.server.stop("fast")
        assert mine.data_version() == v0  # the server is gone: an answer, no change, no error
        pg.server.start()
        with Store.open(url) as theirs:
            theirs.add_result(make_result(), "bob")
        assert mine.wait_for_change(10.0, since=v0)
        v1 = mine.data_version()
        with Store.open(url) as theirs:  # and it listens again: a later commit is heard too
            theirs.record_verdict("bob", "1", "approve")
        assert mine.wait_for_change(10.0, since=v1)
        assert mine.status("1") == "approved"  # the store itself reconnected on its own
