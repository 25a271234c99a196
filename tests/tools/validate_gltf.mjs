// Validates a glTF file with the Khronos glTF validator (npm gltf-validator):
//   node validate_gltf.mjs FILE NODE_MODULES_DIR
// Prints the validator's issue summary and messages as JSON; exit 0 when it found no error.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const [file, modules] = process.argv.slice(2);
if (!file || !modules) {
  console.error('usage: node validate_gltf.mjs FILE NODE_MODULES_DIR');
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(modules), 'noop.js'));
const validator = require('gltf-validator');
try {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 50 });
  const { numErrors, numWarnings, numInfos, messages } = report.issues;
  console.log(JSON.stringify({ numErrors, numWarnings, numInfos, messages, info: report.info }));
  process.exit(numErrors === 0 ? 0 : 1);
} catch (e) {
  console.error(file + ': ' + e);
  process.exit(1);
}
