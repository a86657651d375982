#!/usr/bin/env bash
# Installs the Debian packages Koopman Workbench needs, only those that are missing
# (idempotent: a no-op, without even apt-get update, when everything is present).
# dpkg-dev (dpkg-shlibdeps) and file are what `cpack -G DEB` needs, appstream validates the
# AppStream metadata (tests/package).
# Usage: packaging/install-deps.sh [--firmware] [--fuzz]
#   --firmware adds the AVR toolchain, --fuzz clang (libFuzzer, packaging/fuzz.sh)
set -euo pipefail
packages=(build-essential cmake pkg-config git ccache
          qt6-base-dev qt6-serialport-dev qt6-svg-dev libqcustomplot-dev
          libeigen3-dev nlohmann-json3-dev libmatio-dev libzip-dev zlib1g-dev libbenchmark-dev
          libopenblas-dev liblapacke-dev libalglib-dev
          dpkg-dev file appstream)
for flag in "$@"; do
    case "$flag" in
        --firmware) packages+=(gcc-avr avr-libc arduino-core-avr) ;;
        --fuzz) packages+=(clang) ;;
        *) echo "install-deps: unknown option $flag (--firmware, --fuzz)" >&2; exit 2 ;;
    esac
done
missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
    echo "install-deps: all ${#packages[@]} packages present"
    exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
