"""The checks the test command runs before pytest: ruff (pyflakes, bugbear and unused noqa
markers, configured in pyproject.toml) over everything, then mypy (pyproject.toml's [tool.mypy]:
strict on the core and the store, checked elsewhere) over the package, the tools, the head's build
script and the tests.

The tests import their helpers by bare names (pytest puts each test folder on ``sys.path``;
``mypy_path`` does the same for mypy), and several folders have a ``conftest.py``, which one mypy
run cannot hold twice: so every ``conftest.py`` after the first is checked in a run of its own,
with the same options, which reads the first run's cache instead of checking the package again.

Exit status 0 when everything passes, else that of the first check that failed.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def _tests() -> tuple[list[str], list[str]]:
    """(test modules and helpers, conftest files), relative to the root. The schema-3 fixture's
    maker (tests/review/data) runs against an old commit's code, not this one's."""
    found = sorted(p.relative_to(ROOT) for p in (ROOT / "tests").rglob("*.py")
                   if "data" not in p.relative_to(ROOT / "tests").parts)
    return ([str(p) for p in found if p.name != "conftest.py"],
            [str(p) for p in found if p.name == "conftest.py"])


def runs() -> list[list[str]]:
    """Each check's command line."""
    modules, conftests = _tests()
    mypy = [str(BIN / "mypy"), "--no-error-summary"]
    return ([[str(BIN / "ruff"), "check", "--quiet", "."],
             [*mypy, "fapreview", "tools", "meshes/build_head.py", *modules, *conftests[:1]]]
            + [[*mypy, c] for c in conftests[1:]])


def main() -> int:
    for argv in runs():
        code = subprocess.run(argv, cwd=ROOT).returncode
        if code:
            shown = " ".join(argv[:3]) if len(argv) < 8 else " ".join(argv[:6]) + " ..."
            print(f"lint: {shown} failed (exit {code})", file=sys.stderr)
            return code
    return 0


if __name__ == "__main__":
    sys.exit(main())
