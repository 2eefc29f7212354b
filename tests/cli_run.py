"""The command line run in this process: ``fapreview.cli.main.main(argv)`` with its output
captured, giving what ``subprocess.run`` gives (the exit status, stdout, stderr).

Why: each ``python -m fapreview`` costs a fresh interpreter importing the package (0.5-1 s on
this machine), which is the price of testing the process, not the command. The process itself is
tested where it is the subject (a ``python -m fapreview`` per test file that needs one, the wheel's
``fapreview`` script in ``tests/test_wheel.py``). argparse's refusals end in ``SystemExit``, which
is turned back into the exit status a shell would see.
"""

from __future__ import annotations

import contextlib
import io
import subprocess
from collections.abc import Sequence

from fapreview.cli.main import main


def run_main(argv: Sequence[str]) -> subprocess.CompletedProcess[str]:
    """``fapreview ARGV`` in this process: its status and what it printed."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as stop:  # argparse: status 2 and its usage line on stderr
            code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    return subprocess.CompletedProcess(["fapreview", *argv], code, out.getvalue(), err.getvalue())
