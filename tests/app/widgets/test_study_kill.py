"""Killing the study mode loses nothing and resumes where the reviewer was: every answer it showed
as given is stored, and a new process shows the first face of the reviewer's order left."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

from fapreview.core.generate import Options, Request, generate
from fapreview.review.store import Store

HERE = Path(__file__).parent


def _run(db: Path, mode: str) -> subprocess.Popen[str]:
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen"}
    return subprocess.Popen([sys.executable, str(HERE / "study_kill_target.py"), str(db), mode],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)


def test_sigkill_in_the_study_mode_loses_no_answer_and_resumes(tmp_path: Path, lexicon, library) -> None:
    db = tmp_path / "study.sqlite3"
    with Store.open(db) as store:
        store.add_result(generate(Request("depressed", options=Options(samples=3)), lexicon, library), "lena")
        store.studies.create("kill", "lena", ["1", "2"], panel=["kim"], seed=5)
        started = store.studies.start(1, "kim").session
        assert started is not None
        order = started.blind
    proc = _run(db, "answer")
    answered: list[int] = []
    assert proc.stdout is not None and proc.stderr is not None
    try:
        for line in iter(proc.stdout.readline, ""):  # "answered N", once N is stored
            answered.append(int(line.split()[1]))
            if len(answered) == 3:
                proc.send_signal(signal.SIGKILL)  # no chance to clean up or flush anything
                break
    finally:
        proc.wait(timeout=30)
    assert answered == list(order[:3]), proc.stderr.read()
    assert proc.returncode == -signal.SIGKILL
    with Store.open(db) as store:
        assert store.check().ok
        _, log, _ = store.studies.answers(1)
        assert [(a.number, a.label, a.intensity, a.confidence) for a in log] == [
            (n, "depressed", 3, 4) for n in order[:3]]  # key 1: the first choice, depressed
        assert all(a.seconds is not None and a.seconds >= 0 for a in log)
    done = _run(db, "resume")
    out, err = done.communicate(timeout=60)
    assert done.returncode == 0, err
    assert out == f"on screen {order[3]}: kill: blind phase: face 4 of {len(order)}\n"
