"""Benchmark of the review store (not a timed test): prints figures and their ratio to a baseline
measured side by side in the same run, since these machines are shared and noisy.

* Recording one verdict with durable settings (WAL, synchronous=FULL, one transaction each),
  against the floor of a bare durable SQLite commit of one row in the same folder. Target: median
  under 5 ms.
* Listing 10,000 candidates with their review status (majority policy, 4 samples each, ~20,000
  verdicts), against a bare SELECT of the same rows without status. Target: under 100 ms.

Run: ``.venv/bin/python -m tools.bench_store`` (or ``make bench``); ``--quick`` for a smaller run.
"""

from __future__ import annotations

import argparse
import random
import sqlite3
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fapreview.core.generate import Result
from fapreview.core.jsonio import result_from_dict
from fapreview.review.db import utc_now
from fapreview.review.store import Store

VERDICT_TARGET_MS = 5.0
LIST_TARGET_MS = 100.0


def _result(request: int, candidates: int, samples: int) -> Result:
    faps = {str(f): [-100 - f, 100 + f] for f in (5, 19, 20, 21, 22, 31, 32, 33, 34, 35, 36)}
    faps["3"] = [120, 230]  # open_jaw is unidirectional
    return result_from_dict({
        "request": {"term": f"term{request}", "pair": ["fear", "sadness"], "options": {"samples": samples}},
        "context": {"activation": -0.3, "evaluation": -2.5},
        "candidates": [
            {"id": f"fear{k}+sadness{request}", "pair": ["fear", "sadness"], "profiles": [k, 0],
             "faps": faps, "trace": {f: {"rule": "rule 2", "result": r} for f, r in faps.items()},
             "samples": [{"seed": k * 10 + i, "values": {f: r[0] + i for f, r in faps.items()}}
                         for i in range(samples)]}
            for k in range(candidates)
        ],
    }, "bench")


def _ms(fn: Callable[[], object]) -> float:
    start = time.perf_counter()
    fn()
    return (time.perf_counter() - start) * 1000.0


def _summary(times: list[float]) -> str:
    q = statistics.quantiles(times, n=10)
    return f"median {statistics.median(times):7.3f} ms  p90 {q[-1]:7.3f} ms"


def bench_verdicts(folder: Path, n: int) -> tuple[float, float]:
    store = Store.open(folder / "verdicts.sqlite3")
    store.add_result(_result(0, 50, 2), "anna")
    base = sqlite3.connect(folder / "baseline.sqlite3", isolation_level=None)
    base.execute("PRAGMA journal_mode = WAL")
    base.execute("PRAGMA synchronous = FULL")
    base.execute("CREATE TABLE t (id INTEGER PRIMARY KEY, v TEXT, at TEXT)")

    def baseline() -> None:
        base.execute("BEGIN IMMEDIATE")
        base.execute("INSERT INTO t (v, at) VALUES (?, ?)", ("approve", utc_now()))
        base.execute("COMMIT")

    verdicts = ("approve", "reject", "skip")
    store_times, base_times = [], []
    for i in range(n):  # interleaved, so both see the same disk and the same neighbours
        target = f"{i % 50 + 1}" if i % 2 else f"{i % 50 + 1}/{i % 2}"
        store_times.append(_ms(lambda: store.record_verdict(f"r{i % 3}", target, verdicts[i % 3], "c", 1.0)))
        base_times.append(_ms(baseline))
    store.close()
    base.close()
    s, b = statistics.median(store_times), statistics.median(base_times)
    print(f"record one verdict (durable)     store    {_summary(store_times)}")
    print(f"                                 baseline {_summary(base_times)}   (bare durable commit)")
    print(f"                                 ratio {s / b:5.2f}x; target median < {VERDICT_TARGET_MS:g} ms: "
          f"{'OK' if s < VERDICT_TARGET_MS else 'MISSED'}")
    return s, b


def bench_listing(folder: Path, candidates: int, runs: int) -> tuple[float, float]:
    path = folder / "listing.sqlite3"
    store = Store.open(path)
    per_request = 100
    for r in range(candidates // per_request):
        store.add_result(_result(r, per_request, 4), "anna")
    store.close()
    rng = random.Random(1)
    verdicts = ("approve", "reject", "skip")
    conn = sqlite3.connect(path, isolation_level=None)  # set-up only: bulk verdicts at once
    conn.execute("BEGIN")
    ids = [r[0] for r in conn.execute("SELECT id FROM candidates")]
    for name in ("anna", "bob", "carl"):
        conn.execute("INSERT OR IGNORE INTO reviewers (name, created) VALUES (?, ?)", (name, utc_now()))
    reviewers = [r[0] for r in conn.execute("SELECT id FROM reviewers")]
    rows = []
    for cid in ids:
        for who in rng.sample(reviewers, 2):
            sample = rng.choice([None, None, 0, 1])
            sid = None if sample is None else conn.execute(
                "SELECT id FROM samples WHERE candidate_id = ? AND idx = ?", (cid, sample)).fetchone()[0]
            rows.append((who, cid, sid, rng.choice(verdicts), utc_now()))
    conn.executemany("INSERT INTO verdicts (reviewer_id, candidate_id, sample_id, action, verdict,"
                     " created) VALUES (?, ?, ?, 'verdict', ?, ?)", rows)
    conn.execute("COMMIT")
    conn.close()

    reader = Store.open(path, readonly=True)
    raw = sqlite3.connect(f"file:{path}?mode=ro", uri=True)

    def baseline() -> list[Any]:
        return raw.execute(
            "SELECT c.id, c.request_id, c.key, q.term, c.pair_a1, c.pair_a2, c.k, c.l"
            " FROM candidates c JOIN requests q ON q.id = c.request_id ORDER BY c.id").fetchall()

    listed = reader.candidates()
    assert len(listed) == candidates, len(listed)
    store_times, base_times = [], []
    for _ in range(runs):
        store_times.append(_ms(reader.candidates))
        base_times.append(_ms(baseline))
    filtered = [_ms(lambda: reader.candidates(status="approved")) for _ in range(max(3, runs // 3))]
    detail = [_ms(lambda: reader.candidate(rng.choice(ids))) for _ in range(runs)]
    window = [_ms(lambda: reader.statuses("anna")) for _ in range(max(3, runs // 3))]
    reader.close()
    raw.close()
    s, b = statistics.median(store_times), statistics.median(base_times)
    counts = {st: sum(1 for r in listed if r.status == st) for st in ("approved", "rejected", "pending")}
    print(f"list {candidates} candidates + status store    {_summary(store_times)}   {counts}, {len(rows)} verdicts")
    print(f"                                 baseline {_summary(base_times)}   (bare SELECT, no status)")
    print(f"                                 ratio {s / b:5.2f}x; target < {LIST_TARGET_MS:g} ms: "
          f"{'OK' if s < LIST_TARGET_MS else 'MISSED'}")
    print(f"list --status approved           store    median {statistics.median(filtered):7.3f} ms")
    print(f"one candidate's details          store    median {statistics.median(detail):7.3f} ms")
    print(f"statuses of all candidates and samples (a window's list, {len(ids) * 5} targets)"
          f"  median {statistics.median(window):7.3f} ms")
    return s, b


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions (same sizes)")
    parser.add_argument("--dir", help="where to put the databases (default: a temporary folder "
                                      "on the same disk as the checkout, in .bench/)")
    args = parser.parse_args(argv if argv is not None else [])
    root = Path(args.dir) if args.dir else Path(__file__).resolve().parents[1] / ".bench"
    root.mkdir(parents=True, exist_ok=True)
    print(f"review store benchmark: SQLite {sqlite3.sqlite_version}, databases in {root}")
    with tempfile.TemporaryDirectory(dir=root) as tmp:
        folder = Path(tmp)
        verdict_ms, _ = bench_verdicts(folder, 100 if args.quick else 500)
        list_ms, _ = bench_listing(folder, 10_000, 5 if args.quick else 15)
    return 0 if verdict_ms < VERDICT_TARGET_MS and list_ms < LIST_TARGET_MS else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
