#!/usr/bin/env bash
# Obtain the LAMMPS source LubRough is built against: Debian's source package
# lammps 20250204+dfsg.1-2 (LAMMPS "4 Feb 2025"), verified by SHA256, unpacked into a cache outside the
# repository. Prints the path of the unpacked tree on its last line. Reuses a verified cache.
#
# The deb-src entry for Debian trixie is derived from this machine's own Debian archive entry
# (/etc/apt/sources.list.d/*.sources or /etc/apt/sources.list); no host name is written here.
set -euo pipefail

VERSION="20250204+dfsg.1-2"
ORIG="lammps_20250204+dfsg.1.orig.tar.xz"
SHA256="3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7"
TOPDIR="lammps-4Feb2025"
CACHE="${LUBROUGH_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/lubrough}"
DEST="$CACHE/$TOPDIR"

die() { echo "fetch-lammps: ERROR: $*" >&2; exit 1; }
log() { echo "fetch-lammps: $*" >&2; }

if [ -f "$DEST/.lubrough-verified" ] && [ -f "$DEST/src/version.h" ]; then
  log "using cached tree $DEST"
  echo "$DEST"
  exit 0
fi

mkdir -p "$CACHE"
cd "$CACHE"

if [ ! -f "$ORIG" ] || ! echo "$SHA256  $ORIG" | sha256sum -c --status; then
  rm -f "$ORIG"
  # Derive a deb-src entry for trixie from the machine's Debian archive entry.
  uri=""
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    uri=$(awk '/^URIs:/{u=$2} /^Suites:/{ if ($0 !~ /security/ && u ~ /debian/) {print u; exit}}' "$f")
    [ -n "$uri" ] && break
  done
  if [ -z "$uri" ] && [ -f /etc/apt/sources.list ]; then
    uri=$(awk '$1=="deb" && $0 !~ /security/ && $2 ~ /debian/ {print $2; exit}' /etc/apt/sources.list)
  fi
  [ -n "$uri" ] || die "no Debian archive entry found in /etc/apt/sources.list{,.d}; cannot derive a deb-src entry"
  listdir="$CACHE/apt"
  mkdir -p "$listdir/lists/partial" "$listdir/sources.list.d"
  cat > "$listdir/sources.list.d/trixie-src.sources" <<SRC
Types: deb-src
URIs: $uri
Suites: trixie
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  # A private apt state: the system's lists and sources stay untouched.
  APT_OPTS=(-o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$listdir/sources.list.d"
            -o "Dir::State::Lists=$listdir/lists" -o "Dir::Cache=$listdir/cache"
            -o "APT::Sandbox::User=root" -o "Debug::NoLocking=1")
  mkdir -p "$listdir/cache/archives/partial"
  log "downloading lammps $VERSION source from the Debian archive (trixie)"
  apt-get "${APT_OPTS[@]}" update -qq >&2 || die "apt-get update of the trixie deb-src entry failed (no network to the Debian archive?)"
  # The .dsc of this version may answer 404 while the tarballs download: do not trust the exit code,
  # check the tarball and its hash instead.
  apt-get "${APT_OPTS[@]}" source --download-only "lammps=$VERSION" >&2 || true
  [ -f "$ORIG" ] || die "$ORIG was not downloaded (no network, or the archive no longer has lammps $VERSION)"
  echo "$SHA256  $ORIG" | sha256sum -c --status || { mv -f "$ORIG" "$ORIG.bad"; die "SHA256 mismatch for $ORIG (kept as $ORIG.bad); expected $SHA256"; }
fi

log "unpacking $ORIG"
rm -rf "$DEST" "$DEST.tmp"
mkdir -p "$DEST.tmp"
tar -xJf "$ORIG" -C "$DEST.tmp" || die "unpacking $ORIG failed"
[ -f "$DEST.tmp/$TOPDIR/src/version.h" ] || die "$ORIG does not contain $TOPDIR/src/version.h"
mv "$DEST.tmp/$TOPDIR" "$DEST"
rmdir "$DEST.tmp"
touch "$DEST/.lubrough-verified"
log "LAMMPS source ready in $DEST"
echo "$DEST"
