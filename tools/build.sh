#!/usr/bin/env bash
# Set up a fresh Debian 12 machine and build LAMMPS 4 Feb 2025 with USER-LUBROUGH compiled in.
# Steps: Debian packages (tools/setup-debian.sh), the verified LAMMPS source (tools/fetch-lammps.sh,
# cached outside the repository), CMake configure and build into ./build (ccache in ~/.cache/ccache).
# Environment: LAMMPS_SOURCE_DIR=<tree> uses an existing LAMMPS 4 Feb 2025 tree instead of the download;
# LUBROUGH_SKIP_SETUP=1 skips the apt step; LUBROUGH_JOBS sets the parallel build jobs (default: nproc).
set -euo pipefail
cd "$(dirname "$0")/.."

start=$(date +%s)
if [ "${LUBROUGH_SKIP_SETUP:-0}" != "1" ]; then
  bash tools/setup-debian.sh
fi
if [ -n "${LAMMPS_SOURCE_DIR:-}" ]; then
  src="$LAMMPS_SOURCE_DIR"
else
  src=$(bash tools/fetch-lammps.sh | tail -n 1)
fi
jobs="${LUBROUGH_JOBS:-$(nproc)}"
# ccache: paths inside the checkout are hashed relative to it, so any clone (CI's included) reuses
# the cache of an earlier build in ~/.cache/ccache
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
cmake -S . -B build -DLAMMPS_SOURCE_DIR="$src" > build-configure.log 2>&1 || { cat build-configure.log >&2; echo "build: CMake configure failed (log above)" >&2; exit 1; }
grep -E "^-- LubRough" build-configure.log || true
cmake --build build -j "$jobs" > build.log 2>&1 || { tail -n 60 build.log >&2; echo "build: compilation failed (tail of build.log above)" >&2; exit 1; }
end=$(date +%s)
echo "build: done in $((end - start)) s (build/lmp, build/liblammps.so, build/python/lammps)"
if command -v ccache >/dev/null; then ccache -s 2>/dev/null | grep -E "Hits|Misses" | head -2 | sed 's/^/build: ccache /' || true; fi
