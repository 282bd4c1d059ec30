#!/usr/bin/env bash
# Shared set-up for scripts/demo and scripts/test: installs the Debian packages cfplan
# needs (only those missing, non-interactively), then configures and builds.
#   scripts/setup.sh BUILD_DIR [extra cmake arguments...]
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config ccache git
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libnlopt-dev libnlopt-cxx-dev coinor-libipopt-dev
  libfcl-dev libcgal-dev
  libgtest-dev libbenchmark-dev
  libjs-three
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest python3-matplotlib
)

# Extra packages for one caller only (scripts/fuzz: clang libclang-rt-14-dev).
read -r -a EXTRA <<< "${CFPLAN_EXTRA_PACKAGES:-}"
PACKAGES+=("${EXTRA[@]}")

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "cfplan setup: installing ${missing[*]}" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$1"
shift
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
# CFPLAN_NO_BUILD=1: configure only (the caller builds the targets it needs).
if [ "${CFPLAN_NO_BUILD:-0}" = "1" ]; then exit 0; fi
# Two jobs: the machines this runs on have two cores; CGAL units need about 1 GiB each.
echo "cfplan setup: building every target in $build" >&2
cmake --build "$build" -j "${CFPLAN_JOBS:-2}"
