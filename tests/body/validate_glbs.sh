#!/usr/bin/env bash
# CTest: export real takes of every rig onto the four bodies and run the Khronos glTF validator on each file.
# Exit 77 (skipped) with a message when Node or the pinned validator is absent.
# Usage: validate_glbs.sh EXPORT_HELPER OUT_DIR TOOLS_NODE_DIR
set -euo pipefail
helper="$1" out="$2" tools="$3"
node="${NODE:-node}"
if ! command -v "$node" >/dev/null 2>&1; then
  echo "Node.js not found: glTF validation skipped (scripts/install-deps.sh installs nodejs, npm and the validator)"
  exit 77
fi
if [[ ! -f "$tools/node_modules/gltf-validator/package.json" ]]; then
  echo "gltf-validator not installed in $tools: skipped (run scripts/install-deps.sh)"
  exit 77
fi
rm -rf "$out"
"$helper" "$out"
shopt -s nullglob
files=("$out"/*.glb)
[[ ${#files[@]} -gt 0 ]] || { echo "no GLB was exported"; exit 1; }
echo "validating ${#files[@]} files"
"$node" "$tools/validate_glb.js" "${files[@]}"
