// `reachdb export-model` run by onnxruntime-node: the ONNX graph of a chain
// gives reachdb's own keyframes (run_chain, by chain_reference) for COUNT
// sampled requests, every value of every keyframe: keyframe 1, the one
// network whose inputs both share to the bit, within kTolerance; keyframe
// k > 1 within kTolerance + kSpreadFactor x chain_reference's ulp_spread,
// how far reachdb's own keyframe k moves when keyframe 1 moves by one float32
// ulp (the shipped chain amplifies that to 2e-5 at keyframe 2 and 3e-4 at
// keyframe 10; docs/onnx.md, "How close").
//   node onnx_chain.mjs REACHDB CHAIN_REFERENCE MODEL WORK COUNT [default]
// With `default` export-model is given no model (the shipped one, as
// cli/model_option.hpp picks it) and MODEL must be that file. Prints the
// export time, the file size and the inference time per batch (one thread,
// the median of kRepeats runs) beside chain_reference's.
import { mkdirSync, readFileSync, rmSync, statSync } from 'node:fs';
import { join } from 'node:path';
import ort from 'onnxruntime-node';
import { check, failures, run } from './checks.mjs';

const [reachdb, referenceTool, model, work, countText, mode] = process.argv.slice(2);
if (!countText) {
  console.error('usage: node onnx_chain.mjs REACHDB CHAIN_REFERENCE MODEL WORK COUNT [default]');
  process.exit(2);
}
// One network in float32 with its sums in another order than reachdb's
// (affine_rows), its ELU's exp another approximation: ~1e-7.
const kTolerance = 1e-5;
// The runtime rounds every network differently, not only the first: its
// differences compound like several ulp nudges (measured at most 1.2 x one).
const kSpreadFactor = 3;
const kRepeats = 10;
const kSeed = 29;
const kPoseDims = 91, kRequestDims = 9, kNetworks = 10;
const count = Number(countText);

function median(values) {
  return [...values].sort((a, b) => a - b)[Math.floor(values.length / 2)];
}

rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const onnx = join(work, 'chain.onnx');
const t0 = performance.now();
const printed = run(reachdb, ['export-model', ...(mode === 'default' ? [] : [model]), '-o', onnx]);
const exportMs = performance.now() - t0;
process.stdout.write(printed);
console.log(`export-model: ${exportMs.toFixed(0)} ms, ${statSync(onnx).size} bytes`);

const referenceFile = join(work, 'reference.json');
process.stdout.write(run(referenceTool, [model, String(count), String(kSeed), referenceFile,
                                         String(kRepeats)]));
const reference = JSON.parse(readFileSync(referenceFile, 'utf8'));
check(reference.keyframes.length === count, `${reference.keyframes.length} reference motions`);

const session = await ort.InferenceSession.create(onnx, {
  intraOpNumThreads: 1, interOpNumThreads: 1, executionMode: 'sequential',
});
check(session.inputNames.join() === 'request,start_pose' && session.outputNames.join() === 'keyframes',
      `inputs ${session.inputNames}, outputs ${session.outputNames}`);
const feeds = {
  request: new ort.Tensor('float32', Float32Array.from(reference.requests.flat()), [count, kRequestDims]),
  start_pose: new ort.Tensor('float32', Float32Array.from(reference.start_poses.flat()), [count, kPoseDims]),
};
const times = [];
let result;
for (let r = 0; r < kRepeats; ++r) {
  const t = performance.now();
  result = await session.run(feeds);
  times.push(performance.now() - t);
}
console.log(`onnxruntime-node ${ort.env.versions.common}: ${median(times).toFixed(2)} ms per batch of ${count} on 1 thread (median of ${kRepeats})`);

const { dims, data } = result.keyframes;
check(dims.join() === [count, kNetworks, kPoseDims].join(), `keyframes ${dims.join(' x ')}`);
for (let k = 0; k < kNetworks; ++k) {
  let worst = 0, worstAt = '';
  for (let m = 0; m < count; ++m)
    for (let c = 0; c < kPoseDims; ++c) {
      const at = k * kPoseDims + c;
      const d = Math.abs(data[m * kNetworks * kPoseDims + at] - reference.keyframes[m][at]);
      if (!(d <= worst)) {
        worst = Number.isNaN(d) ? Infinity : d;
        worstAt = `motion ${m} value ${c}`;
      }
    }
  const tolerance = kTolerance + kSpreadFactor * reference.ulp_spread[k];
  check(worst <= tolerance,
        `keyframe ${k + 1}: largest difference from reachdb ${worst.toExponential(2)} (${worstAt}), ` +
        `tolerance ${tolerance.toExponential(2)} (one-ulp spread ${reference.ulp_spread[k].toExponential(2)})`);
}
console.log(failures() ? `FAILED: ${failures()} checks` : `OK: ${count} motions`);
process.exit(failures() ? 1 : 0);
