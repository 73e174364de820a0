#include "core/nn/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/nn/random.hpp"
#include "core/pose.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// The hand targets of a set's rows; its heights and target poses come from
// validated motions (make_chain_dataset), so a failure is a bug.
std::vector<HandTarget> hand_targets(const SupervisedSet& set, TrainingOutputs outputs) {
    std::vector<HandTarget> targets;
    targets.reserve(std::size_t(set.size()));
    RowVector pose(kPoseDims);
    for (long r = 0; r < set.size(); ++r) {
        pose = set.targets.row(r);
        if (outputs == TrainingOutputs::kChange) pose += set.inputs.row(r).head(kPoseDims);
        targets.push_back(*make_hand_target(set.inputs(r, kInputHeightIndex),
                                            std::span<const float>(pose.data(), kPoseDims)));
    }
    return targets;
}

// Rows evaluated at once for the validation loss: big enough for efficient
// GEMMs, small enough to keep the activations (rows x 800 floats) in cache-ish memory.
constexpr long kEvaluationBatch = 4096;
// Streams of the seeded hash, one per use, so draws never collide.
constexpr std::uint64_t kShuffleStream = 0x5348;
constexpr std::uint64_t kDropoutStream = 0x4450;
}  // namespace

const char* training_inputs_name(TrainingInputs inputs) {
    return inputs == TrainingInputs::kChained ? "chained" : "ground-truth";
}

const char* training_outputs_name(TrainingOutputs outputs) {
    return outputs == TrainingOutputs::kChange ? "change" : "pose";
}

const char* goal_input_name(GoalInput goal) {
    return goal == GoalInput::kFromPalm ? "palm" : "world";
}

std::string recipe_text(const TrainParams& p) {
    std::string hidden;
    for (int d : p.hidden_dims) hidden += (hidden.empty() ? "" : ",") + std::to_string(d);
    return cat("inputs ", training_inputs_name(p.inputs), ", goal from ",
               goal_input_name(p.goal_input), ", outputs ", training_outputs_name(p.outputs),
               ", hand loss ", p.hand_loss.position_weight, ",", p.hand_loss.rotation_weight,
               " from ", hand_loss_from_name(p.hand_loss.from),
               p.hand_loss.networks < kNetworkCount
                   ? cat(" on the last ", p.hand_loss.networks, " networks")
                   : std::string(),
               ", hidden ", hidden, ", dropout ", p.dropout_rate, ", ",
               optimizer_name(p.optimizer.kind), " ", p.optimizer.learning_rate, " ",
               schedule_name(p.optimizer.schedule), ", ", p.epochs, " epochs");
}

Status TrainParams::validate() const {
    for (int d : hidden_dims)
        if (d < 1) return Error{cat("hidden layer width ", d, ": valid is at least 1")};
    std::int64_t hidden_weights = 0;
    for (std::size_t l = 0; l + 1 < hidden_dims.size(); ++l)
        hidden_weights += std::int64_t{hidden_dims[l]} * hidden_dims[l + 1];
    if (hidden_weights > kMaxHiddenWeights)
        return Error{cat("hidden layers of ", hidden_weights,
                         " weights between them are too many: valid is at most ", kMaxHiddenWeights,
                         " (e.g. 800,600 holds 480000)")};
    if (epochs < 1) return Error{cat("epochs ", epochs, ": valid is at least 1")};
    if (batch_size < 1) return Error{cat("batch size ", batch_size, ": valid is at least 1")};
    if (!(dropout_rate >= 0 && dropout_rate < 1))
        return Error{cat("dropout rate ", dropout_rate, ": valid is 0 <= rate < 1")};
    if (!(input_dropout_rate >= 0 && input_dropout_rate < 1))
        return Error{cat("input dropout rate ", input_dropout_rate, ": valid is 0 <= rate < 1")};
    if (inputs != TrainingInputs::kGroundTruth && inputs != TrainingInputs::kChained)
        return Error{
            cat("training inputs ", int(inputs), ": valid is 0 (ground truth) or 1 (chained)")};
    if (outputs != TrainingOutputs::kPose && outputs != TrainingOutputs::kChange)
        return Error{cat("training outputs ", int(outputs), ": valid is 0 (pose) or 1 (change)")};
    if (goal_input != GoalInput::kWorld && goal_input != GoalInput::kFromPalm)
        return Error{cat("goal input ", int(goal_input), ": valid is 0 (world) or 1 (palm)")};
    if (patience < 0) return Error{cat("patience ", patience, ": valid is >= 0 (0 = off)")};
    if (!(validation_fraction > 0 && validation_fraction < 1))
        return Error{cat("validation fraction ", validation_fraction, ": valid is 0 < f < 1")};
    if (threads < 0) return Error{cat("threads ", threads, ": valid is >= 0 (0 = all)")};
    REACHDB_TRY(hand_loss.validate());
    return optimizer.validate();
}

int training_threads(const TrainParams& params, std::span<const int> dims) {
    if (params.threads > 0) return params.threads;
    double flops = 0;  // forward + backward GEMMs of one batch, as in bench/nn_bench.cpp
    for (std::size_t l = 0; l + 1 < dims.size(); ++l)
        flops += 6.0 * dims[l] * dims[l + 1] * params.batch_size;
    if (flops < kMinParallelBatchFlops) return 1;
#ifdef _OPENMP
    return omp_get_num_procs();
#else
    return 1;
#endif
}

double mean_squared_error(const MatrixRM& a, const MatrixRM& b) {
    double sum = 0;
    for (long r = 0; r < a.rows(); ++r) sum += double((a.row(r) - b.row(r)).squaredNorm());
    return a.size() > 0 ? sum / double(a.size()) : 0.0;
}

std::vector<long> epoch_order(std::uint64_t seed, int epoch, long rows) {
    std::vector<long> order(static_cast<std::size_t>(std::max(rows, 0L)));
    std::iota(order.begin(), order.end(), 0L);
    Rng rng(seed, kShuffleStream + std::uint64_t(epoch));
    shuffle(std::span<long>(order), rng);
    return order;
}

Result<TrainerState> start_training(const SupervisedSet& train, const TrainParams& params,
                                    std::uint64_t seed) {
    REACHDB_TRY(params.validate());
    if (train.size() < 1) return Error{"training set is empty: valid is at least 1 sample"};
    if (train.targets.rows() != train.size())
        return Error{cat("training set has ", train.size(), " inputs but ", train.targets.rows(),
                         " targets: valid is one target per input")};
    if (params.hand_loss.enabled() &&
        (train.inputs.cols() != kInputDims || train.targets.cols() != kPoseDims))
        return Error{cat("the hand loss needs a network of ", kInputDims, " inputs and ", kPoseDims,
                         " outputs (a pose): this one maps ", train.inputs.cols(), " to ",
                         train.targets.cols())};
    std::vector<int> dims{int(train.inputs.cols())};
    dims.insert(dims.end(), params.hidden_dims.begin(), params.hidden_dims.end());
    dims.push_back(int(train.targets.cols()));
    REACHDB_ASSIGN_OR_RETURN(auto mlp, make_mlp(dims, params.init, seed));
    TrainerState s;
    s.model = {std::move(mlp), fit_normalizer(train.inputs), fit_normalizer(train.targets)};
    s.best = s.model;
    s.optimizer = make_optimizer_state(params.optimizer, s.model.mlp);
    s.best_validation_loss = INFINITY;
    return s;
}

NetworkTrainer::NetworkTrainer(const SupervisedSet& train, const SupervisedSet& validation,
                               const TrainParams& params, std::uint64_t seed, TrainerState& state)
    : train_x_(train.inputs),
      train_y_(train.targets),
      val_x_(validation.inputs),
      val_y_(validation.targets),
      params_(params),
      eigen_threads_(1),
      threads_(params.threads > 0
                   ? ThreadChooser::fixed(params.threads)
                   : ThreadChooser::automatic(training_threads(params, state.model.mlp.dims()))),
      seed_(seed),
      state_(state) {
    state.model.input_norm.normalize(train_x_);
    state.model.output_norm.normalize(train_y_);
    state.model.input_norm.normalize(val_x_);
    state.model.output_norm.normalize(val_y_);
    grads_ = state.model.mlp.zeros_like();
    if (params.hand_loss.enabled()) {
        train_hand_ = hand_targets(train, params.outputs);
        val_hand_ = hand_targets(validation, params.outputs);
    }
}

double NetworkTrainer::add_hand_loss(Eigen::Ref<const MatrixRM> x, const MatrixRM& out,
                                     const std::vector<HandTarget>& targets,
                                     std::span<const long> rows, float scale,
                                     MatrixRM* d_out) const {
    if (targets.empty()) return 0;
    const Normalizer& norm = state_.model.output_norm;
    const Normalizer& in = state_.model.input_norm;
    const bool change = params_.outputs == TrainingOutputs::kChange;
    RowVector pose(kPoseDims), grad(kPoseDims);
    double sum = 0;
    for (long r = 0; r < out.rows(); ++r) {
        pose = out.row(r).cwiseProduct(norm.stddev) + norm.mean;
        if (change)
            pose += x.row(r).head(kPoseDims).cwiseProduct(in.stddev.head(kPoseDims)) +
                    in.mean.head(kPoseDims);
        grad.setZero();
        const HandError e =
            hand_error(std::span<const float>(pose.data(), kPoseDims),
                       targets[std::size_t(rows[std::size_t(r)])], params_.hand_loss,
                       d_out ? std::span<float>(grad.data(), kPoseDims) : std::span<float>());
        sum += e.loss;
        // d pose / d normalised output = stddev.
        if (d_out) d_out->row(r) += scale * grad.cwiseProduct(norm.stddev);
    }
    return sum;
}

double NetworkTrainer::validation_loss(const Mlp& mlp) const {
    if (val_x_.rows() == 0) return NAN;
    double sum = 0, hand_sum = 0;
    MatrixRM y;
    std::vector<long> rows;
    for (long start = 0; start < val_x_.rows(); start += kEvaluationBatch) {
        const long n = std::min(kEvaluationBatch, val_x_.rows() - start);
        mlp_forward(mlp, val_x_.middleRows(start, n), y);
        sum += mean_squared_error(y, val_y_.middleRows(start, n)) * double(y.size());
        rows.resize(std::size_t(n));
        std::iota(rows.begin(), rows.end(), start);
        hand_sum += add_hand_loss(val_x_.middleRows(start, n), y, val_hand_, rows, 0, nullptr);
    }
    return sum / double(val_y_.size()) + hand_sum / double(val_y_.rows());
}

EpochReport NetworkTrainer::run_epoch() {
    const auto t0 = std::chrono::steady_clock::now();
    TrainerState& s = state_;
    const int epoch = s.epochs_done;
    const double lr = params_.optimizer.rate_at(epoch, params_.epochs);

    const long n = train_x_.rows();
    const std::vector<long> order = epoch_order(seed_, epoch, n);

    const long batch = params_.batch_size;
    const long in_dims = train_x_.cols(), out_dims = train_y_.cols();
    double loss_sum = 0;
    long batches = 0;
    for (long start = 0; start < n; start += batch) {
        const auto batch_t0 = std::chrono::steady_clock::now();
#ifdef _OPENMP
        omp_set_num_threads(threads_.next());
#endif
        const long b = std::min(batch, n - start);
        batch_x_.resize(b, in_dims);
        batch_y_.resize(b, out_dims);
        for (long r = 0; r < b; ++r) {
            batch_x_.row(r) = train_x_.row(order[std::size_t(start + r)]);
            batch_y_.row(r) = train_y_.row(order[std::size_t(start + r)]);
        }
        DropoutParams dropout{
            params_.input_dropout_rate, params_.dropout_rate,
            hash_combine(seed_, kDropoutStream + std::uint64_t(epoch), std::uint64_t(batches))};
        mlp_forward_train(s.model.mlp, batch_x_, dropout, ws_);
        const MatrixRM& out = ws_.activations.back();
        // Loss = mean over the batch and the outputs of the squared error (Keras 'mse').
        d_out_.noalias() = out - batch_y_;
        loss_sum += double(d_out_.squaredNorm()) / double(d_out_.size());
        d_out_ *= 2.0f / float(d_out_.size());
        loss_sum += add_hand_loss(batch_x_, out, train_hand_,
                                  std::span(order).subspan(std::size_t(start), std::size_t(b)),
                                  1.0f / float(b), &d_out_) /
                    double(b);
        mlp_backward(s.model.mlp, ws_, d_out_, grads_);
        optimizer_step(params_.optimizer, lr, grads_, s.optimizer, s.model.mlp);
        ++batches;
        threads_.record(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_t0).count());
    }
    const auto t1 = std::chrono::steady_clock::now();

    EpochReport report;
    report.epoch = epoch + 1;
    report.record.train_loss = batches > 0 ? loss_sum / double(batches) : 0.0;
    report.record.validation_loss = validation_loss(s.model.mlp);
    report.record.learning_rate = lr;
    s.history.push_back(report.record);
    s.epochs_done = epoch + 1;
    // No validation set (loss NaN): the latest weights count as the best.
    const double v = report.record.validation_loss;
    if (std::isnan(v) || v < s.best_validation_loss) {
        s.best_validation_loss = v;
        s.best = s.model;
        s.best_epoch = epoch;
        s.epochs_since_best = 0;
        report.improved = true;
    } else {
        ++s.epochs_since_best;
    }
    if (params_.patience > 0 && s.epochs_since_best >= params_.patience) {
        s.early_stopped = true;
        s.finished = true;
    }
    if (s.epochs_done >= params_.epochs) s.finished = true;
    const auto t2 = std::chrono::steady_clock::now();
    report.seconds = std::chrono::duration<double>(t2 - t0).count();
    const double train_s = std::chrono::duration<double>(t1 - t0).count();
    report.samples_per_s = train_s > 0 ? double(n) / train_s : 0.0;
    return report;
}

}  // namespace reachdb::nn
