#include "core/nn/optimizer.hpp"

#include <cmath>

#include "core/text.hpp"

namespace reachdb::nn {

namespace {
constexpr long kParallelMinElements = 1 << 14;

// Apply fn(i) for every parameter index of one tensor, split over threads.
template <class Fn>
void for_each_index(long n, Fn&& fn) {
#pragma omp parallel for schedule(static) if (n >= kParallelMinElements)
    for (long i = 0; i < n; ++i) fn(i);
}

// Visit (param, grad, first, second) raw arrays of every tensor.
template <class Fn>
void for_each_tensor(Mlp& mlp, const Mlp& grads, OptimizerState& state, Fn&& fn) {
    const bool has_first = !state.first.layers.empty();
    const bool has_second = !state.second.layers.empty();
    for (std::size_t l = 0; l < mlp.layers.size(); ++l) {
        fn(mlp.layers[l].weights.data(), grads.layers[l].weights.data(),
           has_first ? state.first.layers[l].weights.data() : nullptr,
           has_second ? state.second.layers[l].weights.data() : nullptr,
           long(mlp.layers[l].weights.size()));
        fn(mlp.layers[l].bias.data(), grads.layers[l].bias.data(),
           has_first ? state.first.layers[l].bias.data() : nullptr,
           has_second ? state.second.layers[l].bias.data() : nullptr,
           long(mlp.layers[l].bias.size()));
    }
}
}  // namespace

std::string_view optimizer_name(OptimizerKind kind) {
    switch (kind) {
        case OptimizerKind::kSgd: return "sgd";
        case OptimizerKind::kMomentum: return "momentum";
        case OptimizerKind::kAdam: return "adam";
    }
    return "";
}

std::string_view schedule_name(LearningRateSchedule schedule) {
    switch (schedule) {
        case LearningRateSchedule::kConstant: return "constant";
        case LearningRateSchedule::kStep: return "step";
        case LearningRateSchedule::kCosine: return "cosine";
    }
    return "";
}

Result<OptimizerKind> parse_optimizer(std::string_view name) {
    for (OptimizerKind k : {OptimizerKind::kSgd, OptimizerKind::kMomentum, OptimizerKind::kAdam})
        if (optimizer_name(k) == name) return k;
    return Error{cat("optimizer '", name, "' is unknown: valid are sgd, momentum, adam")};
}

Result<LearningRateSchedule> parse_schedule(std::string_view name) {
    for (LearningRateSchedule s : {LearningRateSchedule::kConstant, LearningRateSchedule::kStep,
                                   LearningRateSchedule::kCosine})
        if (schedule_name(s) == name) return s;
    return Error{cat("learning-rate schedule '", name,
                     "' is unknown: valid are constant, step, cosine")};
}

Status OptimizerParams::validate() const {
    if (!(learning_rate > 0) || !std::isfinite(learning_rate))
        return Error{cat("learning rate ", learning_rate, ": valid is a finite value > 0")};
    if (!(momentum >= 0 && momentum < 1))
        return Error{cat("momentum ", momentum, ": valid is 0 <= momentum < 1")};
    if (!(beta1 >= 0 && beta1 < 1) || !(beta2 >= 0 && beta2 < 1))
        return Error{cat("Adam betas ", beta1, ", ", beta2, ": valid is 0 <= beta < 1")};
    if (!(epsilon > 0)) return Error{cat("Adam epsilon ", epsilon, ": valid is > 0")};
    if (step_epochs < 1) return Error{cat("step_epochs ", step_epochs, ": valid is >= 1")};
    if (!(step_factor > 0 && step_factor <= 1))
        return Error{cat("step factor ", step_factor, ": valid is 0 < factor <= 1")};
    if (!(min_fraction >= 0 && min_fraction <= 1))
        return Error{cat("cosine min fraction ", min_fraction, ": valid is 0 to 1")};
    return {};
}

double OptimizerParams::rate_at(int epoch, int total_epochs) const {
    switch (schedule) {
        case LearningRateSchedule::kConstant: return learning_rate;
        case LearningRateSchedule::kStep:
            return learning_rate * std::pow(step_factor, epoch / step_epochs);
        case LearningRateSchedule::kCosine: {
            const double progress = total_epochs > 1 ? double(epoch) / (total_epochs - 1) : 0.0;
            const double c = 0.5 * (1 + std::cos(3.141592653589793 * progress));
            return learning_rate * (min_fraction + (1 - min_fraction) * c);
        }
    }
    return learning_rate;
}

OptimizerState make_optimizer_state(const OptimizerParams& params, const Mlp& mlp) {
    OptimizerState s;
    if (params.kind != OptimizerKind::kSgd) s.first = mlp.zeros_like();
    if (params.kind == OptimizerKind::kAdam) s.second = mlp.zeros_like();
    return s;
}

void optimizer_step(const OptimizerParams& p, double learning_rate, const Mlp& grads,
                    OptimizerState& state, Mlp& mlp) {
    ++state.steps;
    const float lr = float(learning_rate);
    switch (p.kind) {
        case OptimizerKind::kSgd:
            for_each_tensor(mlp, grads, state, [&](float* w, const float* g, float*, float*, long n) {
                for_each_index(n, [&](long i) { w[i] -= lr * g[i]; });
            });
            break;
        case OptimizerKind::kMomentum: {
            // Keras SGD(momentum): v = mu v - lr g; w += v.
            const float mu = float(p.momentum);
            for_each_tensor(mlp, grads, state, [&](float* w, const float* g, float* v, float*, long n) {
                for_each_index(n, [&](long i) {
                    v[i] = mu * v[i] - lr * g[i];
                    w[i] += v[i];
                });
            });
            break;
        }
        case OptimizerKind::kAdam: {
            const double t = double(state.steps);
            const float b1 = float(p.beta1), b2 = float(p.beta2);
            // Bias correction folded into the step size (Kingma & Ba 2015, end of section 2).
            const float step = float(learning_rate * std::sqrt(1 - std::pow(p.beta2, t)) /
                                     (1 - std::pow(p.beta1, t)));
            const float eps = float(p.epsilon);
            for_each_tensor(mlp, grads, state, [&](float* w, const float* g, float* m, float* v, long n) {
                for_each_index(n, [&](long i) {
                    m[i] = b1 * m[i] + (1 - b1) * g[i];
                    v[i] = b2 * v[i] + (1 - b2) * g[i] * g[i];
                    w[i] -= step * m[i] / (std::sqrt(v[i]) + eps);
                });
            });
            break;
        }
    }
}

}  // namespace reachdb::nn
