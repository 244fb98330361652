#!/usr/bin/env bash
# CTest: export real takes of several rigs onto the four bodies with reference joint positions, then load each GLB
# in three.js GLTFLoader (headless chromium) and compare (tools/node/gltf_three_check.mjs).
# Exit 77 (skipped) with a message when Node, chromium or the pinned packages are absent.
# Usage: three_check.sh EXPORT_HELPER OUT_DIR TOOLS_NODE_DIR
set -euo pipefail
helper="$1" out="$2" tools="$3"
node="${NODE:-node}"
if ! command -v "$node" >/dev/null 2>&1; then
  echo "Node.js not found: three.js check skipped (scripts/install-deps.sh installs nodejs and the pinned packages)"
  exit 77
fi
rm -rf "$out"
"$helper" "$out"
"$node" "$tools/gltf_three_check.mjs" "$out"
