#pragma once
// Training of one network by minibatch gradient descent on the mean squared
// error of the normalised outputs, as in the paper (section 2.3: SGD, 100
// epochs, batch 128, dropout 0.5), with early stopping on a validation set.
// All state lives in TrainerState so a run can stop after any epoch and
// resume from a checkpoint with the same result as an uninterrupted run.
#include <cstdint>
#include <string>
#include <vector>

#include "core/nn/hand_loss.hpp"
#include "core/nn/network_model.hpp"
#include "core/nn/optimizer.hpp"
#include "core/nn/thread_chooser.hpp"

namespace reachdb::nn {

// The pose network i > 0 of the chain learns from: the ground truth's
// keyframe i (teacher forcing, the paper's section 2.2) or the keyframe the
// trained networks 0 .. i-1 predict for the same motion, as synthesis feeds
// it. Chained inputs teach each network to correct its predecessors' errors
// instead of meeting them first in use (docs/network.md, "Chained training").
// One network alone (bench, tests) ignores it.
enum class TrainingInputs { kGroundTruth = 0, kChained = 1 };
const char* training_inputs_name(TrainingInputs inputs);  // "ground-truth", "chained"

// The most weights the hidden layers may hold between them (w1*w2 + w2*w3
// ...): 10^8 floats are 400 MB a copy, and training keeps about six copies
// of a network (weights, best, gradient, two Adam moments, the checkpoint)
// while the chain keeps all ten, so the bound keeps a chain within the
// memory of a 24 GB machine. The paper's 800,600 holds 480,000.
inline constexpr std::int64_t kMaxHiddenWeights = 100'000'000;

// What network i's 91 outputs are: keyframe i + 1 itself (the paper) or its
// change from the input keyframe i, which the chain adds back before the
// quaternions are renormalised. A change is small, so its normalised units
// are finer than the whole pose's.
enum class TrainingOutputs { kPose = 0, kChange = 1 };
const char* training_outputs_name(TrainingOutputs outputs);  // "pose", "change"

// Where the goal position in a network's input is measured from: the world
// origin (the paper: the standing start's frame) or the palm of the input
// pose, in world axes, so each network sees how far the hand still has to go.
enum class GoalInput { kWorld = 0, kFromPalm = 1 };
const char* goal_input_name(GoalInput goal);  // "world", "palm"

struct TrainParams {
    std::vector<int> hidden_dims = {800, 600};  // paper, section 2.2
    int epochs = 100;
    int batch_size = 128;
    float dropout_rate = 0.5f;        // on each hidden layer's output
    float input_dropout_rate = 0.0f;  // on the network input
    // Chained by default: 3x lower chained MSE than the paper's teacher forcing
    // at the same epochs (docs/network.md, "Chained training").
    TrainingInputs inputs = TrainingInputs::kChained;
    TrainingOutputs outputs = TrainingOutputs::kPose;
    GoalInput goal_input = GoalInput::kWorld;
    OptimizerParams optimizer;
    // The palm and hand rotation of the predicted pose beside the pose MSE;
    // off (the paper's loss) by default.
    HandLossParams hand_loss;
    WeightInit init = WeightInit::kGlorotUniform;
    // Stop when the validation loss has not improved for this many epochs and
    // keep the best weights; 0 trains all epochs (and still keeps the best).
    int patience = 10;
    double validation_fraction = 0.1;  // of the motions (paper: 60,000 of 600,000)
    std::uint64_t seed = 1;
    // 0 = automatic: for networks big enough to gain from threads
    // (kMinParallelBatchFlops), every core or one thread, whichever the
    // batches are measured to run faster on as the load changes
    // (ThreadChooser); one thread for small ones. The weights are the same
    // on any thread count (block_product.hpp).
    int threads = 0;

    Status validate() const;
};

// The recipe in one line, for eval and logs: "inputs chained, goal from
// palm, outputs change, hand loss 1,1, hidden 800,600, dropout 0.5, adam
// 0.001 cosine, 10 epochs".
std::string recipe_text(const TrainParams& params);

// Below this many FLOPs per training batch, a second thread costs more in
// synchronisation than it gains (measured: a 100-64-64-91 network with batch
// 32, 2.6 MFLOP, ran 20x slower on two busy cores than on one). The paper's
// network at batch 128 does 450 MFLOP.
inline constexpr double kMinParallelBatchFlops = 5e7;

// The most threads training uses for a network shape and batch
// (params.threads unless 0; automatic ones may run on fewer).
int training_threads(const TrainParams& params, std::span<const int> dims);

// Inputs and targets in raw units, one sample per row.
struct SupervisedSet {
    MatrixRM inputs;   // #samples by #inputs
    MatrixRM targets;  // #samples by #outputs
    long size() const { return inputs.rows(); }
};

// The losses below are the normalised MSE plus, when TrainParams::hand_loss
// is on, the mean hand terms (core/nn/hand_loss.hpp).
struct EpochRecord {
    double train_loss = 0;       // mean loss over the epoch's batches, with dropout
    double validation_loss = 0;  // loss of the validation set, no dropout
    double learning_rate = 0;
};

struct TrainerState {
    NetworkModel model;  // current weights
    NetworkModel best;   // weights of the best validation loss so far
    OptimizerState optimizer;
    int epochs_done = 0;
    int best_epoch = -1;  // 0-based epoch of `best`
    int epochs_since_best = 0;
    double best_validation_loss = 0;
    bool finished = false;  // all epochs run or stopped early
    bool early_stopped = false;
    std::vector<EpochRecord> history;
};

// A fresh state: normalisers fitted on the training set, weights initialised from the seed.
Result<TrainerState> start_training(const SupervisedSet& train, const TrainParams& params,
                                    std::uint64_t seed);

struct EpochReport {
    int epoch = 0;  // 1-based, of params.epochs
    EpochRecord record;
    bool improved = false;
    double seconds = 0;
    double samples_per_s = 0;
};

class NetworkTrainer {
  public:
    // Keeps normalised copies of the sets; state is trained in place.
    NetworkTrainer(const SupervisedSet& train, const SupervisedSet& validation,
                   const TrainParams& params, std::uint64_t seed, TrainerState& state);
    // One epoch; state.finished says when to stop calling.
    EpochReport run_epoch();
    // The loss of an Mlp on the validation set.
    double validation_loss(const Mlp& mlp) const;

  private:
    // Adds the hand terms of rows of normalised outputs (row r is the sample
    // targets[rows[r]]) to d_out (scaled by `scale`, may be empty); returns their sum.
    // x: the rows' normalised inputs (their pose is the base of change outputs).
    double add_hand_loss(Eigen::Ref<const MatrixRM> x, const MatrixRM& out,
                         const std::vector<HandTarget>& targets, std::span<const long> rows,
                         float scale, MatrixRM* d_out) const;

    MatrixRM train_x_, train_y_, val_x_, val_y_;
    std::vector<HandTarget> train_hand_, val_hand_;  // empty unless the hand loss is on
    TrainParams params_;
    ThreadScope eigen_threads_;  // one: the blocks of block_product are the parallel work
    ThreadChooser threads_;
    std::uint64_t seed_;
    TrainerState& state_;
    Mlp grads_;
    MlpWorkspace ws_;
    MatrixRM batch_x_, batch_y_, d_out_;
};

// The sample order of training epoch `epoch` (0-based) over `rows` samples:
// a permutation of 0 .. rows-1 that depends on (seed, epoch, rows) only, so a
// resumed run repeats it and bench/torch_bench.cpp can hand it to PyTorch.
std::vector<long> epoch_order(std::uint64_t seed, int epoch, long rows);

// Mean over all entries of (a - b)^2, accumulated in double in a fixed order.
double mean_squared_error(const MatrixRM& a, const MatrixRM& b);

}  // namespace reachdb::nn
