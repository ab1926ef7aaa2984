#!/usr/bin/env bash
# Installs every Debian 12 package that imutrace needs to build, test, benchmark and run.
# Idempotent: packages already present are skipped. Works as root or through sudo.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  clang-format
  # The fuzz targets: clang with libFuzzer and the sanitizers' runtime (only a recommendation of clang),
  # and llvm-symbolizer by the name the sanitizers look for (llvm's, not llvm-14's), which gives
  # a sanitizer's report its files and lines.
  clang libclang-rt-14-dev llvm
  libeigen3-dev nlohmann-json3-dev libcli11-dev libbenchmark-dev nettle-dev libmatio-dev
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-charts-dev qt6-svg-dev
  libgl-dev libglx-dev libgl1-mesa-dri
  libvtk9-dev
  xvfb xauth
  # The Debian package (packaging/dev.sh deb): manual pages, and the checks of the package, its
  # desktop entry and its metainfo.
  help2man lintian desktop-file-utils appstream file
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
