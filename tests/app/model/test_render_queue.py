"""The render queue without a window: what is rendered in which order, that stale answers are
dropped, progress and cache hits, and a render service that cannot start.

The render port here is a hand-driven stand-in for one reason only: a test must decide when each
render finishes to see the queue's order and its stale-answer rule; the real service is exercised
by the window tests (tests/app/widgets)."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from concurrent.futures import Future

from fapreview.app.model.drawn_faces import DrawnFace
from fapreview.app.model.ports import RenderKey, Rendered
from fapreview.core.animation import Timing
from fapreview.app.model.render_queue import RenderQueue


class HandPort:
    """Futures that the test completes itself, in any order. The service counts as starting until
    the test calls :attr:`started` (the queue submits meanwhile, as the real adapter allows)."""

    head = "test-head"

    def __init__(self) -> None:
        self.submitted: list[tuple[RenderKey, Future[Rendered]]] = []
        self.started: Callable[[BaseException | None], None] | None = None

    def when_started(self, callback: Callable[[BaseException | None], None]) -> None:
        self.started = callback

    def submit(self, key: RenderKey) -> Future[Rendered]:
        f: Future[Rendered] = Future()
        self.submitted.append((key, f))
        return f

    def finish(self, i: int) -> None:
        key, f = self.submitted[i]
        f.set_result(Rendered(f"image of {key.values}", None))

    def from_png(self, png: bytes) -> Rendered:
        return Rendered(png, None)

    def cannot_show(self) -> dict[int, str]:
        return {}

    def drawing(self, values: Mapping[int, int]) -> Future[DrawnFace]:
        out: Future[DrawnFace] = Future()  # the queue never asks; said drawn as asked
        out.set_result(DrawnFace({}))
        return out

    def save_clip(self, key: RenderKey, timing: Timing, out: str,
                  progress: object = None) -> Future[str]:
        raise AssertionError("the queue makes no clips")

    def close(self) -> None:
        pass


def test_queue_renders_what_is_wanted_first_and_drops_stale_answers(controller):
    c = controller
    port = HandPort()
    posted: list[Callable[[], None]] = []
    q = RenderQueue(port, posted.append, max_in_flight=1)
    shown: list[RenderKey] = []
    q.background(c.plan.batch_keys([i.id for i in c.items]))
    q.want(c.plan.main_keys(), lambda k, r: shown.append(k))
    assert port.submitted[0][0] == c.plan.key_for(c.targets[0])  # the face on screen jumps the queue
    port.finish(0)
    posted.pop(0)()
    assert shown == [c.plan.key_for(c.targets[0])]
    # the expert moves on before the neutral face (in flight) is done
    assert port.submitted[1][0] == c.display.neutral_key()
    c.go(5)
    q.want(c.plan.main_keys(), lambda k, r: shown.append(k))
    port.finish(1)
    posted.pop(0)()
    assert shown[-1] == c.display.neutral_key()  # still wanted (same picture): shown
    assert port.submitted[2][0] == c.plan.key_for(c.targets[5])
    c.go(1)  # moved again: targets[5] is no longer wanted
    q.want([c.plan.key_for(c.targets[6])], lambda k, r: shown.append(k))
    port.finish(2)
    posted.pop(0)()
    assert c.plan.key_for(c.targets[5]) not in shown  # stale: cached, not shown
    assert q.cached(c.plan.key_for(c.targets[5])) is not None
    assert port.submitted[3][0] == c.plan.key_for(c.targets[6])


def test_queue_progress_and_cache_hits(controller):
    c = controller
    port = HandPort()
    q = RenderQueue(port, lambda fn: fn(), max_in_flight=2)
    progress = []
    keys = c.plan.batch_keys([i.id for i in c.items])
    q.background(keys, lambda d, t: progress.append((d, t)))
    assert progress[-1] == (0, len(keys))
    for i in range(len(keys)):
        port.finish(i)
    assert progress[-1] == (len(keys), len(keys))
    got = []
    q.want(keys[:3], lambda k, r: got.append(k))
    assert got == keys[:3] and len(port.submitted) == len(keys)  # from the cache, no new render


def test_inline_post_renders_inline(controller):
    c = controller

    class Done(HandPort):
        def submit(self, key):
            f = super().submit(key)
            f.set_result(Rendered("img", None))
            return f

    q = RenderQueue(Done(), lambda fn: fn())
    got = []
    q.want(c.plan.main_keys(), lambda k, r: got.append(k))
    assert got == c.plan.main_keys()


def test_sample_renders_go_to_the_cache_and_come_back_from_it(controller):
    c = controller

    class Png(HandPort):
        def finish(self, i: int) -> None:
            self.submitted[i][1].set_result(Rendered("image", b"\x89PNG\r\n\x1a\n fake"))

    port = Png()
    q = RenderQueue(port, lambda fn: fn(), cache=c.session)
    key = c.plan.key_for(c.targets[0])
    q.want([key], lambda k, r: None)
    port.finish(0)
    assert c.store.cached_png(key, port.head) == b"\x89PNG\r\n\x1a\n fake"
    fresh = RenderQueue(Png(), lambda fn: fn(), cache=c.session)  # a new window: nothing in memory
    again = fresh.cached(key)
    assert again is not None and again.image == b"\x89PNG\r\n\x1a\n fake"


def test_a_service_that_cannot_start_stops_the_queue_and_says_why(controller):
    c = controller
    port = HandPort()
    started: list[BaseException | None] = []
    q = RenderQueue(port, lambda fn: fn(), on_started=started.append)
    assert q.unavailable is None  # still starting: renders wait for it
    q.want(c.plan.main_keys(), lambda k, r: None)
    assert len(port.submitted) == 1
    error = RuntimeError("eglInitialize failed: EGL_NOT_INITIALIZED")
    assert port.started is not None
    port.started(error)
    assert started == [error] and q.closed
    assert q.unavailable is not None and q.unavailable.startswith("RuntimeError: eglInitialize failed") and "libegl1" in q.unavailable
    failed = []
    port.submitted[0][1].set_exception(error)  # the render that waited for it: not said again
    q.want(c.plan.main_keys(), lambda k, r: None, lambda k, e: failed.append(k))
    assert failed == [] and len(port.submitted) == 1  # and nothing more is submitted


def test_no_renderer_at_all_is_unavailable_from_the_start(controller):
    q = RenderQueue(None, lambda fn: fn())
    assert q.unavailable == ""
