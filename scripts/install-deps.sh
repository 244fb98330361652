#!/usr/bin/env bash
# Installs the Debian packages MotionWave builds with, when any is missing. Safe to run again.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libsqlite3-dev libfast-float-dev nlohmann-json3-dev libcli11-dev libssl-dev
  libflann-dev liblz4-dev libceres-dev
  libgtest-dev
  libtinygltf-dev  # body/: reading body GLBs and writing glTF exports (header-only tinygltf 2.7)
  nodejs           # tests: the Khronos glTF validator (npm, pinned in tools/node/package.json)
  librsvg2-bin     # rsvg-convert: `laban render --format png` turns the staff SVG into a picture
  python3          # demo.sh and bench/view_library.py (NodeSource's nodejs does not bring it, Debian's npm does)
  sqlite3 time     # scripts/hostile.sh: compares library dumps and measures peak memory (/usr/bin/time -v)
  chromium         # tests: the viewer's browser tests (driven headless by npm playwright-core, no browser download)
  libcpp-httplib-dev  # cli/: `motionwave view`, the local HTTP server of the viewer (header-only cpp-httplib)
  libxml2-dev      # tests: the OAI-PMH engine's replies parsed and queried with XPath (view/oai.h)
  clang libclang-rt-dev  # fuzz/: one libFuzzer target per reader (clang's -fsanitize=fuzzer runtime)
)
# npm: Debian's package, unless the nodejs installed already brings npm (NodeSource's does, and conflicts with it).
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "Installing: ${missing[*]}" >&2
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "need root (or sudo) to apt-get install ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The pinned Node tools (tools/node/package-lock.json: gltf-validator, three, playwright-core), in the project folder.
tools_node="$(cd "$(dirname "$0")/.." && pwd)/tools/node"
if [ ! -f "$tools_node/node_modules/gltf-validator/package.json" ] ||
   [ ! -f "$tools_node/node_modules/three/package.json" ] ||
   [ ! -f "$tools_node/node_modules/playwright-core/package.json" ]; then
  (cd "$tools_node" && npm ci --no-audit --no-fund --loglevel=error)
fi
