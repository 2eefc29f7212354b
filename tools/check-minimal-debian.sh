#!/usr/bin/env bash
# Run the README's test command in a minimal Debian (debootstrap --variant=minbase: no make, no
# Python), as a new user would with nothing but the repository. Not part of the test suite (it
# downloads a system and every package); run it as root after changing the set-up:
#   bash tools/check-minimal-debian.sh bookworm|trixie [DIR]
# DIR (default /var/tmp/fapreview-chroots) keeps the chroot between runs; the checkout is copied in
# afresh each time (tracked and untracked files, not .venv). Where this machine reaches PyPI
# (and npm) through a proxy with its own certificate authority, the host's bundle ($PIP_CERT) goes
# with it, for pip and for npm.
set -euo pipefail
suite=${1:?usage: check-minimal-debian.sh bookworm|trixie [DIR]}
base=${2:-/var/tmp/fapreview-chroots}
root="$base/$suite"
src=$(cd "$(dirname "$0")/.." && pwd)
say() { printf 'check-minimal-debian: %s\n' "$*"; }

[ "$(id -u)" -eq 0 ] || { say "needs root (debootstrap, chroot, mount)"; exit 1; }
command -v debootstrap >/dev/null || { say "installing debootstrap"; apt-get install -y -qq debootstrap; }
if [ ! -x "$root/bin/bash" ]; then
  say "debootstrap --variant=minbase $suite into $root"
  mkdir -p "$base"
  debootstrap --variant=minbase "$suite" "$root" http://deb.debian.org/debian >"$base/$suite.log"
fi
for m in proc sys dev dev/pts; do mountpoint -q "$root/$m" || mount --bind "/$m" "$root/$m"; done
trap 'for m in dev/pts dev sys proc; do umount "$root/$m" 2>/dev/null || true; done' EXIT
cp /etc/resolv.conf "$root/etc/resolv.conf"
cert=${PIP_CERT:-}
if [ -n "$cert" ] && [ -f "$cert" ]; then cp "$cert" "$root/root/host-ca.crt"; fi

rm -rf "$root/root/work/main" && mkdir -p "$root/root/work/main"
(cd "$src" && git ls-files -co --exclude-standard | tar -cf - -T -) | tar -xf - -C "$root/root/work/main"
[ -d "$src/../shared" ] && rm -rf "$root/root/work/shared" && cp -r "$src/../shared" "$root/root/work/shared"

say "bash tools/run-tests.sh in $suite ($(cat "$root/etc/debian_version"))"
chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
  ${cert:+PIP_CERT=/root/host-ca.crt NODE_EXTRA_CA_CERTS=/root/host-ca.crt npm_config_cafile=/root/host-ca.crt} /bin/bash -c 'cd /root/work/main && bash tools/run-tests.sh -q -p no:cacheprovider'
