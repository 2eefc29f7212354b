"""What the head draws for the values on screen, FAP by FAP, as the app shows it: the FAP table's
"drawn" column, the marker and list of reduced FAPs on every face (review, compare grid, editor),
and the warning before a request or a correction the head must reduce is stored.

Why here and Qt-free: the expert judges the face, so wherever a face is shown the app must say
where the head drew less (or other) than the values asked; the face computes that
(:mod:`fapreview.face.drawn`, through the render port), and this module keeps what it said, by
the values drawn, so that every view asks once and all agree. Finding it costs one deformation
and a mesh check (up to a tenth of a second when FAPs must be backed off), so a render brings its
drawing along for free, and only a face shown from the PNG cache is asked for off the GUI thread.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Iterable, Mapping
from concurrent.futures import Future
from dataclasses import dataclass

from ...core.faps import FAPS
from ...core.generate import Result
from ...core.profile import centre_values

Values = tuple[tuple[int, int], ...]  # sorted (FAP, value) pairs, as RenderKey.values holds them
#: FAPs named in a warning before "and N more".
LISTED = 6
#: Sets of values checked before a request is stored (each costs up to a tenth of a second).
CHECKED = 12


@dataclass(frozen=True)
class FapDrawn:
    """One FAP as asked and as drawn; ``change`` is the face's word for how they stand ("as
    asked", "less", "more", "filled", "not shown"), ``why`` the face's reasons in words."""

    fap: int
    asked: int
    drawn: int
    change: str
    why: str = ""

    @property
    def reduced(self) -> bool:
        return self.change != "as asked"

    @property
    def short(self) -> bool:
        """Drawn less than asked or not at all: what a request must be told before it is stored."""
        return self.change in ("less", "not shown")

    def line(self) -> str:
        """"FAP 10 raise_b_midlip: asked -772, drawn -176" (the marker's list)."""
        name = FAPS[self.fap].name
        if self.change == "not shown":
            return f"FAP {self.fap} {name}: asked {self.asked}, not shown by this head"
        if self.change == "filled":
            return f"FAP {self.fap} {name}: not asked, drawn {self.drawn} (filled)"
        return f"FAP {self.fap} {name}: asked {self.asked}, drawn {self.drawn}"


@dataclass(frozen=True)
class DrawnFace:
    """Every FAP asked (and every FAP drawn though not asked) of one set of values."""

    faps: Mapping[int, FapDrawn]

    @property
    def reduced(self) -> tuple[FapDrawn, ...]:
        return tuple(d for _f, d in sorted(self.faps.items()) if d.reduced)

    @property
    def short(self) -> tuple[FapDrawn, ...]:
        return tuple(d for _f, d in sorted(self.faps.items()) if d.short)

    def lines(self) -> tuple[str, ...]:
        """One line per FAP drawn other than asked, by FAP number."""
        return tuple(d.line() for d in self.reduced)

    def warning(self) -> str:
        """What a request or a correction must be told before it is stored ("" when the head draws
        every FAP asked as asked, or more): the FAPs drawn less, with what is drawn."""
        short = self.short
        if not short:
            return ""
        listed = ", ".join(f"{d.fap} ({d.asked} drawn as {d.drawn})" if d.change == "less"
                           else f"{d.fap} (not shown)" for d in short[:LISTED])
        more = f" and {len(short) - LISTED} more" if len(short) > LISTED else ""
        return f"the head draws {len(short)} FAP(s) less than asked: FAP {listed}{more}"


def pairs(values: Mapping[int, int] | Values) -> Values:
    """The key of a set of values: its non-zero (FAP, value) pairs, sorted."""
    items = values.items() if isinstance(values, Mapping) else values
    return tuple(sorted((int(f), int(v)) for f, v in items if v))


Ask = Callable[[Mapping[int, int]], "Future[DrawnFace]"]


class Drawings:
    """What the head draws for each set of values seen, asked of the render port once per set.

    ``ask`` is the port's :meth:`~fapreview.app.model.ports.RenderPort.drawing` (None: no head,
    nothing is known), ``post`` hands a callable to the GUI thread; listeners hear the values
    whose drawing became known."""

    def __init__(self, ask: Ask | None = None,
                 post: Callable[[Callable[[], None]], None] | None = None, size: int = 2000) -> None:
        self.ask = ask
        self.post = post or (lambda fn: fn())
        self._known: OrderedDict[Values, DrawnFace] = OrderedDict()
        self._asked: set[Values] = set()
        self._size = size
        self._listeners: list[Callable[[Values], None]] = []

    def subscribe(self, fn: Callable[[Values], None]) -> None:
        self._listeners.append(fn)

    def shown(self, values: Mapping[int, int] | Values, face: DrawnFace | None) -> None:
        """A picture of ``values`` reached the screen with its drawing (a render), or without it
        (from the PNG cache: then it is asked for, once)."""
        if face is not None:
            self.learn(values, face)
        else:
            self.of(values)

    def learn(self, values: Mapping[int, int] | Values, face: DrawnFace | None) -> None:
        """A render drew ``values`` so (its drawing came with it)."""
        if face is None:
            return
        key = pairs(values)
        fresh = key not in self._known
        self._known[key] = face
        self._known.move_to_end(key)
        while len(self._known) > self._size:
            self._known.popitem(last=False)
        if fresh:
            for fn in list(self._listeners):
                fn(key)

    def of(self, values: Mapping[int, int] | Values, *, ask: bool = True) -> DrawnFace | None:
        """What the head draws for ``values`` (None while not known: then it is asked, once, and
        the listeners hear when it is known)."""
        key = pairs(values)
        if not key:
            return DrawnFace({})
        found = self._known.get(key)
        if found is not None or not ask or self.ask is None or key in self._asked:
            return found
        self._asked.add(key)
        try:
            future = self.ask(dict(key))
        except Exception:  # the service is closing: nothing to say
            return None
        future.add_done_callback(lambda f: self._answered(key, f))
        return self._known.get(key)  # a port that answers at once (tests) is known already

    def now(self, values: Mapping[int, int], timeout: float = 30.0) -> DrawnFace | None:
        """What the head draws for ``values``, waited for (before a request or a correction is
        stored, when the expert has just asked for it); None without a head, or when the render
        service could not start (the window says why; the review goes on without pictures)."""
        key = pairs(values)
        if key in self._known:
            return self._known[key]
        if self.ask is None:
            return None
        try:
            face = self.ask(dict(key)).result(timeout)
        except Exception:  # no head to ask: nothing it could be told
            return None
        self.learn(key, face)
        return face

    def _answered(self, key: Values, future: Future[DrawnFace]) -> None:
        if future.cancelled() or future.exception() is not None:
            return  # a drawing that failed says nothing (the render says why)
        face = future.result()
        self.post(lambda: self.learn(key, face))

    def lines_of(self, values: Mapping[int, int] | Values) -> tuple[str, ...]:
        """The marker's list for a face drawn with ``values`` (empty while not known: the
        picture brings it, or :meth:`shown` asks for it)."""
        face = self.of(values, ask=False)
        return () if face is None else face.lines()

    def result_warning(self, result: Result) -> str:
        """Before a generated result is stored: what the head must reduce, per candidate's sample
        (or range centres, for a candidate without samples)."""
        sets = [(f"candidate {c.id}" + (f", sample {i + 1}" if c.samples else ""), values)
                for c in result.candidates
                for i, values in enumerate([s.values for s in c.samples] or
                                           [centre_values(c.profile.faps)])]
        return self.warning_for(sets)

    def confirmed(self, result: Result, confirm: Callable[[str], bool] | None) -> bool:
        """Whether ``result`` may be stored: nothing to reduce, nobody to ask, or ``confirm``
        (told what the head must reduce) says yes."""
        warning = "" if confirm is None else self.result_warning(result)
        return confirm is None or not warning or confirm(warning)

    def warning_for(self, value_sets: Iterable[tuple[str, Mapping[int, int]]],
                    limit: int = CHECKED) -> str:
        """Before storing: one line per set of values (named) the head must reduce, for the first
        ``limit`` sets; "" when none."""
        lines: list[str] = []
        for i, (name, values) in enumerate(value_sets):
            if i >= limit:
                break
            face = self.now(values)
            text = "" if face is None else face.warning()
            if text:
                lines.append(f"{name}: {text}")
        return "\n".join(lines)

