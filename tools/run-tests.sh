#!/usr/bin/env bash
# The whole test suite: the layering contracts first, then pytest (Qt offscreen; the Xvfb test
# starts its own server).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
export QT_QPA_PLATFORM=offscreen
"$VENV/bin/lint-imports"
exec "$VENV/bin/python" -m pytest "$@"
