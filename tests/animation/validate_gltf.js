// Validates a glTF file with the Khronos glTF validator (npm package gltf-validator).
// Usage: node validate_gltf.js FILE. Exit 0: no errors; 1: errors (printed); 77: validator missing.
const fs = require('fs');
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.log('SKIPPED: the npm package gltf-validator is not installed (npm install gltf-validator)');
  process.exit(77);
}
const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes, {maxIssues: 100, writeTimestamp: false})
  .then((report) => {
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos`);
    for (const m of i.messages) if (m.severity <= 1) console.log(`  ${m.code} ${m.pointer || ''}: ${m.message}`);
    process.exit(i.numErrors === 0 ? 0 : 1);
  })
  .catch((e) => {
    console.log(`${file}: validator failed: ${e}`);
    process.exit(1);
  });
