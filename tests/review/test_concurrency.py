"""Real processes on one database (a file, or a server's database): a writer killed with SIGKILL
loses nothing it reported stored, and two writers at once both get everything recorded with no
"database is locked"."""

from __future__ import annotations

import signal
import subprocess
from pathlib import Path

from review_helpers import HERE, PYTHON, make_result, raw_connection
from fapreview.review.store import Store

WRITER = str(HERE / "verdict_writer.py")


def _writer(db: Path | str, reviewer: str, count: int, candidates: int, start: Path | None = None) -> subprocess.Popen[str]:
    args = [PYTHON, WRITER, str(db), reviewer, str(count), str(candidates)] + ([str(start)] if start else [])
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1)


def _stored(lines: list[str]) -> list[tuple[int, str, str, str]]:
    out = []
    for line in lines:
        parts = line.split()
        if len(parts) == 5 and parts[0] == "stored":
            out.append((int(parts[1]), parts[2], parts[3], parts[4]))
    return out


def test_sigkill_mid_way_loses_nothing_reported(target: Path | str) -> None:
    """Three writers killed at different points; every line a writer printed (after its commit)
    names a verdict that is in the database, and at most the one in flight is unreported."""
    db_path = target
    with Store.open(db_path) as store:
        store.add_result(make_result(candidates=5, samples=2), "anna")
    reported: list[tuple[int, str, str, str]] = []
    for round_, kill_after in enumerate((1, 25, 60)):
        proc = _writer(db_path, f"killed{round_}", 100_000, 5)
        assert proc.stdout is not None
        lines: list[str] = []
        for line in proc.stdout:
            lines.append(line)
            if line.startswith("stored") and len(lines) > kill_after:
                proc.send_signal(signal.SIGKILL)
                break
        # lines printed before the kill are still in the pipe, or already in proc.stdout's buffer
        # (communicate() would read the pipe behind that buffer's back and miss them)
        rest = proc.stdout.read()
        proc.wait(timeout=30)
        assert proc.returncode == -signal.SIGKILL
        reported += _stored(lines + rest.splitlines())
    assert len(reported) >= 1 + 25 + 60
    conn = raw_connection(store)
    try:
        if store.engine == "sqlite":  # a server checks itself; its check is store.check() below
            assert conn.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
        stored = {r[0]: r[1:] for r in conn.execute("SELECT id, verdict, comment FROM verdicts")}
    finally:
        conn.close()
    for vid, _target, verdict, i in reported:
        assert vid in stored and stored[vid][0] == verdict and stored[vid][1].endswith(f" #{i}")
    assert 0 <= len(stored) - len(reported) <= 3  # one commit per writer may race its kill
    with Store.open(db_path) as store:  # and the database is fine to go on with
        store.record_verdict("anna", "1", "approve")
        assert store.check().ok


def test_two_writers_at_once_record_everything(target: Path | str, tmp_path: Path) -> None:
    db_path = target
    with Store.open(db_path) as store:
        store.add_result(make_result(candidates=10, samples=2), "anna")
    start = tmp_path / "go"
    procs = [_writer(db_path, name, 500, 10, start) for name in ("left", "right")]
    for proc in procs:
        assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
    start.touch()
    outputs = [proc.communicate(timeout=120) for proc in procs]
    for proc, (out, err) in zip(procs, outputs, strict=True):
        assert proc.returncode == 0, err
        assert "locked" not in err and "locked" not in out
        assert len(_stored(out.splitlines())) == 500
    with Store.open(db_path, readonly=True) as store:
        history = store.history()
        assert len(history) == 1000
        assert {v.reviewer for v in history} == {"left", "right"}
        for name in ("left", "right"):
            mine = [v for v in history if v.reviewer == name]
            assert [v.comment for v in mine] == [f"{name} #{i}" for i in range(500)]
        assert store.check().ok
