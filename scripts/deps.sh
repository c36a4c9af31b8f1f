#!/bin/sh
# Install the Debian packages boomdyn needs, if any are missing.  Idempotent:
# does nothing when everything is present.  As root it runs apt-get; otherwise
# it names the missing packages and the command to install them, and fails.
# Usage: scripts/deps.sh [extra-package ...]   (e.g. the benchmark's libmujoco-dev)
# (`make bench` adds libmujoco-dev, `make fuzz` clang and libclang-rt-14-dev)
set -eu
PKGS="build-essential pkg-config libsundials-dev libsuitesparse-dev libyaml-dev liblapacke-dev check cmake gnuplot-nox parallel $*"
missing=""
for p in $PKGS; do
  st=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  case "$st" in
    *"install ok installed"*) ;;
    *) missing="$missing $p" ;;
  esac
done
if [ -z "$missing" ]; then
  echo "deps: all packages present"
  exit 0
fi
if [ "$(id -u)" -eq 0 ]; then
  echo "deps: installing:$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing
else
  echo "deps: missing Debian packages:$missing" >&2
  echo "deps: install them with: sudo apt-get install$missing" >&2
  exit 1
fi
