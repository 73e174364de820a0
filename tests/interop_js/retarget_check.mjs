// three.js plays the clips reachdb wrote on users' characters
// (tests/retarget_cli, docs/retarget.md) with its own loaders and an
// AnimationMixer: at the last key the hand bone's end (the mean of its child
// bones' world positions, --reach-point hand-end) within 1 mm of the goal,
// and each foot within 1 mm of where it is at the first key.
//   node retarget_check.mjs <checks.json>   (a list of {clip, hand, goal, feet})
import { readFileSync } from 'node:fs';
import { loadClip, worldPositions } from './three_clip.mjs';

const kToleranceM = 1e-3;  // the 1 mm
const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

let failed = 0;
const checks = JSON.parse(readFileSync(process.argv[2], 'utf8'));
for (const c of checks) {
  const loaded = await loadClip(c.clip);
  const times = loaded.keyTimes;
  const first = worldPositions(loaded, times[0]);
  let slide = 0;
  for (const t of times) {
    const at = worldPositions(loaded, t);
    for (const f of c.feet) slide = Math.max(slide, distance(at[f], first[f]));
  }
  const last = worldPositions(loaded, times[times.length - 1]);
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
  const ok = error <= kToleranceM && slide <= kToleranceM;
  console.log(`${ok ? 'ok' : 'FAILED'}: ${c.clip}: hand end ${(error * 1e3).toFixed(3)} mm from the goal, ` +
              `feet moved ${(slide * 1e3).toFixed(3)} mm`);
  failed += ok ? 0 : 1;
}
if (!failed) console.log(`OK: ${checks.length} clips`);
process.exit(failed ? 1 : 0);
