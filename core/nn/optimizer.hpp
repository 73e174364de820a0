#pragma once
// Gradient descent on an Mlp's parameters: plain SGD as in the paper
// (section 2.3; Keras' default learning rate 0.01), SGD with momentum, and
// Adam (Kingma & Ba 2015) as options, with a learning-rate schedule.
#include <string_view>

#include "core/nn/mlp.hpp"

namespace reachdb::nn {

enum class OptimizerKind { kSgd, kMomentum, kAdam };
enum class LearningRateSchedule {
    kConstant,
    kStep,    // times step_factor every step_epochs epochs
    kCosine,  // cosine from the base rate down to min_fraction of it over the epochs
};

std::string_view optimizer_name(OptimizerKind kind);
std::string_view schedule_name(LearningRateSchedule schedule);
// Parse a name as printed by the functions above.
Result<OptimizerKind> parse_optimizer(std::string_view name);
Result<LearningRateSchedule> parse_schedule(std::string_view name);

struct OptimizerParams {
    OptimizerKind kind = OptimizerKind::kSgd;
    double learning_rate = 0.01;
    double momentum = 0.9;  // kMomentum only
    double beta1 = 0.9, beta2 = 0.999, epsilon = 1e-7;  // kAdam only (Keras defaults)
    LearningRateSchedule schedule = LearningRateSchedule::kConstant;
    int step_epochs = 30;        // kStep
    double step_factor = 0.1;    // kStep
    double min_fraction = 0.01;  // kCosine

    Status validate() const;
    // The learning rate for an epoch (0-based) of a run of total_epochs.
    double rate_at(int epoch, int total_epochs) const;
};

// The optimizer's memory: velocity (momentum) or first/second moments (Adam).
struct OptimizerState {
    Mlp first, second;  // empty when unused
    long steps = 0;     // updates made, for Adam's bias correction
};

OptimizerState make_optimizer_state(const OptimizerParams& params, const Mlp& mlp);

// One update of mlp from grads at the given learning rate. Elementwise, so
// splitting it over threads does not change the result.
void optimizer_step(const OptimizerParams& params, double learning_rate, const Mlp& grads,
                    OptimizerState& state, Mlp& mlp);

}  // namespace reachdb::nn
