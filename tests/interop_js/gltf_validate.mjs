// The Khronos glTF Validator (npm gltf-validator) on a .glb: its report's
// issue counts and messages.
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import validator from 'gltf-validator';

export async function validateGlb(path) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(path)), {
    uri: basename(path),
    maxIssues: 100,
    // A glb of ours refers to no external file; asking for one is an error.
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri}`)),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  return { numErrors, numWarnings, numInfos, numHints, messages, validatorVersion: report.validatorVersion };
}

export function describe(r) {
  const lines = r.messages.map((m) => `  ${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  return [`${r.numErrors} errors, ${r.numWarnings} warnings, ${r.numInfos} infos, ${r.numHints} hints`, ...lines].join('\n');
}
