#include "core/nn/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "core/nn/random.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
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
    if (patience < 0) return Error{cat("patience ", patience, ": valid is >= 0 (0 = off)")};
    if (!(validation_fraction > 0 && validation_fraction < 1))
        return Error{cat("validation fraction ", validation_fraction, ": valid is 0 < f < 1")};
    if (threads < 0) return Error{cat("threads ", threads, ": valid is >= 0 (0 = all)")};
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
      threads_(training_threads(params, state.model.mlp.dims())),
      seed_(seed),
      state_(state) {
    state.model.input_norm.normalize(train_x_);
    state.model.output_norm.normalize(train_y_);
    state.model.input_norm.normalize(val_x_);
    state.model.output_norm.normalize(val_y_);
    grads_ = state.model.mlp.zeros_like();
}

double NetworkTrainer::validation_loss(const Mlp& mlp) const {
    if (val_x_.rows() == 0) return NAN;
    double sum = 0;
    MatrixRM y;
    for (long start = 0; start < val_x_.rows(); start += kEvaluationBatch) {
        const long n = std::min(kEvaluationBatch, val_x_.rows() - start);
        mlp_forward(mlp, val_x_.middleRows(start, n), y);
        sum += mean_squared_error(y, val_y_.middleRows(start, n)) * double(y.size());
    }
    return sum / double(val_y_.size());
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
        mlp_backward(s.model.mlp, ws_, d_out_, grads_);
        optimizer_step(params_.optimizer, lr, grads_, s.optimizer, s.model.mlp);
        ++batches;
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
