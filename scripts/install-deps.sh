#!/usr/bin/env bash
# Installs every Debian package surgauto needs. Idempotent: quiet and fast when all is there.
# Usage: scripts/install-deps.sh        (run as root, or with sudo available)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libsundials-dev
  libmujoco-dev libfcl-dev liburdfdom-dev liburdfdom-headers-dev libompl-dev libassimp-dev
  libopencv-dev libpcl-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev libtinyxml2-dev libzstd-dev zstd
  konclude gringo clang libclang-rt-14-dev parallel
  slurmctld slurmd slurm-client
)
# Node and npm for the independent MCAP check (@mcap/core, tests/mcap): Debian's, unless a node is
# there already (a NodeSource nodejs brings its own npm, which Debian's npm package conflicts with).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
# Refresh the lists only if they are missing or an install fails for want of them.
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/surgauto-apt.log 2>&1; then
  $SUDO apt-get update -qq >/tmp/surgauto-apt.log 2>&1
  if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >>/tmp/surgauto-apt.log 2>&1; then
    echo "install-deps: apt-get install failed; see /tmp/surgauto-apt.log" >&2
    tail -20 /tmp/surgauto-apt.log >&2
    exit 1
  fi
fi
