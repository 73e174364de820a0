#pragma once
// The ground-truth generator (core/generate/reach_generator.hpp) as a maker
// of motions, so evaluation and sweeps run it beside the chain and the
// blending methods. Each request is generated with planner seed 0 (the
// RRT fallback's stream; docs/generator.md, "OMPL and determinism"); the
// motion carries the generator's own metrics, and its residuals before and
// after are the same (the generator needs no post-processing; the corrector
// of SynthesisParams is not used). A request the generator rejects fails
// with the rejection's reason.
#include "core/generate/reach_generator.hpp"
#include "core/nn/synthesis.hpp"

namespace reachdb::blend {

nn::MotionMaker generator_maker(const GenerateOptions& options = {});

}  // namespace reachdb::blend
