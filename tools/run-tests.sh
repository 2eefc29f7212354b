#!/usr/bin/env bash
# The README's test command: set up what is missing (tools/setup.sh, idempotent), then the whole
# test suite: the layering contracts, ruff and mypy (tools/lint.py) first, then pytest (Qt
# offscreen; the Xvfb test starts its own server). Needs nothing but bash and apt on a minimal
# Debian or Ubuntu.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
VENV=${VENV:-.venv}
export QT_QPA_PLATFORM=offscreen
"$VENV/bin/lint-imports"
"$VENV/bin/python" tools/lint.py
exec "$VENV/bin/python" -m pytest "$@"
