#pragma once
// Network motions as the library stores them: nn::synthesize, then every
// quality metric measured on the dense frames by core/generate's
// measure_motion (as ground-truth motions are judged), with the residuals
// before the IK post-processing in MotionMetrics::uncorrected_*. A request
// that fails, or whose motion has a non-finite value, is reported with its
// reason instead of failing the batch, so a sweep never stores garbage.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/nn/synthesis.hpp"

namespace reachdb::nn {

struct MeasuredMotion {
    std::optional<Motion> motion;  // set: synthesised and measured, every frame and metric finite
    std::string failure;           // else why not
    SynthesisResiduals before, after;
    bool post_processed = false;
};

// One result per request, in order. Fails only on invalid params (a whole-batch error).
Result<std::vector<MeasuredMotion>> synthesize_measured(const NetworkChain& chain,
                                                        std::span<const ReachParams> requests,
                                                        const SynthesisParams& params);
// The same for any maker of motions (a blending method, core/blend).
Result<std::vector<MeasuredMotion>> synthesize_measured(const MotionMaker& maker,
                                                        std::span<const ReachParams> requests,
                                                        const SynthesisParams& params);

}  // namespace reachdb::nn
