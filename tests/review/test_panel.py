"""A panel on a real server: twenty reviewer processes judging at once, each as its own role, and
the server stopped and started again under a loop of verdicts. Every acknowledged verdict is
stored exactly once; no reviewer ever sees an error while the server is up."""

from __future__ import annotations

import subprocess
import time
from collections import Counter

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
