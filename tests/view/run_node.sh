#!/bin/sh
# Runs a browser test script with Node, or exits 77 (CTest's skip) saying what is missing: node, Debian's
# chromium, or the pinned playwright-core in tools/node (scripts/install-deps.sh installs all three).
node_bin=$(command -v node || command -v nodejs)
if [ -z "$node_bin" ]; then echo "SKIP: node is not installed (scripts/install-deps.sh installs it)"; exit 77; fi
chromium_bin=${MW_CHROMIUM:-/usr/bin/chromium}
if [ ! -x "$chromium_bin" ]; then echo "SKIP: $chromium_bin is absent (apt-get install chromium)"; exit 77; fi
if [ ! -d "$MW_NODE_MODULES/playwright-core" ]; then
  echo "SKIP: playwright-core is not in $MW_NODE_MODULES (run scripts/install-deps.sh, or npm ci in tools/node)"
  exit 77
fi
MW_CHROMIUM=$chromium_bin exec "$node_bin" "$@"
