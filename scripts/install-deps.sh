#!/usr/bin/env bash
# Installs the Debian packages MotionWave builds with, when any is missing. Safe to run again.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libsqlite3-dev libfast-float-dev nlohmann-json3-dev libcli11-dev libssl-dev
  libflann-dev liblz4-dev libceres-dev
  libgtest-dev
  librsvg2-bin  # rsvg-convert: `laban render --format png` turns the staff SVG into a picture
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "Installing: ${missing[*]}" >&2
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "need root (or sudo) to apt-get install ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
