#!/usr/bin/env bash
# The main job. Until the review app exists: a demonstration of the generator on the paper's examples.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
exec "$VENV/bin/python" -m fapreview.cli.demo "$@"
