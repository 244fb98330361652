// Runs the Khronos glTF validator on GLB files: one line per file with its error, warning, info and hint counts.
// Exit status 1 when any file has an error, 77 when the validator is not installed (CTest reads it as skipped).
// Usage: node tools/node/validate_glb.js FILE.glb...
'use strict';
const fs = require('fs');
const path = require('path');

let validator;
try {
  validator = require(path.join(__dirname, 'node_modules', 'gltf-validator'));
} catch (e) {
  console.log('gltf-validator is not installed in tools/node (run scripts/install-deps.sh); skipped');
  process.exit(77);
}

async function main() {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: node validate_glb.js FILE.glb...');
    process.exit(2);
  }
  let failed = 0;
  for (const file of files) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const report = await validator.validateBytes(bytes, { maxIssues: 100 });
    const issues = report.issues;
    console.log(`${path.basename(file)}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
                `${issues.numInfos} infos, ${issues.numHints} hints (gltf-validator ${report.validatorVersion})`);
    for (const message of issues.messages) {
      if (message.severity === 0) console.log(`  error ${message.code} at ${message.pointer}: ${message.message}`);
    }
    if (issues.numErrors > 0) failed += 1;
  }
  process.exit(failed > 0 ? 1 : 0);
}
main().catch((e) => { console.error(String(e)); process.exit(1); });
