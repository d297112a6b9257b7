// Validates a glTF or GLB file with Khronos' glTF validator (npm package gltf-validator).
// Usage: NODE_PATH=DIR/node_modules node scripts/validate-gltf.mjs FILE
// Prints the validator's issue counts as JSON; exits 1 when it reports an error.
import { createRequire } from 'node:module';
import { readFileSync } from 'node:fs';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');
const file = process.argv[2];
const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 50 });
const issues = report.issues;
console.log(JSON.stringify({
  file,
  errors: issues.numErrors,
  warnings: issues.numWarnings,
  infos: issues.numInfos,
  messages: issues.messages.map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`),
  animations: report.info?.animationCount,
  morph_targets: report.info?.maxAttributes,
}));
process.exit(issues.numErrors > 0 ? 1 : 0);
