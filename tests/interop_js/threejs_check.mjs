// three.js (BVHLoader, FBXLoader, GLTFLoader, AnimationMixer) against
// reachdb's forward kinematics on the C++ fixture writers' files
// (tests/interop_js/CMakeLists.txt); a .glb also goes through the glTF
// Validator, which must report no error and no warning.
//   node threejs_check.mjs [--tolerance-m METRES] REFERENCE.json FILE...
import { basename } from 'node:path';
import { compareWithReference, kToleranceM, referenceSamples } from './fk_reference.mjs';
import { loadClip } from './three_clip.mjs';
import { describe, validateGlb } from './gltf_validate.mjs';

const args = process.argv.slice(2);
const tolerance_m = args[0] === '--tolerance-m' ? Number(args.splice(0, 2)[1]) : kToleranceM;
const [reference, ...files] = args;
if (!reference || files.length === 0 || !(tolerance_m > 0)) {
  console.error('usage: node threejs_check.mjs [--tolerance-m METRES] REFERENCE.json FILE...');
  process.exit(2);
}
let failed = false;
for (const file of files) {
  const { samples, metresPerUnit } = referenceSamples(reference, file);
  const loaded = await loadClip(file, { bvhMetresPerUnit: metresPerUnit });
  const r = compareWithReference(loaded, samples);
  const line = `${basename(file)}: worst joint error ${r.worst_m.toExponential(2)} m (${r.worstAt}) over ${r.compared} frames`;
  // Every reference frame is a frame of the fixture: its rate is the file's.
  if (r.worst_m > tolerance_m || r.compared !== samples.length || r.compared === 0) {
    console.log(`FAILED threejs ${line}, ${r.skipped} reference frames not in the file`);
    failed = true;
  } else {
    console.log(`threejs ${line}`);
  }
  if (file.endsWith('.glb')) {
    const v = await validateGlb(file);
    if (v.numErrors || v.numWarnings) failed = true;
    console.log(`${v.numErrors || v.numWarnings ? 'FAILED ' : ''}gltf-validator ${v.validatorVersion} ${basename(file)}: ${describe(v)}`);
  }
}
console.log(failed ? 'FAILED' : `OK: three.js agrees with reachdb's FK on ${files.length} files`);
process.exit(failed ? 1 : 0);
