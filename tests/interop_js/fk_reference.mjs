// reachdb's forward kinematics as the C++ fixture writers store it, and the
// comparison of a three.js clip against it.
//   tests/interop/interop_writer: <motion>.json beside <motion>.bvh:
//     { frame_time_s, metres_per_unit, frames: [{ frame, joints: {name: xyz}, palm: xyz }] }
//   tests/exporters_fbx/interop_clip_tool: reference.json for every file:
//     { "<file>": { fps, frames: { "<frame>": {name: xyz} } } }
// Positions are metres, reachdb axes (Y up, +Z forward), which are three.js's.
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { keyTimeAt, worldPositions } from './three_clip.mjs';

export const kToleranceM = 1e-3;  // the interop tolerance

// { samples: [{ time_s, joints: { name: [x, y, z] } }], metresPerUnit } (the
// BVH unit, when the reference knows it). The palm (the RightHand End Site)
// is the joint "RightHand_end", as three_clip.mjs names End Sites; only BVH
// files have End Sites.
export function referenceSamples(referencePath, file) {
  const ref = JSON.parse(readFileSync(referencePath, 'utf8'));
  const entry = ref[basename(file)];
  if (entry)
    return {
      samples: Object.entries(entry.frames).map(([f, joints]) => ({ time_s: Number(f) / entry.fps, joints })),
    };
  if (Array.isArray(ref.frames))
    return {
      samples: ref.frames.map((s) => ({
        time_s: s.frame * ref.frame_time_s,
        joints: { ...s.joints, ...(s.palm && file.endsWith('.bvh') ? { RightHand_end: s.palm } : {}) },
      })),
      metresPerUnit: ref.metres_per_unit,
    };
  throw new Error(`${referencePath} has no reference for ${basename(file)}`);
}

export function distance(a, b) {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

// Compares every reference joint at every reference time that is a key time
// of the clip. { worst_m, worstAt, compared, skipped }; throws on a joint
// three.js does not have.
export function compareWithReference(loaded, samples) {
  let worst_m = 0, worstAt = '', compared = 0, skipped = 0;
  for (const s of samples) {
    const t = keyTimeAt(loaded, s.time_s);
    if (t === null) {
      ++skipped;
      continue;
    }
    const got = worldPositions(loaded, t);
    for (const [name, want] of Object.entries(s.joints)) {
      if (!got[name]) throw new Error(`three.js has no joint ${name}`);
      const d = distance(got[name], want);
      if (d > worst_m) [worst_m, worstAt] = [d, `${name} at ${s.time_s.toFixed(4)} s`];
    }
    ++compared;
  }
  return { worst_m, worstAt, compared, skipped };
}
