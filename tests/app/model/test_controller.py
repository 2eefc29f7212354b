"""The controller without a window (the ndv habit): what is current, what the keys do, what is
rendered in which order, what the header and the FAP table say, and which database is open.

The store is the real one (a temporary SQLite file); Qt is absent (see conftest.py)."""

from __future__ import annotations

from fapreview.app.adapters.store import StoreAdapter
from fapreview.app.model.controller import ReviewController
from fapreview.app.model.fap_rows import fap_rows
from fapreview.app.model.ports import RenderKey
from fapreview.app.model.request_choices import wheel_pair
from fapreview.core.review_terms import Target


def test_judging_moves_on_and_records_time_spent(controller, store, clock):
    c = controller
    assert len(c.items) == 4 and c.position == 0
    clock.t += 4.5
    c.judge("approve", "nice brows")
    assert c.position == 1
    row = store.store.history(reviewer="rev")[-1]
    assert (row.verdict, row.comment, row.seconds) == ("approve", "nice brows", 4.5)
    c.judge("reject", target=c.targets[5])  # not the current one: no move, no time
    assert c.position == 1
    assert store.store.history(reviewer="rev")[-1].seconds is None
    assert c.undo() == c.targets[5] and c.position == 5
    assert c.status(c.targets[5]).mine is None


def test_navigation_stops_at_the_ends(controller):
    c = controller
    c.go(-1)
    assert c.position == 0
    c.go(100)
    assert c.position == len(c.targets) - 1
    c.go_candidate(-1)
    assert c.current_target == (c.items[2].id, 0)


def test_main_keys_are_current_then_neutral_then_ahead(controller):
    c = controller
    keys = c.plan.main_keys()
    assert keys[0] == c.plan.key_for(c.targets[0])
    assert keys[1] == c.display.neutral_key()
    assert keys[2:4] == [c.plan.key_for(c.targets[1]), c.plan.key_for(c.targets[2])]
    c.set_neutral(True)
    assert c.plan.main_keys()[0] == c.display.neutral_key()
    c.set_neutral(False)
    c.set_heatmap(True)
    assert c.plan.main_keys()[0].mode == "heatmap"


def test_fap_rows_carry_range_value_and_rule(controller):
    c = controller
    rows = fap_rows(c.current_candidate, c.current_sample)
    assert rows and all(r.value is not None and r.lo <= r.value <= r.hi for r in rows)
    assert all(r.rule.startswith("rule") for r in rows)
    assert "r1 =" in rows[0].detail


def test_wheel_pair_is_the_cores_adjacent_pair(lexicon, library):
    assert set(wheel_pair(lexicon, library, 1.5, 2.5) or ()) == {"joy", "surprise"}
    assert wheel_pair(lexicon, library, 0.0, 0.0) is None


def test_faps_the_head_cannot_show_are_named_in_the_header_and_marked(controller):
    c = controller
    heard: list[set[str]] = []
    c.subscribe(heard.append)
    assert "cannot show" not in c.header()
    faps = sorted(c.current_candidate.faps)
    c.set_cannot_show({faps[1]: "no tongue", 999: "not in this candidate"})
    assert heard[-1] == {"head"}
    assert c.header().startswith(c.wording.describe_current())
    assert c.header().endswith(f"\nThis head cannot show FAP {faps[1]} (marked in the table)")
    rows = {r.fap: r for r in c.fap_rows()}
    assert rows[faps[1]].not_shown == "no tongue"
    assert rows[faps[0]].not_shown == ""


class Closing(StoreAdapter):
    """The real store, remembering that it was closed."""

    closed = False

    def close(self) -> None:
        self.closed = True
        super().close()


def test_the_controller_owns_its_store_and_its_render_cache(tmp_path, lexicon, library):
    first, second = Closing.open(tmp_path / "a.sqlite3"), Closing.open(tmp_path / "b.sqlite3")
    c = ReviewController(lexicon, library, first, "rev")
    c.set_store(second)  # one call: the review, the cache and the ownership move
    assert first.closed and not second.closed
    assert c.store is second and c.items == []
    c.set_store(None)
    assert second.closed
    key = RenderKey.of({3: 100}, "front", 64, "plain", Target(1, 0))
    assert c.session.cached_png(key, "head") is None
    c.session.cache_png(key, "head", b"\x89PNG")  # no database: nothing to keep, and no error
    c.close()


def test_a_review_the_reviewer_cannot_be_added_to_still_opens(controller, db_path, lexicon,
                                                              library):
    """Opening a read-only copy as a new reviewer: the name cannot be recorded (said), but the
    review is read all the same, not left empty."""
    import pytest

    from fapreview.core.errors import FapreviewError
    from fapreview.review.store import Store

    n = len(controller.items)
    controller.store.close()
    c = ReviewController(lexicon, library, None, "newcomer")
    with pytest.raises(FapreviewError):
        c.set_store(StoreAdapter(Store.open(db_path, readonly=True)))
    assert len(c.items) == n and c.store is not None
    c.close()
