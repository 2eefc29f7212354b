"""A panel on a real server: twenty reviewer processes judging at once, each as its own role, and
the server stopped and started again under a loop of verdicts. Every acknowledged verdict is
stored exactly once; no reviewer ever sees an error while the server is up."""

from __future__ import annotations

import subprocess
import time
from collections import Counter

import pytest

from pg_server import Panel
from review_helpers import HERE, PYTHON, make_result
from fapreview.review.rights import grant
from fapreview.review.store import Store

REVIEWERS, EACH, CANDIDATES = 20, 500, 10


def test_twenty_reviewers_at_once_lose_nothing(pg: Panel) -> None:
    name = pg.new_database()
    url = pg.url(name)
    with Store.open(url) as admin:
        admin.add_result(make_result(candidates=CANDIDATES, samples=2), "lead")
    roles = [f"rev{i:02d}" for i in range(REVIEWERS)]
    for role in roles:
        grant(url, role)
    start = time.monotonic()
    done = subprocess.run([PYTHON, str(HERE / "panel_writer.py"), str(EACH), str(CANDIDATES),
                           *(pg.url(name, role) for role in roles)],
                          capture_output=True, text=True, timeout=600)
    elapsed = time.monotonic() - start
    lines = done.stdout.splitlines()
    assert done.returncode == 0 and not done.stderr, done.stdout + done.stderr
    assert sorted(lines) == sorted(f"done {role} {EACH}" for role in roles)
    with Store.open(url) as admin:
        history = admin.history()
        assert len(history) == REVIEWERS * EACH
        assert Counter(v.comment for v in history) == Counter(
            f"{role} #{i}" for role in roles for i in range(EACH))
        assert len({v.uuid for v in history}) == REVIEWERS * EACH
        assert admin.check().ok  # the tallies the trigger kept equal a recount of the log
        assert sum(r.tally.reviewers for r in admin.candidates()) == REVIEWERS * CANDIDATES
    print(f"{REVIEWERS} x {EACH} verdicts in {elapsed:.1f} s")


@pytest.mark.parametrize("mode", ["immediate", "fast"])
def test_a_server_restart_loses_and_duplicates_nothing(pg: Panel, mode: str) -> None:
    """The server stopped (as by a crash, or by its administrator) and started again while a
    reviewer's loop records 400 verdicts: the loop sees one-line errors while it is down, sends
    each failed verdict again with its UUID, and every verdict is stored exactly once."""
    url = pg.url(pg.new_database())
    with Store.open(url) as admin:
        admin.add_result(make_result(candidates=5, samples=2), "lead")
    proc = subprocess.Popen([PYTHON, str(HERE / "retrying_writer.py"), url, "anna", "400", "5"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1)
    assert proc.stdout is not None
    lines: list[str] = []
    for line in proc.stdout:
        lines.append(line)
        if sum(1 for seen in lines if seen.startswith("stored")) == 100:
            break
    pg.server.stop(mode)
    time.sleep(1.0)
    pg.server.start()
    lines += proc.stdout.read().splitlines(keepends=True)  # with what proc.stdout has buffered
    err = proc.stderr.read() if proc.stderr else ""
    proc.wait(timeout=300)
    assert proc.returncode == 0, err
    stored = [line.split() for line in lines if line.startswith("stored")]
    errors = [line for line in lines if line.startswith("error")]
    assert sorted(int(parts[4]) for parts in stored) == list(range(400))
    assert errors and all(line.count("\n") == 1 for line in errors)
    assert all("review server" in line and "try again" in line for line in errors), errors[:3]
    with Store.open(url) as admin:
        history = admin.history(reviewer="anna")
        assert [v.comment for v in history] == [f"anna #{i}" for i in range(400)]
        assert sorted(v.id for v in history) == sorted(int(parts[1]) for parts in stored)
        assert admin.check().ok
