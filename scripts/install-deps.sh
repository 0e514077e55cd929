#!/usr/bin/env bash
# Installs the Debian 12 packages Gait needs to build, test and run its
# samples. Idempotent: when everything is there it only checks and exits.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git python3
  libglm-dev libflann-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libcli11-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  libglfw3-dev libimgui-dev libepoxy-dev libgl-dev
  clang libclang-rt-dev
  xvfb xdotool x11-utils
)
# The glTF validator runs on Node.js; use the machine's own if it has one.
if ! command -v npm >/dev/null 2>&1; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
