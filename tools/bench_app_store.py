"""Benchmark of the app over its store, on both engines side by side (``python -m
tools.bench_app_store``; ``make bench`` runs it too). Not a timed test: each figure beside its
baseline in the same run, on the same data, interleaved, since the machines are shared and noisy.

A review of 10,000 candidates x 4 samples (50,000 targets, ~20,000 verdicts) on an SQLite file
and on a throwaway PostgreSQL server (``tests/review/pg_server.py``, Unix socket, fsync on):

1. Start: what the app reads to show its candidate list: the summaries and statuses it reads now
   (``StoreAdapter.changes(reviewer, None)``), against what it read before (every candidate's
   details, ``candidate_details(policy=None)``, and then every status).
2. Status refresh after another reviewer's verdict: only what changed since the last look
   (``StoreAdapter.changes(reviewer, mark)``), against the full refresh it did before
   (``StoreAdapter.statuses(reviewer)``, the 342 ms of issue #11).
3. Live update: from a verdict committed in another process to its status shown in this
   process's window (the candidate list's row repainted; offscreen Qt), on the server beside the
   same on the file. Target: under 1 s.
"""

from __future__ import annotations

import argparse
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from fapreview.app.adapters.store import StoreAdapter  # after QT_QPA_PLATFORM
from fapreview.app.adapters.store_rows import item
from fapreview.core.review_terms import Target
from tools.bench_store import fill, pg_server

ROOT = Path(__file__).resolve().parents[1]
LIVE_TARGET_S = 1.0

_WRITER = r"""
import sys, time
from fapreview.review.store import Store
with Store.open(sys.argv[1]) as store:
    print("ready", flush=True)
    for line in sys.stdin:
        store.record_verdict("bob", line.strip(), "reject")
        print(time.monotonic(), flush=True)
"""


def _ms(xs: list[float]) -> str:
    return f"median {statistics.median(xs) * 1000:8.1f} ms (min {min(xs) * 1000:.1f}, n={len(xs)})"


def _timed(fn: Callable[[], Any]) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def start_and_refresh(adapter: StoreAdapter, engine: str, runs: int) -> None:
    """Figures 1 and 2, interleaved with their baselines."""
    store = adapter.store
    new, old, inc, full = [], [], [], []
    mark = adapter.changes("anna", None).mark
    other = StoreAdapter.open(adapter.location)
    ids = [r.id for r in store.candidates()]
    rng = random.Random(3)
    try:
        for _ in range(runs):
            new.append(_timed(lambda: adapter.changes("anna", None)))
            old.append(_timed(lambda: ([item(d) for d in store.candidate_details(policy=None)],
                                       adapter.statuses("anna"))))
            other.record("bob", Target(rng.choice(ids)), "approve", None, None)
            got: list[Any] = []
            inc.append(_timed(partial(lambda since, out: out.append(adapter.changes("anna", since)),
                                      mark, got)))
            mark = got[0].mark
            full.append(_timed(lambda: adapter.statuses("anna")))
    finally:
        other.close()
    print(f"1. start: the candidate list of {len(ids)} candidates ({engine})")
    print(f"   summaries + statuses (now):        {_ms(new)}")
    print(f"   every candidate's details + statuses (before): {_ms(old)}   "
          f"ratio {statistics.median(old) / statistics.median(new):.1f}x")
    print(f"2. status refresh after one verdict, {len(ids) * 5} targets ({engine})")
    print(f"   what changed since the mark (now): {_ms(inc)}")
    print(f"   full refresh (before):             {_ms(full)}   "
          f"ratio {statistics.median(full) / statistics.median(inc):.0f}x")


def live(location: str, engine: str, trials: int) -> float:
    """Figure 3: commit in a writer process -> the status in this process's window."""
    from PySide6.QtWidgets import QApplication

    from fapreview.app.model.controller import ReviewController
    from fapreview.app.widgets.errors import ErrorChannel
    from fapreview.app.widgets.window import MainWindow
    from fapreview.core.lexicon import load_lexicon
    from fapreview.core.library import load_library

    app = QApplication.instance() or QApplication([])
    controller = ReviewController(load_lexicon(), load_library(), StoreAdapter.open(location),
                                  "anna")
    controller.set_lead_view(True)  # others' verdicts show at once (no peeking hides them)
    window = MainWindow(controller, None, ErrorChannel())
    window.show()
    writer = subprocess.Popen([sys.executable, "-c", _WRITER, location], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True, bufsize=1, cwd=ROOT)
    assert writer.stdin and writer.stdout and writer.stdout.readline().strip() == "ready"
    lags = []
    try:
        for i in range(trials):
            cid = controller.items[i * 97 % len(controller.items)].id
            if controller.status(Target(cid)).status == "rejected":
                continue
            writer.stdin.write(f"{cid}\n")
            committed = float(writer.stdout.readline())
            row = window.list.tree.topLevelItem(controller.items.index(controller.catalog.by_id[cid]))
            assert row is not None
            deadline = time.monotonic() + 10
            while row.text(2) != "rejected" and time.monotonic() < deadline:
                app.processEvents()
                time.sleep(0.001)
            lags.append(time.monotonic() - committed)
            time.sleep(random.random() * 0.25)  # land anywhere in the window's poll interval
    finally:
        writer.stdin.close()
        writer.wait(30)
        window.close()
        controller.close()
    print(f"3. live update ({engine}): a verdict committed in another process -> its status in "
          f"this window's list")
    met = "OK" if max(lags) < LIVE_TARGET_S else "MISSED"
    print(f"   {_ms(lags)}, max {max(lags) * 1000:.1f} ms   target < {LIVE_TARGET_S * 1000:.0f} ms: {met}")
    return max(lags)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions (same sizes)")
    args = parser.parse_args(argv if argv is not None else [])
    runs, trials = (3, 5) if args.quick else (7, 15)
    from fapreview.review.rights import init_server
    worst = 0.0
    server = pg_server()
    with tempfile.TemporaryDirectory(dir=ROOT / ".bench" if (ROOT / ".bench").is_dir() else None) as tmp:
        try:
            server.start()
            url = server.create_database("panel")
            init_server(url)
            for engine, location in (("sqlite", str(Path(tmp) / "app.sqlite3")),
                                     ("postgresql", url)):
                adapter = StoreAdapter.open(location)
                try:
                    fill(adapter.store, 10_000, random.Random(1))
                    start_and_refresh(adapter, engine, runs)
                finally:
                    adapter.close()
            for engine, location in (("sqlite", str(Path(tmp) / "app.sqlite3")),
                                     ("postgresql", url)):
                worst = max(worst, live(location, engine, trials))
        finally:
            server.remove()
    return 0 if worst < LIVE_TARGET_S else 1


if __name__ == "__main__":
    code = main(sys.argv[1:])
    sys.stdout.flush()
    os._exit(code)  # as bench_app: no final garbage collection of PySide's objects
