#!/usr/bin/env bash
# Install the Debian packages LubRough needs (compiler, CMake, Open MPI, Eigen, googletest, libyaml,
# ccache and Debian's Python stack). Idempotent: when everything is present it only checks and exits.
# Usage: bash tools/setup-debian.sh        (as root, or with sudo available)
set -euo pipefail

PKGS=(g++ make cmake ccache pkg-config xz-utils ca-certificates
      libopenmpi-dev openmpi-bin libeigen3-dev googletest libgtest-dev libgmock-dev libyaml-dev
      python3 python3-numpy python3-scipy python3-matplotlib python3-mdanalysis python3-pytest
      python3-yaml python3-tqdm python3-pymbar)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
done

if dpkg-query -W -f='${Status}\n' python3-lammps 2>/dev/null | grep -q '^install ok installed$'; then
  echo "setup: WARNING: Debian's python3-lammps is installed; it shadows the project's LAMMPS Python" >&2
  echo "setup:          module (it reports version 20210929). Remove it: apt-get remove python3-lammps" >&2
fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PKGS[@]} Debian packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq || { echo "setup: apt-get update failed (no network to the Debian archive?)" >&2; exit 1; }
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null \
  || { echo "setup: apt-get install failed for: ${missing[*]}" >&2; exit 1; }
echo "setup: done"
