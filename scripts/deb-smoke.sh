#!/usr/bin/env bash
# The .deb on a fresh Debian 12: build the package (cpack -G DEB), make a
# minimal bookworm root (debootstrap --variant=minbase, from the mirror apt
# already uses here), install the package there with its dependencies
# (apt-get install ./hestia_*.deb in a chroot), and run `hestia demo` in it:
# exit 0 and its summary line, or this script fails. Needs root (debootstrap,
# chroot) and the network to the Debian mirror; takes several minutes
# (docs/install.md has a measured run). Not part of .ci/run.
#
# Usage: scripts/deb-smoke.sh [BUILD_DIR]   (default: build, configured
#        as the README says; it is built first)
# Environment: HESTIA_SMOKE_KEEP=1 keeps the root (its path is printed).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
t0=$(date +%s)
log() { echo "deb-smoke: [+$(( $(date +%s) - t0 ))s] $*"; }
[ "$(id -u)" -eq 0 ] || { echo "deb-smoke: needs root (debootstrap, chroot); run it with sudo" >&2; exit 2; }
[ -f "$build/CMakeCache.txt" ] || { echo "deb-smoke: $build is not a configured build folder (see README)" >&2; exit 2; }
if ! command -v debootstrap >/dev/null; then
  log "installing debootstrap"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap
fi

log "building and packaging $build"
cmake --build "$build" --target hestia hestia-full hestia_rules_state  # what the package holds
rm -f "$build"/package/hestia_*.deb
(cd "$build" && cpack -G DEB >/dev/null)
deb=$(ls "$build"/package/hestia_*.deb)
log "package $deb ($(du -h "$deb" | cut -f1)), depends: $(dpkg-deb -f "$deb" Depends)"

# The mirror of this host's apt sources (deb822 or one-line format).
mirror=$(grep -rhoE '^(URIs:[[:space:]]*|deb[[:space:]]+)https?://[^[:space:]]+/debian/?([[:space:]]|$)' \
  /etc/apt/sources.list /etc/apt/sources.list.d/ 2>/dev/null | grep -oE 'https?://[^[:space:]]+' | head -1 || true)
mirror=${mirror:-http://deb.debian.org/debian}
security=${mirror%/debian*}/debian-security
root=$(mktemp -d /var/tmp/hestia-deb-smoke.XXXXXX)
chmod 755 "$root"  # a root folder as debootstrap expects (apt drops to user _apt in it)
cleanup() {
  umount "$root/proc" 2>/dev/null || true
  if [ "${HESTIA_SMOKE_KEEP:-}" = 1 ]; then log "root kept in $root"; else rm -rf "$root"; fi
}
trap cleanup EXIT

log "debootstrap --variant=minbase bookworm $root $mirror"
debootstrap --variant=minbase bookworm "$root" "$mirror" >"$root.debootstrap.log" 2>&1 \
  || { tail -20 "$root.debootstrap.log"; exit 1; }
rm -f "$root.debootstrap.log"
# As on this host: bookworm with its updates and security suites, so the
# library versions the package was built against are there.
cat >"$root/etc/apt/sources.list" <<SOURCES
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
SOURCES
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
cp "$deb" "$root/tmp/"
in_root() { chroot "$root" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 "$@"; }

log "apt-get install ./$(basename "$deb") in the fresh root"
in_root apt-get update -q >/dev/null
in_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
  "/tmp/$(basename "$deb")" >"$root/tmp/apt.log" 2>&1 || { tail -30 "$root/tmp/apt.log"; exit 1; }
log "installed: $(in_root dpkg-query -W -f='${Package} ${Version}' hestia); root $(du -sxh "$root" | cut -f1)"

log "hestia demo in the fresh root"
set +e
out=$(in_root sh -c 'cd /tmp && hestia demo' 2>&1)
rc=$?
set -e
echo "$out" | tail -4
[ "$rc" -eq 0 ] || { echo "deb-smoke: FAIL: hestia demo exited $rc" >&2; exit 1; }
grep -q '^summary: medication done at 09:03:00; video_call done at 09:08:00' <<<"$out" \
  || { echo "deb-smoke: FAIL: no summary line in hestia demo's output" >&2; exit 1; }
in_root test -s /tmp/hestia-demo.png || { echo "deb-smoke: FAIL: hestia demo drew no picture" >&2; exit 1; }
in_root sh -c 'cd /tmp && hestia query "current_prolog_flag(saved_program, true)"' >/dev/null \
  || { echo "deb-smoke: FAIL: the installed hestia did not start from its saved rules state" >&2; exit 1; }
log "ok"
