// The real `reachdb` binary's files in three.js and the glTF Validator:
//  - `reachdb skeleton --demo-motion` BVH (cm and m) against our forward
//    kinematics of the same motion (interop_writer's demo.json: 1.80 m, 30 fps);
//    with --bvh-root-offset rest three.js puts every joint the rest Hips
//    height too high (the reason for the zero default, docs/bvh.md);
//  - `reachdb export` of a library (export_test_library's 8 motions and the
//    imported demo) as BVH, FBX and glb with no preset and every preset: the
//    demo against FK at the frames its rate shares with 30 fps, each motion's
//    three files against each other at every frame, the glb files with 0
//    validator errors and warnings, and the unreal glb's capsule mesh
//    following its joints.
//   node reachdb_exports.mjs REACHDB EXPORT_TEST_LIBRARY WORK DEMO_FK.json
import { mkdirSync, readFileSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { Matrix4, Vector3 } from 'three';
import { compareWithReference, distance, kToleranceM, referenceSamples } from './fk_reference.mjs';
import { describe, validateGlb } from './gltf_validate.mjs';
import { loadClip, worldPositions } from './three_clip.mjs';
import { check, failures, run } from './checks.mjs';

const [reachdb, testLibraryTool, work, demoReference] = process.argv.slice(2);
if (!demoReference) {
  console.error('usage: node reachdb_exports.mjs REACHDB EXPORT_TEST_LIBRARY WORK DEMO_FK.json');
  process.exit(2);
}
const kMinSharedFrames = 3;  // at 24 fps the demo keeps its 30 fps frames 0, 10, 20, 45 of the 8 checked
const kDemoHeightM = 1.8;    // interop_writer's demo skeleton
const kHumanoidJoints = 22;

async function checkAgainstFk(file, metresPerUnit, label) {
  const { samples } = referenceSamples(demoReference, file);
  const r = compareWithReference(await loadClip(file, { bvhMetresPerUnit: metresPerUnit }), samples);
  check(r.worst_m <= kToleranceM && r.compared >= kMinSharedFrames,
        `FK ${label}: worst joint error ${r.worst_m.toExponential(2)} m (${r.worstAt}) over ${r.compared} frames`);
}

rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });

// 1. reachdb skeleton: the demo reach in cm and m, and the old root OFFSET form.
const demo = join(work, 'demo.bvh');
const height = ['--demo-motion', '--height', String(kDemoHeightM)];
run(reachdb, ['skeleton', ...height, '-o', demo]);
run(reachdb, ['skeleton', ...height, '--units', 'm', '-o', join(work, 'demo_m.bvh')]);
run(reachdb, ['skeleton', ...height, '--bvh-root-offset', 'rest', '-o', join(work, 'demo_rest.bvh')]);
await checkAgainstFk(demo, 0.01, 'reachdb skeleton demo.bvh (cm)');
await checkAgainstFk(join(work, 'demo_m.bvh'), 1, 'reachdb skeleton demo_m.bvh (m)');
{
  // three.js adds OFFSET to the position channels: with the rest form every
  // joint is the rest Hips height (0.545 H) too high, at every frame.
  const { samples } = referenceSamples(demoReference, 'demo.bvh');
  const loaded = await loadClip(join(work, 'demo_rest.bvh'), { bvhMetresPerUnit: 0.01 });
  const restHipsM = 0.545 * kDemoHeightM;
  let worst = 0;
  for (const s of samples) {
    const got = worldPositions(loaded, s.time_s);
    for (const [name, want] of Object.entries(s.joints))
      worst = Math.max(worst, distance(got[name], [want[0], want[1] + restHipsM, want[2]]));
  }
  check(worst <= kToleranceM,
        `--bvh-root-offset rest: three.js puts every joint ${restHipsM.toFixed(3)} m too high (within ${worst.toExponential(2)} m)`);
}

// 2. reachdb export of a library with every preset.
const library = join(work, 'library.db');
run(testLibraryTool, [library]);
run(reachdb, ['import', library, demo]);
const presets = ['', 'blender', 'unity', 'unreal', 'godot'];
for (const preset of presets) {
  const name = preset || 'none';
  const byMotion = new Map();  // motion id -> { source, bvh, fbx, glb: { path, units } }
  for (const format of ['bvh', 'fbx', 'glb']) {
    const out = join(work, `${name}-${format}`);
    run(reachdb, ['export', library, '--format', format, '--out', out, ...(preset ? ['--preset', preset] : [])]);
    const manifest = JSON.parse(readFileSync(join(out, 'manifest.json'), 'utf8'));
    for (const c of manifest.clips) {
      const entry = byMotion.get(c.motion_id) ?? { source: c.source };
      entry[format] = { path: join(out, c.file), metresPerUnit: c.units === 'm' ? 1 : 0.01 };
      byMotion.set(c.motion_id, entry);
    }
  }
  for (const [id, m] of byMotion) {
    const label = `preset ${name}, motion ${id} (${m.source})`;
    const missing = ['bvh', 'fbx', 'glb'].filter((f) => !m[f]);
    if (missing.length) {
      check(false, `${label}: no ${missing.join(', ')} written`);
      continue;
    }
    const loaded = {};
    for (const format of ['bvh', 'fbx', 'glb'])
      loaded[format] = await loadClip(m[format].path, { bvhMetresPerUnit: m[format].metresPerUnit });
    if (m.source === 'imported') {
      // The BVH is the imported file itself (its own 30 fps, whatever the
      // preset); FBX and glb are converted and resampled.
      for (const format of ['bvh', 'fbx', 'glb'])
        await checkAgainstFk(m[format].path, m[format].metresPerUnit, `${label} ${format}`);
    } else {
      agree(loaded, label);
    }
    const v = await validateGlb(m.glb.path);
    check(v.numErrors === 0 && v.numWarnings === 0, `${label}: gltf-validator ${describe(v)}`);
    if (preset === 'unreal') await checkBodyMesh(m.glb.path, label);
  }
}

// The three files of one motion agree in three.js at every frame.
function agree(loaded, label) {
  let worst = 0, frames = 0, joints = 0;
  for (const t of loaded.bvh.keyTimes) {
    const p = Object.fromEntries(['bvh', 'fbx', 'glb'].map((f) => [f, worldPositions(loaded[f], t)]));
    const shared = Object.keys(p.fbx).filter((j) => p.glb[j] && p.bvh[j]);
    for (const joint of shared)
      worst = Math.max(worst, distance(p.bvh[joint], p.fbx[joint]), distance(p.bvh[joint], p.glb[joint]));
    joints = shared.length;
    ++frames;
  }
  check(worst <= kToleranceM && frames > 0 && joints >= kHumanoidJoints &&
          loaded.fbx.keyTimes.length === frames && loaded.glb.keyTimes.length === frames,
        `${label}: bvh, fbx and glb agree on ${joints} joints within ${worst.toExponential(2)} m over ${frames} frames`);
}

// The capsule body of the unreal glb in three.js. Rigid skinning (weight 1)
// keeps a vertex fixed in its joint's frame; where, the inverse bind
// matrices say, and it must be where the T-pose nodes of the file put it
// (the scene as loaded, before the mixer moves it). A wrong inverse bind
// matrix or joint index moves the vertex away from there.
async function checkBodyMesh(path, label) {
  const loaded = await loadClip(path);
  let mesh = null;
  loaded.root.traverse((o) => { if (o.isSkinnedMesh) mesh = o; });
  if (!mesh) return check(false, `${label}: the glb has no skinned mesh`);
  const position = mesh.geometry.attributes.position;
  const skinIndex = mesh.geometry.attributes.skinIndex;
  const bones = mesh.skeleton.bones;
  const inJointFrame = (v, i) => v.applyMatrix4(new Matrix4().copy(bones[skinIndex.getX(i)].matrixWorld).invert());
  loaded.root.updateMatrixWorld(true);
  const rest = [];
  for (let i = 0; i < position.count; ++i)
    rest.push(inJointFrame(mesh.localToWorld(new Vector3().fromBufferAttribute(position, i)), i));
  let worst = 0;
  const times = loaded.keyTimes;
  for (const t of [times[0], times[Math.floor(times.length / 2)], times[times.length - 1]]) {
    worldPositions(loaded, t);  // poses the scene
    mesh.skeleton.update();
    for (let i = 0; i < position.count; ++i) {
      const v = mesh.localToWorld(mesh.getVertexPosition(i, new Vector3()));  // skinned
      worst = Math.max(worst, inJointFrame(v, i).distanceTo(rest[i]));
    }
  }
  check(position.count > 0 && bones.length === kHumanoidJoints + 1 && worst <= kToleranceM,
        `${label}: body mesh of ${position.count} vertices on ${bones.length} bones follows its joints within ${worst.toExponential(2)} m`);
}

console.log(failures() ? `FAILED: ${failures()} checks` : 'OK: three.js and the glTF Validator agree with reachdb exports');
process.exit(failures() ? 1 : 0);
