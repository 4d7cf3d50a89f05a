#!/usr/bin/env node
// Validates glTF 2.0 files (.gltf or .glb) with the Khronos glTF-Validator and prints each report:
//   node scripts/gltf_validate.js FILE...
// Prints, per file, the counts of errors, warnings, infos and hints and every issue (code,
// severity, JSON pointer, message). Exit 0 if no file has an error or a warning, 1 if any has,
// 2 on usage errors, 3 if the validator is not installed (scripts/setup-debian.sh installs it
// into build-tools/gltf-validator; GLTF_VALIDATOR_DIR names another node_modules folder).
'use strict';
const fs = require('fs');
const path = require('path');

function loadValidator() {
  const places = [];
  if (process.env.GLTF_VALIDATOR_DIR) places.push(process.env.GLTF_VALIDATOR_DIR);
  places.push(path.join(__dirname, '..', 'build-tools', 'gltf-validator', 'node_modules'));
  for (const place of places) {
    try {
      return require(path.join(place, 'gltf-validator'));
    } catch (e) {
      if (e.code !== 'MODULE_NOT_FOUND') throw e;
    }
  }
  try {
    return require('gltf-validator');  // a global install on NODE_PATH
  } catch (e) {
    console.error('gltf_validate: the gltf-validator npm package is not installed (looked in ' +
                  places.join(', ') + ' and NODE_PATH); run scripts/setup-debian.sh');
    process.exit(3);
  }
}

async function main() {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('usage: node scripts/gltf_validate.js FILE.gltf|FILE.glb...');
    process.exit(2);
  }
  const validator = loadValidator();
  let clean = true;
  for (const file of files) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0,  // all of them
      externalResourceFunction: (uri) => Promise.reject(new Error('external resource ' + uri)),
    });
    const issues = report.issues;
    console.log(`${file}: validator ${report.validatorVersion}: ${issues.numErrors} errors, ` +
                `${issues.numWarnings} warnings, ${issues.numInfos} infos, ` +
                `${issues.numHints} hints`);
    const severities = ['error', 'warning', 'info', 'hint'];
    for (const m of issues.messages) {
      console.log(`  ${severities[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`);
    }
    if (issues.numErrors > 0 || issues.numWarnings > 0) clean = false;
  }
  process.exit(clean ? 0 : 1);
}

main().catch((e) => {
  console.error('gltf_validate: ' + (e && e.message ? e.message : e));
  process.exit(1);
});
