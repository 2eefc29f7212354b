#!/usr/bin/env bash
# The README's main command: set up what is missing (tools/setup.sh, idempotent), then the expert
# review app. The app needs a desktop session (X11 or Wayland).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
VENV=${VENV:-.venv}
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ] && [ "${QT_QPA_PLATFORM:-}" != "offscreen" ]; then
  echo "run: no display (neither DISPLAY nor WAYLAND_DISPLAY is set): the review app needs a desktop session." >&2
  echo "run: on a headless machine try: xvfb-run -a bash tools/run-app.sh   (or use the command line: .venv/bin/fapreview --help)" >&2
  exit 1
fi
exec "$VENV/bin/python" -m fapreview.app "$@"
