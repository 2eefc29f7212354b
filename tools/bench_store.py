"""Benchmark of the review store on both engines (not a timed test): prints figures and their ratio
to a baseline measured side by side in the same run, since these machines are shared and noisy.

* Recording one verdict, durable (SQLite: WAL, synchronous=FULL; PostgreSQL: fsync and
  synchronous_commit on, the server's defaults), median p50 and p99, against the floor of a bare
  INSERT + COMMIT of one row on the same engine (PostgreSQL: on the store's own connection:
  BEGIN, INSERT, COMMIT, as psycopg sends an INSERT and a commit; a single autocommitted INSERT,
  which is how the store sends a verdict, is shown too). Targets: SQLite median under 5 ms;
  PostgreSQL p50 at most 1.5 x its bare INSERT + COMMIT. The ratio depends on how long the disk
  takes to flush a commit: a slow flush hides the store's own work.
* Listing 10,000 candidates with their review status (majority policy, 4 samples each, ~20,000
  verdicts), against a bare SELECT of the same rows without status. Target: under 100 ms.
* The same listing as a reviewer sees it (no peeking, ``migrations/0007``): through
  ``Store.as_reviewer`` on a file, through the reviewer's own role on a server (row-level security
  and the store's sight), against the lead's listing interleaved with it. Target: under 100 ms too.
* On a server, one verdict recorded by a reviewer's role (held to its own name by row-level
  security), against the same verdict recorded by the superuser, interleaved.

PostgreSQL runs on a throwaway cluster in /tmp (``tests/review/pg_server.py``: Debian's
``postgresql`` package, a Unix socket only), started and removed by the benchmark.

Run: ``.venv/bin/python -m tools.bench_store`` (or ``make bench``); ``--quick`` for a smaller run.
"""

from __future__ import annotations

import argparse
import importlib.util
import random
import sqlite3
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

from fapreview.core.generate import Result
from fapreview.core.jsonio import result_from_dict
from fapreview.core.review_terms import Verdict
from fapreview.review.db import utc_now
from fapreview.review.store import Store

VERDICT_TARGET_MS = 5.0
VERDICT_TARGET_RATIO = 1.5
LIST_TARGET_MS = 100.0
#: A GUI timer asks data_version() four times a second: it must cost next to nothing.
POLL_TARGET_MS = 5.0
#: wait_for_change(0.2) with nothing changing returns after its timeout, not much later.
WAIT_S, WAIT_LIMIT_S = 0.2, 2.0
ROOT = Path(__file__).resolve().parents[1]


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
    q = statistics.quantiles(times, n=100)
    return f"p50 {statistics.median(times):7.3f} ms  p90 {q[89]:7.3f} ms  p99 {q[98]:7.3f} ms"


def bench_verdicts(store: Store, baseline: Callable[[], object], n: int, engine: str,
                   floor: Callable[[], object] | None = None) -> float:
    """Interleaved, so both see the same disk and the same neighbours; the ratio of the p50s.
    ``floor``: a single autocommitted INSERT (one message), shown beside the baseline."""
    store.add_result(_result(0, 50, 2), "anna")
    verdicts: tuple[Verdict, ...] = ("approve", "reject", "skip")
    store_times, base_times, floor_times = [], [], []
    for i in range(n):
        target = f"{i % 50 + 1}" if i % 2 else f"{i % 50 + 1}/{i % 2 + 1}"  # samples from 1
        store_times.append(_ms(partial(store.record_verdict, f"r{i % 3}", target, verdicts[i % 3], "c", 1.0)))
        base_times.append(_ms(baseline))
        if floor is not None:
            floor_times.append(_ms(floor))
    s, b = statistics.median(store_times), statistics.median(base_times)
    ok = s < VERDICT_TARGET_MS if engine == "sqlite" else s / b <= VERDICT_TARGET_RATIO
    goal = f"median < {VERDICT_TARGET_MS:g} ms" if engine == "sqlite" else f"p50 <= {VERDICT_TARGET_RATIO}x"
    print(f"record one verdict ({engine:<10})  store    {_summary(store_times)}")
    print(f"                                 baseline {_summary(base_times)}   (bare INSERT + COMMIT)")
    if floor_times:
        print(f"                                 floor    {_summary(floor_times)}   (one autocommitted "
              f"INSERT: {s / statistics.median(floor_times):4.2f}x)")
    print(f"                                 ratio {s / b:5.2f}x (p99 {_p99(store_times) / _p99(base_times):4.2f}x); "
          f"target {goal}: {'OK' if ok else 'MISSED'}")
    return s if engine == "sqlite" else s / b


def _p99(times: list[float]) -> float:
    return statistics.quantiles(times, n=100)[98]


def fill(store: Store, candidates: int, rng: random.Random) -> tuple[list[int], int]:
    """10,000 candidates in requests of 100 and two verdicts each on average (bulk, set-up only)."""
    for r in range(candidates // 100):
        store.add_result(_result(r, 100, 4), "anna")
    for name in ("anna", "bob", "carl"):
        store.ensure_reviewer(name)

    def bulk(tx: Any) -> tuple[list[int], int]:
        reviewers = [r[0] for r in tx.execute("SELECT id FROM reviewers")]
        samples = {(c, i): s for s, c, i in tx.execute("SELECT id, candidate_id, idx FROM samples")}
        ids = [r[0] for r in tx.execute("SELECT id FROM candidates ORDER BY id")]
        rows = []
        for cid in ids:
            for who in rng.sample(reviewers, 2):
                sample = rng.choice([None, None, 0, 1])
                rows.append((who, cid, None if sample is None else samples[cid, sample],
                             rng.choice(("approve", "reject", "skip")), utc_now()))
        tx.executemany("INSERT INTO verdicts (reviewer_id, candidate_id, sample_id, action, verdict,"
                       " created) VALUES (?, ?, ?, 'verdict', ?, ?)", rows)
        return ids, len(rows)

    return store.db.write(bulk)


def bench_listing(reader: Store, ids: list[int], verdicts: int, runs: int, engine: str) -> float:
    rng = random.Random(2)

    def baseline() -> list[Any]:
        return reader.db.read(lambda tx: tx.execute(
            "SELECT c.id, c.request_id, c.key, q.term, c.pair_a1, c.pair_a2, c.k, c.l"
            " FROM candidates c JOIN requests q ON q.id = c.request_id ORDER BY c.id").fetchall())

    listed = reader.candidates()
    assert len(listed) == len(ids), len(listed)
    store_times, base_times = [], []
    for _ in range(runs):
        store_times.append(_ms(reader.candidates))
        base_times.append(_ms(baseline))
    filtered = [_ms(lambda: reader.candidates(status="approved")) for _ in range(max(3, runs // 3))]
    detail = [_ms(lambda: reader.candidate(rng.choice(ids))) for _ in range(runs)]
    window = [_ms(lambda: reader.statuses("anna")) for _ in range(max(3, runs // 3))]
    s, b = statistics.median(store_times), statistics.median(base_times)
    counts = {st: sum(1 for r in listed if r.status == st) for st in ("approved", "rejected", "pending")}
    print(f"list {len(ids)} + status ({engine:<10})  store    median {s:7.3f} ms   {counts}, {verdicts} verdicts")
    print(f"                                 baseline median {b:7.3f} ms   (bare SELECT, no status)")
    print(f"                                 ratio {s / b:5.2f}x; target < {LIST_TARGET_MS:g} ms: "
          f"{'OK' if s < LIST_TARGET_MS else 'MISSED'}")
    print(f"list --status approved           store    median {statistics.median(filtered):7.3f} ms")
    print(f"one candidate's details          store    median {statistics.median(detail):7.3f} ms")
    print(f"statuses of all candidates and samples (a window's list, {len(ids) * 5} targets)"
          f"  median {statistics.median(window):7.3f} ms")
    return s


def bench_blind_listing(lead: Store, reviewer: Store, runs: int, engine: str) -> float:
    """The listing as a reviewer reads it, interleaved with the lead's; the reviewer's median."""
    mine, theirs = [], []
    for _ in range(runs):
        mine.append(_ms(reviewer.candidates))
        theirs.append(_ms(lead.candidates))
    s, b = statistics.median(mine), statistics.median(theirs)
    hidden = sum(1 for r in reviewer.candidates() if not r.tally.reviewers)
    print(f"list as a reviewer ({engine:<10})  store    median {s:7.3f} ms   ({hidden} candidates "
          f"without a tally for {reviewer.viewer})")
    print(f"                                 lead     median {b:7.3f} ms   ratio {s / b:5.2f}x; "
          f"target < {LIST_TARGET_MS:g} ms: {'OK' if s < LIST_TARGET_MS else 'MISSED'}")
    return s


def bench_role_verdicts(role: Store, admin: Store, n: int) -> float:
    """One verdict by a reviewer's role against the same by the superuser, interleaved."""
    mine, theirs = [], []
    for i in range(n):
        target = f"{i % 50 + 1}"
        verdict: Verdict = "approve" if i % 2 == 0 else "reject"
        mine.append(_ms(partial(role.record_verdict, "anna", target, verdict)))
        theirs.append(_ms(partial(admin.record_verdict, "bob", target, verdict)))
    s, b = statistics.median(mine), statistics.median(theirs)
    print(f"record one verdict as a role       store    {_summary(mine)}")
    print(f"                                 superuser {_summary(theirs)}   ratio {s / b:5.2f}x")
    return s / b


def bench_polling(store: Store, engine: str, stop: Callable[[], None] | None = None,
                  start: Callable[[], None] | None = None) -> bool:
    """What a window's timer costs (data_version, 200 calls), what waiting for a change with
    none coming takes (wait_for_change, from tests/review/test_changes.py), and, on a server that
    is stopped (``stop``, then ``start``), that data_version still answers at once."""
    store.data_version()
    polls = [_ms(store.data_version) for _ in range(200)]
    t0 = time.monotonic()
    store.wait_for_change(WAIT_S)
    waited = time.monotonic() - t0
    ok = statistics.median(polls) < POLL_TARGET_MS and WAIT_S * 0.75 < waited < WAIT_LIMIT_S
    print(f"poll data_version ({engine:<10})      median {statistics.median(polls):7.3f} ms "
          f"(p99 {_p99(polls):.3f}); target < {POLL_TARGET_MS:g} ms; wait_for_change({WAIT_S:g}) "
          f"with no change: {waited:.3f} s (target {WAIT_S * 0.75:g}-{WAIT_LIMIT_S:g} s)")
    if stop is not None and start is not None:
        stop()
        try:
            down = _ms(store.data_version)
        finally:
            start()
        print(f"poll data_version, server stopped       {down:7.3f} ms (target < 500 ms)")
        ok = ok and down < 500
    return ok


def run_sqlite(folder: Path, n: int, runs: int) -> bool:
    base = sqlite3.connect(folder / "baseline.sqlite3", isolation_level=None)
    base.execute("PRAGMA journal_mode = WAL")
    base.execute("PRAGMA synchronous = FULL")
    base.execute("CREATE TABLE t (id INTEGER PRIMARY KEY, v TEXT, at TEXT)")

    def baseline() -> None:
        base.execute("BEGIN IMMEDIATE")
        base.execute("INSERT INTO t (v, at) VALUES (?, ?)", ("approve", utc_now()))
        base.execute("COMMIT")

    with Store.open(folder / "verdicts.sqlite3") as store:
        verdict_ms = bench_verdicts(store, baseline, n, "sqlite")
        polled = bench_polling(store, "sqlite")
    base.close()
    with Store.open(folder / "listing.sqlite3") as store:
        ids, count = fill(store, 10_000, random.Random(1))
    with Store.open(folder / "listing.sqlite3", readonly=True) as reader:
        list_ms = bench_listing(reader, ids, count, runs, "sqlite")
        blind_ms = bench_blind_listing(reader, reader.as_reviewer("anna"), runs, "sqlite")
    return verdict_ms < VERDICT_TARGET_MS and max(list_ms, blind_ms) < LIST_TARGET_MS and polled


def pg_server() -> Any:
    """A throwaway PostgreSQL server with its defaults (fsync and synchronous_commit on), made by
    the tests' own helper (tests/review/pg_server.py); not started yet."""
    spec = importlib.util.spec_from_file_location("pg_server", ROOT / "tests" / "review" / "pg_server.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.Server(settings=())


def run_postgres(n: int, runs: int) -> bool:
    from fapreview.review.rights import grant, init_server
    try:
        server = pg_server()
    except RuntimeError as err:
        print(f"PostgreSQL: not measured ({err})")
        return False
    try:
        server.start()
        print(f"PostgreSQL {server.version} in {server.folder} (Unix socket, fsync on)")
        urls = [server.create_database(name) for name in ("verdicts", "listing")]
        for url in urls:
            init_server(url)
        with Store.open(urls[0]) as store:
            store.db.write(lambda tx: tx.execute(
                "CREATE TABLE bench_baseline (id BIGINT GENERATED BY DEFAULT AS IDENTITY PRIMARY KEY,"
                " v TEXT, at TEXT)"))

            insert = "INSERT INTO bench_baseline (v, at) VALUES (?, ?)"

            def baseline() -> None:  # BEGIN, INSERT, COMMIT: psycopg's INSERT + commit()
                store.db.write(lambda tx: tx.execute(insert, ("approve", utc_now())))

            def floor() -> None:
                store.db.write_one(insert, ("approve", utc_now()))

            ratio = bench_verdicts(store, baseline, n, "postgresql", floor)
            grant(urls[0], "anna")
            with Store.open(server.url("verdicts", "anna")) as role:
                bench_role_verdicts(role, store, n // 2)
            polled = bench_polling(store, "postgresql", lambda: server.stop("fast"), server.start)
        with Store.open(urls[1]) as store:
            ids, count = fill(store, 10_000, random.Random(1))
        grant(urls[1], "anna")
        with Store.open(urls[1], readonly=True) as reader, \
                Store.open(server.url("listing", "anna"), readonly=True) as anna:
            list_ms = bench_listing(reader, ids, count, runs, "postgresql")
            blind_ms = bench_blind_listing(reader, anna, runs, "postgresql")
    finally:
        server.remove()
    return ratio <= VERDICT_TARGET_RATIO and max(list_ms, blind_ms) < LIST_TARGET_MS and polled


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions (same sizes)")
    parser.add_argument("--engine", choices=("both", "sqlite", "postgresql"), default="both",
                        help="measure one engine only (default: both, side by side)")
    parser.add_argument("--dir", help="where to put the SQLite databases (default: a temporary "
                                      "folder on the same disk as the checkout, in .bench/)")
    args = parser.parse_args(argv if argv is not None else [])
    root = Path(args.dir) if args.dir else ROOT / ".bench"
    root.mkdir(parents=True, exist_ok=True)
    n, runs = (200, 5) if args.quick else (1000, 15)
    print(f"review store benchmark: SQLite {sqlite3.sqlite_version}, databases in {root}")
    ok = True
    if args.engine != "postgresql":
        with tempfile.TemporaryDirectory(dir=root) as tmp:
            ok = run_sqlite(Path(tmp), n, runs)
    if args.engine != "sqlite":
        ok &= run_postgres(n, runs)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
