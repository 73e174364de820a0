// Network benchmark: the machine's own matrix-multiply peak for the shapes of
// one training step, the trainer's throughput as a fraction of it, the
// projection to the paper's full scale, and synthesis latency. One run, so
// the ratios compare like with like.
// Usage: reachdb_nn_bench [--quick] [--curve out.svg]
//   --curve: also train network 5 of the chain at the paper's size on
//   synthetic motions with SGD (the paper's) and Adam, and draw the loss curves.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/nn/mlp.hpp"
#include "core/nn/network_model.hpp"
#include "core/nn/random.hpp"
#include "core/nn/chain_evaluation.hpp"
#include "core/nn/chain_trainer.hpp"
#include "core/nn/synthesis.hpp"
#include "core/nn/trainer.hpp"
#include "tests/nn/synthetic_motions.hpp"

using namespace reachdb;
using namespace reachdb::nn;
using Clock = std::chrono::steady_clock;

namespace {
// The paper's scale (section 2.3).
constexpr double kPaperMotions = 600000;
constexpr double kPaperValidationFraction = 0.1;
constexpr int kPaperEpochs = 100;
constexpr int kNetworks = 10;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

MatrixRM random_matrix(long rows, long cols, std::uint64_t seed) {
    MatrixRM m(rows, cols);
    Rng rng(seed);
    for (long i = 0; i < m.size(); ++i) m.data()[i] = float(rng.uniform() - 0.5);
    return m;
}

// FLOPs of one training step per sample: forward X W for every layer, and
// backward X^T D (every layer) and D W^T (all but the first).
double training_flops_per_sample(const std::vector<int>& dims) {
    double f = 0;
    for (std::size_t l = 0; l + 1 < dims.size(); ++l) {
        const double mac = double(dims[l]) * dims[l + 1];
        f += 2 * mac * (l == 0 ? 2 : 3);
    }
    return f;
}

// Machine load from other processes varies during a run, so every rate is
// the best of several short windows (and the trainer's the best epoch).
constexpr int kWindows = 5;

template <class Step>
double best_rate(Step&& step, double work_per_step, double min_seconds) {
    double best = 0;
    for (int w = 0; w < kWindows; ++w) {
        long steps = 0;
        const auto t0 = Clock::now();
        double elapsed = 0;
        while (elapsed < min_seconds / kWindows) {
            step();
            ++steps;
            elapsed = seconds_since(t0);
        }
        best = std::max(best, work_per_step * double(steps) / elapsed);
    }
    return best;
}

// The same GEMMs as one training step of a batch, nothing else: the peak.
double gemm_peak_gflops(const std::vector<int>& dims, long batch, double min_seconds) {
    std::vector<MatrixRM> w, a, d, gw, dx;
    for (std::size_t l = 0; l + 1 < dims.size(); ++l) {
        w.push_back(random_matrix(dims[l], dims[l + 1], 1 + l));
        a.push_back(random_matrix(batch, dims[l], 11 + l));
        d.push_back(random_matrix(batch, dims[l + 1], 21 + l));
        gw.push_back(MatrixRM(dims[l], dims[l + 1]));
        dx.push_back(MatrixRM(batch, dims[l]));
    }
    MatrixRM z;
    auto step = [&] {
        for (std::size_t l = 0; l < w.size(); ++l) {
            z.noalias() = a[l] * w[l];
            gw[l].noalias() = a[l].transpose() * d[l];
            if (l > 0) dx[l].noalias() = d[l] * w[l].transpose();
        }
    };
    return best_rate(step, training_flops_per_sample(dims) * double(batch), min_seconds) / 1e9;
}

double square_gemm_gflops(long n, double min_seconds) {
    const MatrixRM a = random_matrix(n, n, 5), b = random_matrix(n, n, 6);
    MatrixRM c(n, n);
    return best_rate([&] { c.noalias() = a * b; }, 2.0 * double(n) * n * n, min_seconds) / 1e9;
}
}  // namespace

struct Curve {
    std::string name;
    const char* colour;
    bool dashed;
    std::vector<double> values;
};

// A log-scale line chart of loss per epoch as a standalone SVG.
void write_curves_svg(const char* path, const std::vector<Curve>& curves, const char* title) {
    const double w = 640, h = 360, left = 70, right = 170, top = 40, bottom = 50;
    double lo = 1e30, hi = -1e30;
    std::size_t epochs = 0;
    for (const Curve& c : curves) {
        epochs = std::max(epochs, c.values.size());
        for (double v : c.values) lo = std::min(lo, std::log10(v)), hi = std::max(hi, std::log10(v));
    }
    lo = std::floor(lo), hi = std::ceil(hi);
    if (hi <= lo) hi = lo + 1;
    auto x = [&](double e) { return left + (w - left - right) * (epochs > 1 ? e / double(epochs - 1) : 0.0); };
    auto y = [&](double v) { return top + (h - top - bottom) * (hi - std::log10(v)) / (hi - lo); };
    std::FILE* f = std::fopen(path, "w");
    if (!f) return;
    std::fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
                 "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n", w, h);
    std::fprintf(f, "<text x=\"%.0f\" y=\"22\" font-size=\"14\">%s</text>\n", left, title);
    for (double d = lo; d <= hi + 1e-9; d += 1) {
        std::fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", left, w - right, y(std::pow(10, d)), y(std::pow(10, d)));
        std::fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">1e%d</text>\n", left - 6, y(std::pow(10, d)) + 4, int(d));
    }
    for (std::size_t e = 0; e < epochs; e += std::max<std::size_t>(1, epochs / 10))
        std::fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%zu</text>\n", x(double(e)), h - bottom + 18, e + 1);
    std::fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">epoch</text>\n", (left + w - right) / 2, h - 10);
    std::fprintf(f, "<text transform=\"translate(18 %.1f) rotate(-90)\" text-anchor=\"middle\">normalised MSE</text>\n", (top + h - bottom) / 2);
    for (std::size_t i = 0; i < curves.size(); ++i) {
        const Curve& c = curves[i];
        std::fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\"%s points=\"", c.colour, c.dashed ? " stroke-dasharray=\"6 4\"" : "");
        for (std::size_t e = 0; e < c.values.size(); ++e) std::fprintf(f, "%.1f,%.1f ", x(double(e)), y(c.values[e]));
        std::fprintf(f, "\"/>\n");
        const double ly = top + 18.0 * double(i);
        std::fprintf(f, "<line x1=\"%.1f\" x2=\"%.1f\" y1=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" stroke-width=\"2\"%s/>\n", w - right + 10, w - right + 34, ly, ly, c.colour, c.dashed ? " stroke-dasharray=\"6 4\"" : "");
        std::fprintf(f, "<text x=\"%.1f\" y=\"%.1f\">%s</text>\n", w - right + 40, ly + 4, c.name.c_str());
    }
    std::fprintf(f, "</svg>\n");
    std::fclose(f);
}

// Network 5 of the chain, paper size, synthetic motions: SGD (paper) vs Adam.
void learning_curves(const char* path) {
    const ChainDataset data = *make_chain_dataset(test::synthetic_motions(4000, 12));
    const DataSplit split = split_dataset(data.size(), 0.1, 1);
    const SupervisedSet tr = network_set(data, 5, split.training);
    const SupervisedSet va = network_set(data, 5, split.validation);
    std::vector<Curve> curves;
    const struct { const char* name; OptimizerKind kind; double lr; const char* colour; } runs[] = {
        {"SGD 0.01", OptimizerKind::kSgd, 0.01, "#1f77b4"},
        {"Adam 1e-3", OptimizerKind::kAdam, 1e-3, "#d62728"}};
    for (const auto& run : runs) {
        TrainParams p;
        p.epochs = 30;
        p.patience = 0;
        p.optimizer.kind = run.kind;
        p.optimizer.learning_rate = run.lr;
        TrainerState s = *start_training(tr, p, 3);
        NetworkTrainer t(tr, va, p, 3, s);
        while (!s.finished) t.run_epoch();
        Curve train{std::string(run.name) + " train", run.colour, true, {}};
        Curve val{std::string(run.name) + " validation", run.colour, false, {}};
        for (const EpochRecord& e : s.history) {
            train.values.push_back(e.train_loss);
            val.values.push_back(e.validation_loss);
        }
        std::printf("curve %s: train %.5f, validation %.5f after %d epochs\n", run.name,
                    train.values.back(), val.values.back(), p.epochs);
        curves.push_back(train);
        curves.push_back(val);
    }
    write_curves_svg(path, curves, "Network 5, 100-800-600-91, dropout 0.5, 3600 synthetic motions");
    std::printf("wrote %s\n", path);
}

int main(int argc, char** argv) {
    bool quick = false;
    const char* curve_path = nullptr;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--quick") == 0) quick = true;
        else if (std::strcmp(argv[i], "--curve") == 0 && i + 1 < argc) curve_path = argv[++i];
        else {
            std::fprintf(stderr, "usage: reachdb_nn_bench [--quick] [--curve out.svg]\n");
            return 2;
        }
    }
    const double min_seconds = quick ? 0.5 : 3.0;
    const long train_samples = quick ? 8192 : 40000;
    const int epochs = quick ? 1 : 3;

    TrainParams params;  // the paper's: 800/600, batch 128, dropout 0.5, SGD
    params.epochs = epochs;
    params.patience = 0;
    const std::vector<int> dims = {100, 800, 600, 91};
    if (std::FILE* f = std::fopen("/proc/loadavg", "r")) {
        char line[128] = {};
        if (std::fgets(line, sizeof line, f)) std::printf("load average (1, 5, 15 min): %.14s\n", line);
        std::fclose(f);
    }
    std::printf("threads: %d (Eigen), batch %d, network 100-800-600-91\n", thread_count(),
                params.batch_size);

    const double square = square_gemm_gflops(1024, min_seconds);
    const double peak = gemm_peak_gflops(dims, params.batch_size, min_seconds);
    std::printf("GEMM 1024^3 float:                       %8.1f GFLOP/s\n", square);
    std::printf("GEMM peak, shapes of one training step:  %8.1f GFLOP/s\n", peak);

    SupervisedSet train{random_matrix(train_samples, 100, 31), random_matrix(train_samples, 91, 32)};
    SupervisedSet validation{random_matrix(train_samples / 10, 100, 33),
                             random_matrix(train_samples / 10, 91, 34)};
    auto state = start_training(train, params, 7);
    if (!state) {
        std::fprintf(stderr, "%s\n", state.error().message.c_str());
        return 2;
    }
    NetworkTrainer trainer(train, validation, params, 7, *state);
    double best_rate = 0, epoch_s = 0;
    for (int e = 0; e < epochs; ++e) {
        const EpochReport r = trainer.run_epoch();
        if (r.samples_per_s > best_rate) best_rate = r.samples_per_s;
        epoch_s = r.seconds;
        std::printf("epoch %d: %.2f s, %.0f samples/s, loss %.4f, validation %.4f\n", r.epoch,
                    r.seconds, r.samples_per_s, r.record.train_loss, r.record.validation_loss);
    }
    const double flops = training_flops_per_sample(dims);
    const double train_gflops = best_rate * flops / 1e9;
    std::printf("training: %.0f samples/s = %.1f GFLOP/s (%.2f MFLOP/sample)\n", best_rate,
                train_gflops, flops / 1e6);
    std::printf("training / GEMM peak:                    %8.1f %%\n", 100 * train_gflops / peak);

    // Paper scale: one epoch of one network = the training split, plus the
    // validation pass (inference, ~1/3 of a training sample's FLOPs).
    const double train_rows = kPaperMotions * (1 - kPaperValidationFraction);
    const double val_fraction_of_epoch =
        (epoch_s * best_rate - double(train_samples)) / double(train_samples);  // measured overhead
    const double per_epoch_s = train_rows / best_rate * (1 + std::max(0.0, val_fraction_of_epoch));
    const double total_s = per_epoch_s * kPaperEpochs * kNetworks;
    std::printf("paper scale: %.0f training motions: %.1f s per epoch per network; "
                "x %d epochs x %d networks = %.1f h\n",
                train_rows, per_epoch_s, kPaperEpochs, kNetworks, total_s / 3600);

    // The whole chain at the paper's size on synthetic ground truth
    // (tests/nn/synthetic_motions.hpp): data gathering, 10 networks, then synthesis.
    const int motions_n = quick ? 1000 : 4000;
    const ChainDataset data = *make_chain_dataset(test::synthetic_motions(motions_n, 3));
    TrainParams chain_params;
    chain_params.epochs = 1;
    chain_params.optimizer.kind = OptimizerKind::kAdam;
    chain_params.optimizer.learning_rate = 1e-3;
    ChainTrainingState cs = *start_chain_training(data, chain_params, "bench");
    double chain_rate = 0;
    const auto tc = Clock::now();
    if (Status st = train_chain(data, cs, [&](const ChainProgress& p) {
            chain_rate += p.epoch.samples_per_s / kNetworks;
            return true;
        });
        !st.ok()) {
        std::fprintf(stderr, "%s\n", st.error().message.c_str());
        return 2;
    }
    std::printf("chain training, %d motions x 10 networks x 1 epoch: %.1f s, %.0f samples/s mean\n",
                motions_n, seconds_since(tc), chain_rate);
    const NetworkChain chain = *finish_chain(cs);

    Rng rng(17);
    std::vector<ReachParams> requests;
    const int batch_n = quick ? 256 : 2000;
    for (int i = 0; i < batch_n; ++i) requests.push_back(test::random_request(rng));
    SynthesisParams sp;  // 30 fps, no corrector
    const int singles = quick ? 20 : 100;
    auto t_single = Clock::now();
    for (int i = 0; i < singles; ++i) (void)synthesize(chain, std::span(requests).subspan(i, 1), sp);
    const double single_us = seconds_since(t_single) / singles * 1e6;
    auto t_batch = Clock::now();
    const auto batch = synthesize(chain, requests, sp);
    const double batch_us = seconds_since(t_batch) / batch_n * 1e6;
    double frames = 0;
    for (const auto& m : *batch) frames += double(m.motion.frames.size());
    // The chain alone, batched: 10 forward passes.
    MatrixRM starts(batch_n, kPoseDims), conditions(batch_n, kConditionDims), keyframes;
    for (int i = 0; i < batch_n; ++i) {
        starts.row(i) = data.keyframes.row(i % data.size()).head(kPoseDims);
        conditions.row(i) = condition_row(requests[std::size_t(i)]);
    }
    auto t_chain = Clock::now();
    run_chain(chain, starts, conditions, keyframes);
    const double chain_us = seconds_since(t_chain) / batch_n * 1e6;
    std::printf("synthesis latency: single %.0f us/motion, batch of %d %.1f us/motion "
                "(chain alone %.1f us/motion), %.0f frames/motion at 30 fps\n",
                single_us, batch_n, batch_us, chain_us, frames / batch_n);
    if (curve_path) learning_curves(curve_path);
    return 0;
}
