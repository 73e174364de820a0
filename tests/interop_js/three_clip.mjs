// Loads a BVH, FBX or glb clip with three.js's own loaders in Node and plays
// it with an AnimationMixer, the way a web page would: node world positions
// at a time, in metres, three.js axes (Y up), which are reachdb's.
import { readFileSync } from 'node:fs';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { BVHLoader } from 'three/addons/loaders/BVHLoader.js';
import { FBXLoader } from 'three/addons/loaders/FBXLoader.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

// The file's bytes as an ArrayBuffer of their own (a Node Buffer may share a pool).
function arrayBuffer(path) {
  const b = readFileSync(path);
  return b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength);
}

function parseGlb(path) {
  return new Promise((resolve, reject) => new GLTFLoader().parse(arrayBuffer(path), '', resolve, reject));
}

// { root, clip, metresPerUnit, keyTimes } for a file; bvhMetresPerUnit says
// how to read a BVH file's lengths (BVH does not state its unit).
export async function loadClip(path, { bvhMetresPerUnit = 0.01 } = {}) {
  let root, clip, metresPerUnit;
  if (path.endsWith('.bvh')) {
    const result = new BVHLoader().parse(readFileSync(path, 'utf8'));
    root = result.skeleton.bones[0];
    clip = result.clip;
    metresPerUnit = bvhMetresPerUnit;
  } else if (path.endsWith('.fbx')) {
    root = new FBXLoader().parse(arrayBuffer(path), '');
    [clip] = root.animations;
    // FBXLoader keeps the file's unit and only reports UnitScaleFactor
    // (centimetres per unit), as the three.js docs tell users to apply.
    metresPerUnit = (root.userData.unitScaleFactor ?? 1) / 100;
  } else if (path.endsWith('.glb')) {
    const gltf = await parseGlb(path);
    root = gltf.scene;
    [clip] = gltf.animations;
    metresPerUnit = 1;  // glTF 2.0 3.4: metres
  } else {
    throw new Error(`${path}: not .bvh, .fbx or .glb`);
  }
  if (!clip) throw new Error(`${path}: three.js found no animation`);
  const mixer = new AnimationMixer(root);
  const action = mixer.clipAction(clip);
  // Played once and held at the end: a looping action wraps its last frame to 0.
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const keyTimes = Array.from(clip.tracks[0].times);
  return { root, clip, mixer, metresPerUnit, keyTimes };
}

// World positions (metres) of every named node at time_s: { name: [x, y, z] }.
// A BVH End Site has no name in three.js ("ENDSITE"): it is "<parent>_end".
export function worldPositions(loaded, time_s) {
  loaded.mixer.setTime(time_s);
  loaded.root.updateMatrixWorld(true);
  const out = {};
  const p = new Vector3();
  loaded.root.traverse((node) => {
    if (!node.name) return;
    const name = node.name === 'ENDSITE' ? `${node.parent.name}_end` : node.name;
    node.getWorldPosition(p);
    out[name] = [p.x, p.y, p.z].map((v) => v * loaded.metresPerUnit);
  });
  return out;
}

// The key time of the clip nearest t, or null when none is within 0.1 ms (a
// reference frame that the file's frame rate does not have).
export function keyTimeAt(loaded, t) {
  const kKeyTimeToleranceS = 1e-4;
  let best = null;
  for (const k of loaded.keyTimes)
    if (Math.abs(k - t) <= kKeyTimeToleranceS && (best === null || Math.abs(k - t) < Math.abs(best - t))) best = k;
  return best;
}
