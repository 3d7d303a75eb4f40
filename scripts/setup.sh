#!/usr/bin/env bash
# Installs sfx's Debian 12 dependencies (idempotent; apt as root), then configures and builds Release.
#   scripts/setup.sh            install + build into ./build
#   scripts/setup.sh --deps     install only
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake pkg-config
  libboost-dev libboost-program-options-dev libboost-iostreams-dev libboost-filesystem-dev
  libopenmesh-dev libcgal-dev libgmp-dev libmpfr-dev
  libyaml-cpp-dev nlohmann-json3-dev catch2 libeigen3-dev libtbb-dev libsqlite3-dev zlib1g-dev
  libgudhi-dev libhera-dev
  libxxhash-dev libspectra-dev
  clang libclang-rt-14-dev
  chromium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup.sh: missing packages (${missing[*]}); run as root to install them" >&2
    exit 2
  fi
  echo "setup.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

[ "${1:-}" = "--deps" ] && exit 0

build="${SFX_BUILD_DIR:-$here/build}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release ${SFX_CMAKE_ARGS:-}
cmake --build "$build" -j "$(nproc)"
