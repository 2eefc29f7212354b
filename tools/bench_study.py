"""Benchmark of recognition studies (not a timed test): figures beside a baseline measured in the
same run, since these machines are shared and noisy.

* Storing one answer (durable, SQLite and PostgreSQL) against recording one verdict on the same
  store, interleaved (a verdict is one statement; an answer a transaction of a few, which checks
  the protocol); and the study mode's last key -> the answer stored and the next face known
  (``StudySession.press``: the answer and the reviewer's progress read back). Targets: an answer
  under 5 ms on either engine (a verdict's target on the file), the key under 20 ms (a face then
  renders in ~100 ms).
* Listing 10,000 candidates with their status under ``recognised>=0.6+majority`` (1,000 samples
  tested by 5 reviewers) against the same listing under the verdict policy alone. Target: under
  100 ms, as the listing's.
* ``study report`` of 20 reviewers x 60 faces (1,000 bootstrap resamples per coefficient, four
  figures) against the same report without its figures.

Run: ``.venv/bin/python -m tools.bench_study`` (``--quick`` for a smaller run).
"""

from __future__ import annotations

import random
import statistics
import sys
import tempfile
import time
from functools import partial
from pathlib import Path
from typing import Any

from fapreview.app.adapters.study_store import StudyAdapter
from fapreview.app.model.study_session import StudySession
from fapreview.review.db import utc_now
from fapreview.review.store import Store
from fapreview.review.study.report import build_report
from tools.bench_store import _ms, _result, _summary, fill, pg_server

ANSWER_TARGET_MS = 5.0
KEY_TARGET_MS = 20.0
LIST_TARGET_MS = 100.0


def _study(store: Store, candidates: int = 30, samples: int = 2) -> int:
    store.add_result(_result(999, candidates, samples), "lena")
    first = store.candidates()[-candidates].id
    return store.studies.create("bench", "lena", [str(first + i) for i in range(candidates)], seed=1)


def bench_answers(store: Store, n: int, engine: str) -> float:
    """Answers and verdicts interleaved; the answer's p50."""
    sid = _study(store)
    numbers = [t.number for t in store.studies.get(sid).trials]
    answer_times, verdict_times = [], []
    for i in range(n):
        who, number = f"r{i // len(numbers)}", numbers[i % len(numbers)]
        answer_times.append(_ms(partial(store.studies.answer, sid, number, who, label="term999",
                                        intensity=3, confidence=3, seconds=1.0)))
        verdict_times.append(_ms(partial(store.record_verdict, who, f"{i % 30 + 1}", "approve")))
    a, v = statistics.median(answer_times), statistics.median(verdict_times)
    _report(f"store one answer ({engine:<10})   answer   {_summary(answer_times)}",
            f"{_summary(verdict_times)}   (one verdict)", a / v,
            f"p50 < {ANSWER_TARGET_MS:g} ms", a < ANSWER_TARGET_MS)
    return a


def _report(first: str, baseline: str, ratio: float, target: str, ok: bool) -> None:
    """A figure's three lines: it, its baseline, the ratio and the target met or missed."""
    indent = " " * 33
    print(first)
    print(f"{indent}baseline {baseline}")
    print(f"{indent}ratio {ratio:5.2f}x; target {target}: {'OK' if ok else 'MISSED'}")


def bench_key(store: Store, n: int) -> float:
    """The study mode's last key: answer stored, progress read back, the next face chosen."""
    sid = _study(store)
    times: list[float] = []
    for r in range(max(1, n // 60)):
        session = StudySession(StudyAdapter(store), sid, f"key{r}")
        while not session.done and session.trial is not None and session.trial.phase == "blind" \
                and len(times) < n:
            session.press("1")
            session.press("3")
            times.append(_ms(partial(session.press, "3")))
    k = statistics.median(times)
    print(f"study mode: last key -> next face chosen (sqlite)  {_summary(times)}; target < "
          f"{KEY_TARGET_MS:g} ms: {'OK' if k < KEY_TARGET_MS else 'MISSED'}")
    return k


def _bulk_answers(store: Store, sid: int, reviewers: int) -> int:
    study = store.studies.get(sid)
    for r in range(reviewers):
        store.ensure_reviewer(f"p{r}")
    rng = random.Random(3)

    def write(tx: Any) -> int:
        ids = dict(tx.execute("SELECT name, id FROM reviewers").fetchall())
        rows = [(sid, t.id, ids[f"p{r}"], "blind", rng.choice((t.intended, "none of these")), 3, 3,
                 1.0, utc_now()) for t in study.trials for r in range(reviewers)]
        tx.executemany("INSERT INTO study_answers (study_id, trial_id, reviewer_id, phase, label,"
                       " intensity, confidence, seconds, created) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)",
                       rows)
        return len(rows)

    return store.db.write(write)


def bench_listing(folder: Path, runs: int, tested: int) -> float:
    with Store.open(folder / "listing.sqlite3") as store:
        fill(store, 10_000, random.Random(1))
        open_ = [str(t) for t, st in store.statuses().items()  # a study tests no rejected face
                 if t.is_sample and st.status != "rejected"][:tested]
        sid = store.studies.create("listing", "anna", open_, seed=2)
        answers = _bulk_answers(store, sid, 5)
    with Store.open(folder / "listing.sqlite3", readonly=True) as reader:
        policy = "majority+recognised>=0.6"
        study = [_ms(lambda: reader.candidates(policy=policy)) for _ in range(runs)]
        plain = [_ms(lambda: reader.candidates(policy="majority")) for _ in range(runs)]
        approved = sum(1 for r in reader.candidates(policy="recognised>=0.6") if r.status == "approved")
    s, p = statistics.median(study), statistics.median(plain)
    print(f"list 10000 + status, {policy} ({answers} answers on {tested} samples; "
          f"{approved} candidates recognised)")
    _report(f"{'':33}store    median {s:7.3f} ms", f"median {p:7.3f} ms   (majority alone)", s / p,
            f"< {LIST_TARGET_MS:g} ms", s < LIST_TARGET_MS)
    return s


def bench_report(folder: Path, reviewers: int) -> float:
    with Store.open(folder / "report.sqlite3") as store:
        sid = _study(store, 30, 2)
        _bulk_answers(store, sid, reviewers)
        data = store.studies.report_data(sid)
    study, log = data.study, data.log
    start = time.perf_counter()
    files = build_report(data)
    full = time.perf_counter() - start
    start = time.perf_counter()
    build_report(data, figures=False)
    bare = time.perf_counter() - start
    print(f"study report, {reviewers} reviewers x {len(study.trials)} faces ({len(log)} answers, "
          f"{len(files)} files)  {full:6.2f} s; without the figures {bare:6.2f} s")
    return full


def run_postgres(n: int) -> float:
    from fapreview.review.rights import init_server
    server = pg_server()
    try:
        server.start()
        url = server.create_database("answers")
        init_server(url)
        with Store.open(url) as store:
            return bench_answers(store, n, "postgresql")
    finally:
        server.remove()


def main(argv: list[str] | None = None) -> int:
    quick = "--quick" in (sys.argv[1:] if argv is None else argv)
    n, runs = (120, 5) if quick else (600, 15)
    with tempfile.TemporaryDirectory(prefix="fapreview-bench-study-") as tmp:
        folder = Path(tmp)
        with Store.open(folder / "answers.sqlite3") as store:
            answer = bench_answers(store, n, "sqlite")
        with Store.open(folder / "key.sqlite3") as store:
            key = bench_key(store, n // 2)
        listing = bench_listing(folder, runs, 1000)
        bench_report(folder, 10 if quick else 20)
    server = run_postgres(n)
    ok = max(answer, server) < ANSWER_TARGET_MS and key < KEY_TARGET_MS and listing < LIST_TARGET_MS
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
