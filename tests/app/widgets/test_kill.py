"""Killing the app loses nothing: every verdict it showed as given is in the database."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

from fapreview.review.store import Store

HERE = Path(__file__).parent


def test_sigkill_after_verdicts_loses_none(tmp_path: Path) -> None:
    db = tmp_path / "review.sqlite3"
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    proc = subprocess.Popen([sys.executable, str(HERE / "kill_target.py"), str(db)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    stored: list[str] = []
    try:
        assert proc.stdout is not None
        while len(stored) < 3:
            line = proc.stdout.readline()
            assert line, proc.stderr.read() if proc.stderr else "the app ended early"
            if line.startswith("approve "):
                stored.append(line.split()[1])
        proc.send_signal(signal.SIGKILL)  # no chance to clean up or flush anything
    finally:
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    with Store.open(db) as store:
        assert store.check().ok
        given = {f"{v.target[0]}/{v.target[1]}" for v in store.history(reviewer="kim")
                 if v.verdict == "approve"}
    assert set(stored) <= given and len(stored) == 3
