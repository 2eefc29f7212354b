"""The controller and the render queue without a window (the ndv habit): what is current, what the
keys do, what is rendered in which order, and that stale answers are dropped.

The store is the real one (a temporary SQLite file). The render port here is a hand-driven stand-in
for one reason only: a test must decide when each render finishes to see the queue's order and its
stale-answer rule; the real service is exercised by the window tests."""

from __future__ import annotations

from concurrent.futures import Future

from fapreview.app.controller import ReviewController, fap_rows, wheel_pair
from fapreview.app.ports import RenderKey, Rendered
from fapreview.app.render_queue import RenderQueue
from fapreview.core.generate import Options, Request


class HandPort:
    """Futures that the test completes itself, in any order."""

    head = "test-head"

    def __init__(self) -> None:
        self.submitted: list[tuple[RenderKey, Future[Rendered]]] = []

    def submit(self, key: RenderKey) -> Future[Rendered]:
        f: Future[Rendered] = Future()
        self.submitted.append((key, f))
        return f

    def finish(self, i: int) -> None:
        key, f = self.submitted[i]
        f.set_result(Rendered(f"image of {key.values}", None))

    def from_png(self, png: bytes) -> Rendered:
        return Rendered(png, None)

    def close(self) -> None:
        pass


class Clock:
    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


def make(store, lexicon, library, clock=None) -> ReviewController:
    c = ReviewController(lexicon, library, store, "rev", clock=clock or Clock(), ahead=2)
    c.generate(Request("suspicious", options=Options(samples=3)))
    return c


def test_judging_moves_on_and_records_time_spent(store, lexicon, library):
    clock = Clock()
    c = make(store, lexicon, library, clock)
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


def test_navigation_stops_at_the_ends(store, lexicon, library):
    c = make(store, lexicon, library)
    c.go(-1)
    assert c.position == 0
    c.go(100)
    assert c.position == len(c.targets) - 1
    c.go_candidate(-1)
    assert c.current_target == (c.items[2].id, 0)


def test_main_keys_are_current_then_neutral_then_ahead(store, lexicon, library):
    c = make(store, lexicon, library)
    keys = c.main_keys()
    assert keys[0] == c.key_for(c.targets[0])
    assert keys[1] == c.neutral_key()
    assert keys[2:4] == [c.key_for(c.targets[1]), c.key_for(c.targets[2])]
    c.set_neutral(True)
    assert c.main_keys()[0] == c.neutral_key()
    c.set_neutral(False)
    c.set_heatmap(True)
    assert c.main_keys()[0].mode == "heatmap"


def test_fap_rows_carry_range_value_and_rule(store, lexicon, library):
    c = make(store, lexicon, library)
    rows = fap_rows(c.current_candidate, c.current_sample)
    assert rows and all(r.lo <= r.value <= r.hi for r in rows)
    assert all(r.rule.startswith("rule") for r in rows)
    assert "r1 =" in rows[0].detail


def test_wheel_pair_is_the_cores_adjacent_pair(lexicon, library):
    assert set(wheel_pair(lexicon, library, 1.5, 2.5)) == {"joy", "surprise"}
    assert wheel_pair(lexicon, library, 0.0, 0.0) is None


def test_queue_renders_what_is_wanted_first_and_drops_stale_answers(store, lexicon, library):
    c = make(store, lexicon, library)
    port = HandPort()
    posted = []
    q = RenderQueue(port, posted.append, max_in_flight=1)
    shown: list[RenderKey] = []
    q.background(c.batch_keys([i.id for i in c.items]))
    q.want(c.main_keys(), lambda k, r: shown.append(k))
    assert port.submitted[0][0] == c.key_for(c.targets[0])  # the face on screen jumps the queue
    port.finish(0)
    posted.pop(0)()
    assert shown == [c.key_for(c.targets[0])]
    # the expert moves on before the neutral face (in flight) is done
    assert port.submitted[1][0] == c.neutral_key()
    c.go(5)
    q.want(c.main_keys(), lambda k, r: shown.append(k))
    port.finish(1)
    posted.pop(0)()
    assert shown[-1] == c.neutral_key()  # still wanted (same picture): shown
    assert port.submitted[2][0] == c.key_for(c.targets[5])
    c.go(1)  # moved again: targets[5] is no longer wanted
    q.want([c.key_for(c.targets[6])], lambda k, r: shown.append(k))
    port.finish(2)
    posted.pop(0)()
    assert c.key_for(c.targets[5]) not in shown  # stale: cached, not shown
    assert q.cached(c.key_for(c.targets[5])) is not None
    assert port.submitted[3][0] == c.key_for(c.targets[6])


def test_queue_progress_and_cache_hits(store, lexicon, library):
    c = make(store, lexicon, library)
    port = HandPort()
    q = RenderQueue(port, lambda fn: fn(), max_in_flight=2)
    progress = []
    keys = c.batch_keys([i.id for i in c.items])
    q.background(keys, lambda d, t: progress.append((d, t)))
    assert progress[-1] == (0, len(keys))
    for i in range(len(keys)):
        port.finish(i)
    assert progress[-1] == (len(keys), len(keys))
    got = []
    q.want(keys[:3], lambda k, r: got.append(k))
    assert got == keys[:3] and len(port.submitted) == len(keys)  # from the cache, no new render


def test_synchronous_switch_renders_inline(store, lexicon, library):
    c = make(store, lexicon, library)

    class Done(HandPort):
        def submit(self, key):
            f = super().submit(key)
            f.set_result(Rendered("img", None))
            return f

    q = RenderQueue(Done(), lambda fn: fn(), synchronous=True)
    got = []
    q.want(c.main_keys(), lambda k, r: got.append(k))
    assert got == c.main_keys()
