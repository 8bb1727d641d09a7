#!/usr/bin/env bash
# Set up a fresh Debian 12 machine and build LAMMPS 4 Feb 2025 with USER-LUBROUGH compiled in.
# Steps: Debian packages (tools/setup-debian.sh), the verified LAMMPS source (tools/fetch-lammps.sh,
# cached outside the repository), CMake configure and build into ./build (ccache in ~/.cache/ccache).
# Environment: LAMMPS_SOURCE_DIR=<tree> uses an existing LAMMPS 4 Feb 2025 tree instead of the download;
# LUBROUGH_SKIP_SETUP=1 skips the apt step; LUBROUGH_JOBS sets the parallel build jobs (default: nproc);
# LUBROUGH_BUILD_DIR=<dir> builds into <dir> instead of ./build and LUBROUGH_CMAKE_ARGS adds CMake
# options (e.g. a second build with the batched law at SSE2 width only:
# LUBROUGH_BUILD_DIR=build-sse2 LUBROUGH_CMAKE_ARGS=-DLUBROUGH_SIMD=SSE2 bash tools/build.sh);
# LUBROUGH_PREFIX=<P> installs after the build (cmake --install <build dir> --prefix <P>: P/bin/lmp,
# P/lib/liblammps.so, the Python module in P/lib/python3/dist-packages).
# Output: the compiler's output goes to <build dir>.log; the terminal gets CMake's progress, a line per
# 10 % with the elapsed seconds (per 25 % when stdout is not a terminal, e.g. CI), a line naming the
# file being compiled when the percentage stays put for 60 s (300 s), and on an error the log's tail.
set -euo pipefail
prefix=""
if [ -n "${LUBROUGH_PREFIX:-}" ]; then
  prefix=$(realpath -m -- "$LUBROUGH_PREFIX")    # relative to the caller's directory
fi
cd "$(dirname "$0")/.."

start=$(date +%s)
SECONDS=0    # the progress lines' elapsed time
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

# progress: reads the build's output and prints a line each time CMake's percentage ("[ 42%]" of the
# Makefile generator, "[123/456]" of Ninja) passes a multiple of $step, and, when it stays put for
# $beat s (a long compilation), a line that names the file compiling last started
step=10 beat=60
[ -t 1 ] || { step=25; beat=300; }
progress() {
  local line pct=0 shown=0 said=$SECONDS file=""
  while :; do
    if IFS= read -r -t 5 line; then
      if [[ $line =~ ^\[\ *([0-9]+)%\] ]]; then
        pct=${BASH_REMATCH[1]}
      elif [[ $line =~ ^\[([0-9]+)/([0-9]+)\] ]]; then
        pct=$((100 * BASH_REMATCH[1] / BASH_REMATCH[2]))
      fi
      if [[ $line =~ Building\ [A-Z+]+\ object\ .*/([^/]+)\.o$ ]]; then
        file=${BASH_REMATCH[1]}
      fi
    elif [ $? -le 128 ]; then
      break    # end of the output (a timeout returns > 128)
    fi
    if [ $((pct / step)) -gt $((shown / step)) ] && [ "$pct" -lt 100 ]; then
      printf 'build: [%3d%%] %5d s\n' "$pct" "$SECONDS"
      shown=$pct said=$SECONDS
    elif [ $((SECONDS - said)) -ge "$beat" ] && [ -n "$file" ]; then
      printf 'build: [%3d%%] %5d s, still compiling (last started: %s)\n' "$pct" "$SECONDS" "$file"
      said=$SECONDS
    fi
  done
}
# ccache's hits and misses in this build (its stats log: the cache's totals count concurrent builds too)
statslog=$(realpath -m -- "$bdir/ccache-stats.log")
: > "$statslog"
echo "build: compiling with $jobs jobs (full log: ${logs}.log)"
# the build's own exit status decides (PIPESTATUS[0]), not tee's or the progress filter's
set +e
CCACHE_STATSLOG="$statslog" cmake --build "$bdir" -j "$jobs" 2>&1 | tee "${logs}.log" | progress
status=("${PIPESTATUS[@]}")
set -e
if [ "${status[0]}" -ne 0 ]; then
  tail -n 60 "${logs}.log" >&2
  echo "build: compilation failed with exit status ${status[0]} (tail of ${logs}.log above)" >&2
  exit 1
fi
if [ "${status[1]}" -ne 0 ]; then
  echo "build: WARNING: writing ${logs}.log failed; the log is incomplete" >&2
fi
end=$(date +%s)
hits=$(grep -cxE "(direct|preprocessed)_cache_hit" "$statslog" || true)
miss=$(grep -cx "cache_miss" "$statslog" || true)
cached=""
if [ $((hits + miss)) -gt 0 ]; then
  cached=", $hits of $((hits + miss)) compilations from ccache"
fi
echo "build: done in $((end - start)) s$cached ($bdir/lmp, $bdir/liblammps.so, $bdir/python/lammps)"
if [ -n "$prefix" ]; then
  cmake --install "$bdir" --prefix "$prefix" > "${logs}-install.log" 2>&1 \
    || { tail -n 40 "${logs}-install.log" >&2; echo "build: install into $prefix failed (tail of ${logs}-install.log above)" >&2; exit 1; }
  pydir=$(sed -n 's/^LUBROUGH_PYTHON_INSTALL_DIR:[A-Z]*=//p' "$bdir/CMakeCache.txt")
  case "$pydir" in /*) ;; *) pydir="$prefix/$pydir" ;; esac
  echo "build: installed $prefix/bin/lmp and the Python module $pydir/lammps (PYTHONPATH=$pydir)"
fi
