"""The app model's tests, with Qt absent: they import no Qt, and the model they test is imported
here, before any test module of this folder, while PySide6 and shiboken6 (and OpenGL, the face, the
widgets and the render adapter) cannot be imported.

Why the blocker also takes those packages out of ``sys.modules`` for that import: pytest-qt imports
PySide6 when pytest starts, before any conftest below ``tests/`` is read, and a finder on
``sys.meta_path`` is never asked for a module that is loaded already. So the model's modules are
imported with the packages hidden and refused, and the packages are put back afterwards for the
widget tests that share the process. ``tests/test_layers.py`` also runs this folder in a process in
which these packages can never be imported, from its first line to its last.
"""

from __future__ import annotations

import importlib
import importlib.abc
import pkgutil
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from types import ModuleType

import pytest

#: What neither the app's model nor its tests may need.
BLOCKED = ("PySide6", "shiboken6", "OpenGL", "pyrender", "pyglet", "trimesh", "fapreview.face",
           "fapreview.app.widgets", "fapreview.app.adapters.render")
MODEL = "fapreview.app.model"
#: Imported with the model: the real store behind the tests' port, which needs no Qt either.
ALSO = ("fapreview.app.adapters.store",)


def _blocked(name: str, names: Sequence[str]) -> bool:
    return any(name == n or name.startswith(n + ".") for n in names)


class Blocker(importlib.abc.MetaPathFinder):
    """Refuses to find the blocked packages (as tests/test_layers.py does in its subprocesses)."""

    def __init__(self, names: Sequence[str]) -> None:
        self.names = tuple(names)

    def find_spec(self, fullname: str, path: object = None, target: ModuleType | None = None):
        if _blocked(fullname, self.names):
            raise ImportError(f"{fullname} is blocked: the app's model must work without it")
        return None


@contextmanager
def absent(names: Sequence[str]) -> Iterator[None]:
    """While inside, the packages ``names`` are neither loaded nor loadable."""
    hidden = {m: sys.modules.pop(m) for m in list(sys.modules) if _blocked(m, names)}
    blocker = Blocker(names)
    sys.meta_path.insert(0, blocker)
    try:
        yield
    finally:
        sys.meta_path.remove(blocker)
        sys.modules.update(hidden)


def _import_model_without_qt() -> None:
    if any(m == MODEL or m.startswith(MODEL + ".") for m in sys.modules):
        return  # an earlier test module of this run imported it: test_layers.py's run checks it
    with absent(BLOCKED):
        package = importlib.import_module(MODEL)
        for info in pkgutil.iter_modules(package.__path__, MODEL + "."):
            importlib.import_module(info.name)
        for name in ALSO:
            importlib.import_module(name)


_import_model_without_qt()

from fapreview.app.model.controller import ReviewController  # after the blocker above
from fapreview.core.generate import Options, Request


class Clock:
    """A clock the test moves by hand, so time spent on a sample is exact."""

    def __init__(self) -> None:
        self.t = 100.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture
def clock() -> Clock:
    return Clock()


@pytest.fixture
def controller(store, lexicon, library, clock) -> ReviewController:
    """Reviewer "rev" over a real store, after generating "suspicious" with 3 samples (4
    candidates, 12 targets)."""
    c = ReviewController(lexicon, library, store, "rev", clock=clock, ahead=2)
    c.generate(Request("suspicious", options=Options(samples=3)))
    return c
