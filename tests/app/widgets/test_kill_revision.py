"""Killing the app during a revision's save loses nothing and leaves nothing half-made: the
revisions it showed as saved are in the database with their candidates and samples, and the one
killed inside its transaction is not there at all."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

from fapreview.review.store import Store

HERE = Path(__file__).parent


def _said(proc: subprocess.Popen[str]):
    """What the app prints, a line at a time, as (word, number)."""
    assert proc.stdout is not None
    for line in proc.stdout:
        word, number = line.split()
        yield word, int(number)


def test_sigkill_inside_a_revisions_transaction_stores_it_whole_or_not_at_all(tmp_path: Path) -> None:
    db = tmp_path / "review.sqlite3"
    proc = subprocess.Popen([sys.executable, str(HERE / "kill_revision_target.py"), str(db)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "QT_QPA_PLATFORM": "offscreen"})
    saved, inside = [], None
    try:
        for word, number in _said(proc):
            if word == "inside":  # mid-transaction: the rows are written, not committed
                inside = number
                break
            saved.append(number)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    assert inside is not None, proc.stderr.read() if proc.stderr else "the app ended early"
    assert proc.returncode == -signal.SIGKILL and saved == [5, 6, 7] and inside == 8
    with Store.open(db) as store:
        report = store.check()  # integrity, foreign keys, each revision's candidate and samples
        assert report.ok, report.problems
        assert report.counts["revisions"] == 3 and report.counts["candidates"] == 4 + 3
        assert [r.id for r in store.candidates()][-3:] == saved
        chain = store.lineage(saved[-1])
        assert [s.candidate_id for s in chain] == [1, *saved]
        assert [s.reason for s in chain[1:]] == ["lids, step 0", "lids, step 1", "lids, step 2"]
        for cid in saved:  # each whole: its fresh samples, as many as its parent has
            assert store.candidate(cid).row.n_samples == len(store.candidate(cid).samples) == 2
