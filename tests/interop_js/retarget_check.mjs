// three.js plays the clips reachdb wrote on users' characters
// (tests/retarget_cli, docs/retarget.md) with its own loaders and an
// AnimationMixer: at the last key the hand bone's end (the mean of its child
// bones' world positions, --reach-point hand-end) within 1 mm of the goal,
// and each foot within 1 mm of where it is at the first key; every glb
// without an error or a warning from the Khronos glTF Validator.
//   node retarget_check.mjs <checks.json>   (a list of {clip, hand, goal, feet})
import { readFileSync } from 'node:fs';
import { PropertyBinding } from 'three';
import { validateGlb } from './gltf_validate.mjs';
import { loadClip, worldPositions } from './three_clip.mjs';

const kToleranceM = 1e-3;  // the issue's 1 mm
const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

let failed = 0, skipped = 0;
const checks = JSON.parse(readFileSync(process.argv[2], 'utf8'));
for (const c of checks) {
  // FBXLoader and GLTFLoader name nodes as PropertyBinding allows (no ':',
  // '.', '[', ']', '/'); BVHLoader keeps the file's names, and its tracks of
  // such names bind to nothing, so three.js cannot play those BVH clips.
  const reserved = /[:.[\]/]/;
  if (c.clip.endsWith('.bvh') && [c.hand, ...c.feet].some((n) => reserved.test(n))) {
    console.log(`skipped: ${c.clip}: three.js's BVHLoader binds no bone named with ':'`);
    skipped++;
    continue;
  }
  const name = (n) => PropertyBinding.sanitizeNodeName(n);
  c.hand = name(c.hand);
  c.feet = c.feet.map(name);
  const loaded = await loadClip(c.clip);
  // Every key time of the clip (a track that does not move may hold one key).
  const times = [...new Set(loaded.clip.tracks.flatMap((t) => Array.from(t.times)))].sort((a, b) => a - b);
  const first = worldPositions(loaded, times[0]);
  // In time order, once: a LoopOnce action that has finished is not applied again.
  let slide = 0, last = first;
  for (const t of times.slice(1)) {
    last = worldPositions(loaded, t);
    for (const f of c.feet) slide = Math.max(slide, distance(last[f], first[f]));
  }
  let hand = null;
  loaded.root.traverse((n) => { if (n.name === c.hand && !hand) hand = n; });
  const children = hand ? hand.children.filter((n) => n.name && n.name !== 'ENDSITE') : [];
  if (children.length === 0) {
    console.log(`FAILED: ${c.clip}: hand ${c.hand} not found or without children`);
    failed++;
    continue;
  }
  const end = [0, 1, 2].map((k) => children.reduce((s, n) => s + last[n.name][k], 0) / children.length);
  const error = distance(end, c.goal);
  let issues = '';
  if (c.clip.endsWith('.glb')) {
    const v = await validateGlb(c.clip);
    if (v.numErrors || v.numWarnings)
      issues = `, validator: ${v.numErrors} errors, ${v.numWarnings} warnings (${v.messages[0].code})`;
  }
  const ok = error <= kToleranceM && slide <= kToleranceM && !issues;
  console.log(`${ok ? 'ok' : 'FAILED'}: ${c.clip}: hand end ${(error * 1e3).toFixed(3)} mm from the goal, ` +
              `feet moved ${(slide * 1e3).toFixed(3)} mm${issues}`);
  failed += ok ? 0 : 1;
}
if (!failed) console.log(`OK: ${checks.length - skipped} clips (${skipped} skipped)`);
process.exit(failed ? 1 : 0);
