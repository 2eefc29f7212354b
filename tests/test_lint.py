"""The linters of the test command (``tools/lint.py``, run by ``tools/run-tests.sh`` before
pytest) catch the kind of fault that reached main unseen: a name used after its definition was
removed (``TABLES`` in ``sqlite_check.py``, a NameError on ``db check``'s error path)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUFF = Path(sys.executable).parent / "ruff"


def test_the_test_command_lints_before_pytest() -> None:
    script = (ROOT / "tools" / "run-tests.sh").read_text("utf-8")
    assert script.index("tools/lint.py") < script.index("-m pytest")


def test_ruff_with_the_projects_settings_finds_a_removed_name(tmp_path: Path) -> None:
    source = (ROOT / "fapreview" / "review" / "engine" / "sqlite_check.py").read_text("utf-8")
    fixed = 'return [f"SQLite cannot open it: {err}"], []'
    assert fixed in source
    broken = tmp_path / "sqlite_check.py"
    broken.write_text(source.replace(fixed, 'return [f"SQLite cannot open it: {err}"], list(TABLES)'))
    done = subprocess.run([str(RUFF), "check", "--config", str(ROOT / "pyproject.toml"),
                           "--output-format", "concise", str(broken)],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 1 and "F821 Undefined name `TABLES`" in done.stdout, done.stdout
