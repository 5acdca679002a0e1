#!/usr/bin/env bash
# Installs the Debian 12 packages shoal builds with, and any named as arguments (a benchmark's
# tools: scripts/bench-api.sh asks for wrk), only those that are missing. Run by build.sh,
# sanitize.sh and the benchmark scripts; safe to run again.
set -euo pipefail

SHOAL_PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libmuparser-dev libcli11-dev nlohmann-json3-dev libcpp-httplib-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-matplotlib python3-jsonschema python3-h5py curl
  libhdf5-dev
  libimgui-dev libglfw3-dev libosmesa6-dev libstb-dev fonts-dejavu-core xvfb xauth
  chromium libturbojpeg0-dev libwebsocketpp-dev libasio-dev
  libopenmpi-dev openmpi-bin libzstd-dev zlib1g-dev parallel
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
  "$@"
)

missing=()
for p in "${SHOAL_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "shoal: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
