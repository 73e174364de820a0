#include "core/nn/trainer.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/nn/random.hpp"

using namespace reachdb::nn;

namespace {
// y = (sin(2 x0) + x1 x2, x0 - x2^2): smooth, non-linear, every input matters.
SupervisedSet known_function(long n, std::uint64_t seed) {
    SupervisedSet s{MatrixRM(n, 3), MatrixRM(n, 2)};
    Rng rng(seed);
    for (long r = 0; r < n; ++r) {
        for (int c = 0; c < 3; ++c) s.inputs(r, c) = float(2 * rng.uniform() - 1);
        const float x0 = s.inputs(r, 0), x1 = s.inputs(r, 1), x2 = s.inputs(r, 2);
        s.targets(r, 0) = std::sin(2 * x0) + x1 * x2;
        s.targets(r, 1) = x0 - x2 * x2;
    }
    return s;
}

TrainParams small_params(OptimizerKind kind, double lr) {
    TrainParams p;
    p.hidden_dims = {32, 32};
    p.epochs = 30;
    p.batch_size = 32;
    p.dropout_rate = 0;
    p.patience = 0;
    p.optimizer.kind = kind;
    p.optimizer.learning_rate = lr;
    return p;
}

TrainerState train(const SupervisedSet& tr, const SupervisedSet& va, const TrainParams& p,
                   int epochs = -1) {
    TrainerState s = *start_training(tr, p, 11);
    NetworkTrainer t(tr, va, p, 11, s);
    for (int e = 0; !s.finished && (epochs < 0 || e < epochs); ++e) t.run_epoch();
    return s;
}

bool same_weights(const Mlp& a, const Mlp& b) {
    for (std::size_t l = 0; l < a.layers.size(); ++l)
        if (a.layers[l].weights != b.layers[l].weights || a.layers[l].bias != b.layers[l].bias)
            return false;
    return true;
}
}  // namespace

TEST_CASE("a tiny network learns a known function with each optimizer", "[nn][trainer]") {
    const SupervisedSet tr = known_function(2000, 1), va = known_function(400, 2);
    // Normalised targets have variance 1, so predicting the mean scores 1;
    // a learned fit of this smooth map gets below 0.05 within 30 epochs.
    constexpr double kLearnedLoss = 0.05;
    const auto [kind, lr] =
        GENERATE(std::pair{OptimizerKind::kSgd, 0.1}, std::pair{OptimizerKind::kMomentum, 0.02},
                 std::pair{OptimizerKind::kAdam, 3e-3});
    INFO(optimizer_name(kind));
    const TrainerState s = train(tr, va, small_params(kind, lr));
    CHECK(s.epochs_done == 30);
    CHECK(s.history.front().validation_loss > s.best_validation_loss);
    CHECK(s.best_validation_loss < kLearnedLoss);
}

TEST_CASE("training is deterministic and resumes bit for bit", "[nn][trainer]") {
    const SupervisedSet tr = known_function(500, 3), va = known_function(100, 4);
    TrainParams p = small_params(OptimizerKind::kAdam, 1e-3);
    p.epochs = 4;
    p.dropout_rate = 0.5f;
    const TrainerState a = train(tr, va, p), b = train(tr, va, p);
    CHECK(same_weights(a.model.mlp, b.model.mlp));

    // Stop after 2 epochs, carry the state over (as a checkpoint would), finish.
    TrainerState half = train(tr, va, p, 2);
    CHECK_FALSE(half.finished);
    TrainerState resumed = half;
    NetworkTrainer t(tr, va, p, 11, resumed);
    while (!resumed.finished) t.run_epoch();
    CHECK(resumed.epochs_done == 4);
    CHECK(same_weights(resumed.model.mlp, a.model.mlp));
    CHECK(resumed.history.back().validation_loss == a.history.back().validation_loss);
}

TEST_CASE("two-thread training is deterministic", "[nn][trainer]") {
    const SupervisedSet tr = known_function(400, 8), va = known_function(100, 9);
    TrainParams p = small_params(OptimizerKind::kMomentum, 1e-2);
    p.hidden_dims = {256, 256};  // big enough for Eigen to split its products
    p.batch_size = 100;
    p.epochs = 2;
    p.dropout_rate = 0.5f;
    p.threads = 2;
    CHECK(training_threads(p, std::vector<int>{3, 256, 256, 2}) == 2);
    const TrainerState a = train(tr, va, p), b = train(tr, va, p);
    CHECK(same_weights(a.model.mlp, b.model.mlp));
    p.threads = 0;
    CHECK(training_threads(p, std::vector<int>{3, 32, 32, 2}) == 1);
}

TEST_CASE("an epoch's sample order is a permutation of (seed, epoch) only", "[nn][trainer]") {
    constexpr long kRows = 1000;
    const std::vector<long> order = epoch_order(11, 3, kRows);
    std::vector<long> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<long> identity(kRows);
    std::iota(identity.begin(), identity.end(), 0L);
    CHECK(sorted == identity);
    CHECK(order != identity);
    // The same (seed, epoch) always gives the same order; another seed or epoch another.
    CHECK(epoch_order(11, 3, kRows) == order);
    CHECK(epoch_order(12, 3, kRows) != order);
    CHECK(epoch_order(11, 4, kRows) != order);
    CHECK(epoch_order(11, 0, 0).empty());
}

TEST_CASE("early stopping keeps the best weights", "[nn][trainer]") {
    // Targets that are noise: the validation loss cannot keep improving.
    SupervisedSet tr = known_function(300, 5), va = known_function(300, 6);
    Rng rng(7);
    for (long i = 0; i < tr.targets.size(); ++i) tr.targets.data()[i] = float(rng.normal());
    for (long i = 0; i < va.targets.size(); ++i) va.targets.data()[i] = float(rng.normal());
    TrainParams p = small_params(OptimizerKind::kAdam, 1e-2);
    p.hidden_dims = {128, 128};
    p.epochs = 200;
    p.patience = 3;
    const TrainerState s = train(tr, va, p);
    CHECK(s.early_stopped);
    CHECK(s.epochs_done < 200);
    CHECK(s.epochs_done == s.best_epoch + 1 + p.patience);
    TrainerState probe = s;
    NetworkTrainer t(tr, va, p, 11, probe);
    CHECK(t.validation_loss(s.best.mlp) == s.best_validation_loss);
}

TEST_CASE("training parameters and schedules are validated", "[nn][trainer]") {
    TrainParams p;
    CHECK(p.validate().ok());
    p.batch_size = 0;
    CHECK(p.validate().error().message.find("batch size 0") != std::string::npos);
    p = {};
    p.dropout_rate = 1.0f;
    CHECK_FALSE(p.validate().ok());
    p = {};
    p.optimizer.learning_rate = -1;
    CHECK(p.validate().error().message.find("learning rate -1") != std::string::npos);
    CHECK(parse_optimizer("adam").value() == OptimizerKind::kAdam);
    CHECK(parse_optimizer("rmsprop").error().message.find("valid are sgd, momentum, adam") !=
          std::string::npos);

    OptimizerParams o;
    o.learning_rate = 0.1;
    CHECK(o.rate_at(50, 100) == 0.1);
    o.schedule = LearningRateSchedule::kStep;
    o.step_epochs = 10;
    o.step_factor = 0.5;
    CHECK(o.rate_at(25, 100) == Approx(0.025));
    o.schedule = LearningRateSchedule::kCosine;
    o.min_fraction = 0.1;
    CHECK(o.rate_at(0, 100) == Approx(0.1));
    CHECK(o.rate_at(99, 100) == Approx(0.01));
}

TEST_CASE("training gives the same weights on one thread and on two", "[nn][trainer]") {
    // The paper's widths, so block_product splits every product into blocks.
    const SupervisedSet tr = known_function(400, 8), va = known_function(100, 9);
    TrainParams p = small_params(OptimizerKind::kAdam, 1e-3);
    p.hidden_dims = {800, 600};
    p.batch_size = 128;
    p.epochs = 1;
    p.dropout_rate = 0.5f;
    p.threads = 1;
    const TrainerState one = train(tr, va, p);
    p.threads = 2;
    const TrainerState two = train(tr, va, p);
    CHECK(same_weights(one.model.mlp, two.model.mlp));
    p.threads = 0;  // automatic: switches between 1 and every core as it measures
    CHECK(same_weights(one.model.mlp, train(tr, va, p).model.mlp));
}

TEST_CASE("the automatic thread count runs on whichever count was measured faster",
          "[nn][trainer]") {
    using C = ThreadChooser;
    // Units run as a machine would: `one_s` at one thread, `all_s` at four.
    const auto run = [](C& c, int units, double one_s, double all_s) {
        std::vector<int> counts;
        for (int u = 0; u < units; ++u) {
            counts.push_back(c.next());
            c.record(counts.back() == 1 ? one_s : all_s);
        }
        return counts;
    };
    C idle = C::automatic(4);
    std::vector<int> counts = run(idle, C::kWindow, 0.04, 0.012);
    CHECK(std::count(counts.begin(), counts.end(), 1) == C::kProbe);  // only its probe
    // Another process takes the cores: the next window probes and drops to one thread.
    counts = run(idle, C::kWindow, 0.04, 0.16);
    CHECK(std::count(counts.begin(), counts.end(), 4) == C::kProbe);
    CHECK(counts.back() == 1);
    // And back when they are free again.
    counts = run(idle, C::kWindow, 0.04, 0.012);
    CHECK(counts.back() == 4);
    // All cores only a little faster: one thread, which loses nothing to itself.
    counts = run(idle, C::kWindow, 0.04, 0.038);
    CHECK(counts.back() == 1);
    // One probe unit preempted (twenty times its time) does not decide the window.
    C noisy = C::automatic(4);
    counts.clear();
    for (int u = 0; u < C::kWindow; ++u) {
        counts.push_back(noisy.next());
        const bool preempted = u == C::kProbe + 2;
        noisy.record(counts.back() == 1 ? 0.04 : (preempted ? 0.25 : 0.012));
    }
    CHECK(counts.back() == 4);
    C fixed = C::fixed(3);
    counts = run(fixed, C::kWindow, 0.01, 1.0);
    CHECK(std::count(counts.begin(), counts.end(), 3) == C::kWindow);
    C single = C::automatic(1);
    CHECK(run(single, 20, 1, 1) == std::vector<int>(20, 1));
}
