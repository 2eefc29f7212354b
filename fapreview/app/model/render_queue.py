"""Renders in the background, in the order the review needs them, with stale answers dropped.

The render service has one GL thread, so what is submitted first is drawn first. This queue keeps
at most ``max_in_flight`` renders submitted and holds the rest itself, so that when the expert moves
on, renders nobody wants any more are never started, and the face on screen jumps the queue. What
is wanted is a set of render keys, replaced by every :meth:`RenderQueue.want`: an answer that
arrives for a key no longer in it is cached but not handed to anyone, while an answer for a key
that is still wanted (the same picture asked for again) is shown.

Qt-free: ``post`` hands a callable to the GUI thread (a queued signal in the app; a plain call in
tests, which then see every answer at once).
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Sequence
from concurrent.futures import Future
from functools import partial

from .messages import message_for
from .ports import PngCache, RenderKey, Rendered, RenderPort

Ready = Callable[[RenderKey, Rendered], None]
Failed = Callable[[RenderKey, BaseException], None]
Progress = Callable[[int, int], None]
Started = Callable[[BaseException | None], None]


class RenderQueue:
    """Foreground wants (replaced on every move) before a background batch (after a generation).

    ``cache`` keeps finished sample renders across sessions (the controller, which reads them from
    whichever database is open). ``on_started`` hears, on the GUI thread, that the render service
    is up (None) or could not start (the error): then the queue stops and says why in
    :attr:`unavailable`."""

    def __init__(self, port: RenderPort | None, post: Callable[[Callable[[], None]], None],
                 *, cache: PngCache | None = None, on_started: Started | None = None,
                 cache_size: int = 400, max_in_flight: int = 1) -> None:
        self.port = port
        self.cache = cache
        self._post = post
        self._cache: OrderedDict[RenderKey, Rendered] = OrderedDict()
        self._cache_size = cache_size
        self._max_in_flight = max_in_flight
        self._wanted: list[RenderKey] = []
        self._current: set[RenderKey] = set()
        self._on_ready: Ready | None = None
        self._on_error: Failed | None = None
        self._background: list[RenderKey] = []
        self._batch: set[RenderKey] = set()
        self._batch_total = 0
        self._on_progress: Progress | None = None
        self._in_flight: set[RenderKey] = set()
        self._failed: dict[RenderKey, BaseException] = {}
        self._on_started = on_started
        self._unavailable: str | None = "" if port is None else None
        self.closed = False
        if port is not None:
            port.when_started(lambda err: self._post(lambda: self._started(err)))

    # -- what the app calls ----------------------------------------------------------------------

    @property
    def unavailable(self) -> str | None:
        """Why nothing can be rendered ("" when there is no renderer at all); None while the
        render service works or is still starting."""
        return self._unavailable

    def cached(self, key: RenderKey) -> Rendered | None:
        """From memory, else the PNG cache (then kept in memory)."""
        hit = self._cache.get(key)
        if hit is not None:
            self._cache.move_to_end(key)
            return hit
        if self.cache is not None and self.port is not None and key.sample_id is not None:
            try:
                png = self.cache.cached_png(key, self.port.head)
            except Exception:  # a cache read that fails is a miss, never an error
                png = None
            if png is not None:
                try:
                    hit = self.port.from_png(png)
                except Exception:
                    return None
                self._remember(key, hit)
                return hit
        return None

    def want(self, keys: Sequence[RenderKey], on_ready: Ready,
             on_error: Failed | None = None) -> None:
        """Replace what the foreground wants, most urgent first. Cached keys are delivered now,
        the rest as they finish unless a newer :meth:`want` dropped them."""
        self._on_ready, self._on_error = on_ready, on_error
        wanted: list[RenderKey] = []
        for key in dict.fromkeys(keys):
            hit = self.cached(key)
            if hit is not None:
                on_ready(key, hit)
            elif key in self._failed:
                if on_error is not None:
                    on_error(key, self._failed[key])
            else:
                wanted.append(key)
        self._current = set(keys)
        self._wanted = wanted
        self._pump()

    def background(self, keys: Sequence[RenderKey], on_progress: Progress | None = None) -> None:
        """Render these when the foreground is idle (after a generation: every new sample), with
        progress reported as (done, total) until the batch is done."""
        if not self._batch:
            self._batch_total = 0
        new = [k for k in dict.fromkeys(keys)
               if k not in self._cache and k not in self._failed and k not in self._batch]
        self._background.extend(new)
        self._batch.update(new)
        self._batch_total += len(new)
        self._on_progress = on_progress
        self._report_progress()
        self._pump()

    def close(self) -> None:
        """Stop: nothing more is submitted, and answers still on their way are ignored (the window
        that owned this queue is gone, or the service never started)."""
        self.closed = True
        self._wanted.clear()
        self._background.clear()
        self._batch.clear()
        self._on_ready = self._on_error = None
        self._on_progress = None

    @property
    def progress(self) -> tuple[int, int]:
        return self._batch_total - len(self._batch), self._batch_total

    # -- internals -------------------------------------------------------------------------------

    def _started(self, error: BaseException | None) -> None:
        """On the GUI thread, once: a service that cannot start stops the queue, and renders that
        were waiting for it are not reported one by one."""
        if error is not None:
            self._unavailable = message_for(error)
            self.close()
        if self._on_started is not None:
            self._on_started(error)

    def _remember(self, key: RenderKey, rendered: Rendered) -> None:
        self._cache[key] = rendered
        self._cache.move_to_end(key)
        while len(self._cache) > self._cache_size:
            self._cache.popitem(last=False)

    def _next_key(self) -> RenderKey | None:
        while self._wanted:
            key = self._wanted.pop(0)
            if key not in self._cache and key not in self._in_flight:
                return key
        while self._background:
            key = self._background.pop(0)
            if key in self._in_flight:
                continue
            if key in self._cache or key in self._failed:
                self._count(key)
                continue
            return key
        return None

    def _pump(self) -> None:
        while not self.closed and len(self._in_flight) < self._max_in_flight:
            key = self._next_key()
            if key is None:
                return
            self._in_flight.add(key)
            if self.port is None:
                self._finish(key, None, RuntimeError("rendering is unavailable"))
                continue
            try:
                future = self.port.submit(key)
            except Exception as err:  # the service refused (closed, broken): one message
                self._finish(key, None, err)
                continue
            future.add_done_callback(partial(self._done, key))

    def _done(self, key: RenderKey, future: Future[Rendered]) -> None:
        """On the service's thread: hand the outcome to the window's thread."""
        if not self.closed:
            self._post(lambda: self._settle(key, future))

    def _settle(self, key: RenderKey, future: Future[Rendered]) -> None:
        try:
            rendered = future.result()
        except Exception as err:  # reported through the error channel, once per key
            self._finish(key, None, err)
        else:
            self._finish(key, rendered, None)

    def _finish(self, key: RenderKey, rendered: Rendered | None,
                error: BaseException | None) -> None:
        """On the GUI thread: cache, show if still wanted, count progress, start the next."""
        self._in_flight.discard(key)
        if self.closed:
            return
        if rendered is not None:
            self._remember(key, rendered)
            if rendered.png is not None and self.cache is not None and self.port is not None \
                    and key.sample_id is not None:
                try:
                    self.cache.cache_png(key, self.port.head, rendered.png)
                except Exception:  # the cache is an optimisation; a full disk must not stop review
                    pass
        elif error is not None:
            self._failed[key] = error
        self._count(key)
        if key in self._current:
            if rendered is not None and self._on_ready is not None:
                self._on_ready(key, rendered)
            elif error is not None and self._on_error is not None:
                self._on_error(key, error)
        self._pump()

    def _count(self, key: RenderKey) -> None:
        if key in self._batch:
            self._batch.discard(key)
            self._report_progress()

    def _report_progress(self) -> None:
        if self._on_progress is not None:
            self._on_progress(*self.progress)
