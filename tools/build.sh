#!/usr/bin/env bash
# Set up a fresh Debian 12 machine and build LAMMPS 4 Feb 2025 with USER-LUBROUGH compiled in.
# Steps: Debian packages (tools/setup-debian.sh), the verified LAMMPS source (tools/fetch-lammps.sh,
# cached outside the repository), CMake configure and build into ./build (ccache in ~/.cache/ccache).
# Environment: LAMMPS_SOURCE_DIR=<tree> uses an existing LAMMPS 4 Feb 2025 tree instead of the download;
# LUBROUGH_SKIP_SETUP=1 skips the apt step; LUBROUGH_JOBS sets the parallel build jobs (default: nproc);
# LUBROUGH_BUILD_DIR=<dir> builds into <dir> instead of ./build and LUBROUGH_CMAKE_ARGS adds CMake
# options (e.g. a second build with the batched law at SSE2 width only:
# LUBROUGH_BUILD_DIR=build-sse2 LUBROUGH_CMAKE_ARGS=-DLUBROUGH_SIMD=SSE2 bash tools/build.sh).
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
bdir="${LUBROUGH_BUILD_DIR:-build}"
logs="${bdir%/}"    # the logs beside it: build-configure.log, build.log
read -r -a cargs <<< "${LUBROUGH_CMAKE_ARGS:-}"
cmake -S . -B "$bdir" -DLAMMPS_SOURCE_DIR="$src" "${cargs[@]}" > "${logs}-configure.log" 2>&1 || { cat "${logs}-configure.log" >&2; echo "build: CMake configure failed (log above)" >&2; exit 1; }
grep -E "^-- LubRough" "${logs}-configure.log" || true
cmake --build "$bdir" -j "$jobs" > "${logs}.log" 2>&1 || { tail -n 60 "${logs}.log" >&2; echo "build: compilation failed (tail of ${logs}.log above)" >&2; exit 1; }
end=$(date +%s)
echo "build: done in $((end - start)) s ($bdir/lmp, $bdir/liblammps.so, $bdir/python/lammps)"
if command -v ccache >/dev/null; then ccache -s 2>/dev/null | grep -E "Hits|Misses" | head -2 | sed 's/^/build: ccache /' || true; fi
