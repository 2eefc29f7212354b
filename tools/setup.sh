#!/usr/bin/env bash
# Idempotent set-up for a Debian/Ubuntu machine: system packages (apt-get, with sudo when not
# root), a Python >= 3.11 virtual environment in .venv, the pinned packages of requirements.lock and
# fapreview itself. A second run installs nothing. Needs only bash, apt and coreutils, so it runs
# on a minimal Debian (debootstrap --variant=minbase), which has neither make nor Python.
set -euo pipefail
cd "$(dirname "$0")/.."

VENV=${VENV:-.venv}
SYSTEM_PACKAGES=(
  # OpenGL on the CPU (EGL by default, OSMesa as the fallback)
  libgl1 libegl1 libegl-mesa0 libgl1-mesa-dri libosmesa6
  # `import pyrender` needs it, through pyglet
  libxrender1
  # Qt, even offscreen
  libx11-6 libxkbcommon0 libfontconfig1 libfreetype6 libglib2.0-0 libdbus-1-3
  # Qt in a real window (xcb)
  libxkbcommon-x11-0 libxcb-cursor0 libxcb-icccm4 libxcb-image0 libxcb-keysyms1
  libxcb-render-util0 libxcb-render0 libxcb-shape0 libxcb-util1 libxcb-xkb1
  # a real window in tests, and the source of the head asset's build script
  xvfb xauth assimp-testmodels
  # the review store on a server: the tests start a throwaway PostgreSQL cluster of their own
  # (/usr/lib/postgresql/NN/bin); the cluster the package makes need not run
  postgresql
  # the browser parts (the web study, the glTF export's checks): a headless browser the tests drive,
  # and libatomic for Playwright's own Node (its driver), which a minimal Debian 12 lacks
  chromium libatomic1
)

say() { printf 'setup: %s\n' "$*"; }

as_root() {
  if [ "$(id -u)" -eq 0 ]; then "$@"
  elif command -v sudo >/dev/null 2>&1; then sudo "$@"
  else say "need root to run: $*  (install sudo or run as root)"; exit 1
  fi
}

installed() {  # a package, or Ubuntu's t64 rename of it, is installed
  local p
  for p in "$1" "${1}t64"; do
    if dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then return 0; fi
  done
  return 1
}

pick_python() {  # $PYTHON if set (e.g. PYTHON=python3.13 VENV=.venv-3.13), else the first found
  local c
  for c in ${PYTHON:-python3.11 python3.12 python3.13 python3}; do
    if command -v "$c" >/dev/null 2>&1 &&
       "$c" -c 'import sys, venv, ensurepip; sys.exit(sys.version_info < (3, 11))' 2>/dev/null; then
      command -v "$c"; return 0
    fi
  done
  return 1
}

missing=()
if command -v dpkg-query >/dev/null 2>&1; then
  for p in "${SYSTEM_PACKAGES[@]}"; do installed "$p" || missing+=("$p"); done
  PY=$(pick_python || true)
  if [ -z "$PY" ]; then missing+=(python3 python3-venv); fi
  # Node.js and npm from Debian, unless the machine has its own (NodeSource's nodejs carries npm)
  command -v node >/dev/null 2>&1 || missing+=(nodejs)
  command -v npm >/dev/null 2>&1 || missing+=(npm)
  if [ ${#missing[@]} -gt 0 ]; then
    say "installing system packages: ${missing[*]}"
    command -v apt-get >/dev/null 2>&1 || { say "no apt-get here: install ${missing[*]} yourself"; exit 1; }
    as_root apt-get update -qq ||
      { say "apt-get update failed: check the network and /etc/apt/sources.list, then run again"; exit 1; }
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" ||
      { say "apt-get could not install: ${missing[*]} (see its message above)"; exit 1; }
  fi
else
  say "no dpkg here (not Debian or Ubuntu): install the equivalents of ${SYSTEM_PACKAGES[*]} yourself"
fi

PY=$(pick_python) || { say "no Python >= 3.11 with venv found${PYTHON:+ (PYTHON=$PYTHON)} (on Ubuntu 22.04: apt-get install python3.11 python3.11-venv)"; exit 1; }

if [ ! -x "$VENV/bin/python" ]; then
  say "creating $VENV with $PY"
  "$PY" -m venv "$VENV"
fi

stamp="$VENV/.fapreview-installed"
want=$(cat requirements.lock pyproject.toml | sha256sum | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  say "installing the pinned Python packages into $VENV"
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-deps -r requirements.lock ||
    { say "pip could not install requirements.lock from PyPI (no network, or a proxy to set?)"; exit 1; }
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-deps --no-build-isolation -e . ||
    { say "pip could not install fapreview itself into $VENV"; exit 1; }
  echo "$want" > "$stamp"
fi

# The npm packages of the browser parts (tools/npm/package-lock.json): jsPsych, three.js, the glTF
# validator. npm ci installs exactly the lock; a stamp keeps a second run from reinstalling.
npm_dir=tools/npm
npm_stamp="$npm_dir/node_modules/.fapreview-installed"
npm_want=$(cat "$npm_dir/package.json" "$npm_dir/package-lock.json" | sha256sum | cut -d' ' -f1)
if [ ! -f "$npm_stamp" ] || [ "$(cat "$npm_stamp")" != "$npm_want" ]; then
  command -v npm >/dev/null 2>&1 || { say "no npm here: install Node.js and npm, then run again"; exit 1; }
  say "installing the pinned npm packages into $npm_dir/node_modules"
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error >/dev/null) ||
    { say "npm could not install $npm_dir/package-lock.json from the npm registry (no network, or a proxy to set?)"; exit 1; }
  echo "$npm_want" > "$npm_stamp"
fi
