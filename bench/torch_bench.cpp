// reachdb's trainer against PyTorch from Debian (python3-torch 1.13, run by
// Debian's /usr/bin/python3) in one run: the same network (the paper's
// 100-800-600-91, ELU, dropout 0.5, Glorot-uniform), the same optimizer (SGD,
// learning rate 0.01, batch 128), the same thread count and the same
// normalised data: one network's training set from ground-truth motions of
// core/generate, split by the generator's held-out flag. Prints samples/s and
// the validation MSE after every epoch for both, and the ratios. With --seeds
// S both train S times (seeds 7, 8, ...: initial weights, shuffles, dropout)
// and the final validation MSEs are compared as mean and standard deviation,
// so a gap can be told from seed variance. With --same-start PyTorch loads
// reachdb's initial weights and every epoch's sample order (epoch_order) per
// seed, so the runs are paired: only the dropout masks differ, and with
// --dropout 0 nothing does (the validation MSEs must agree to float rounding).
// Figures on docs/RESULTS.md ("Training").
//   nn_torch_bench [--motions N] [--network K] [--epochs E] [--threads T] [--seeds S]
//                  [--dropout R] [--same-start] [--dir D]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/generate/batch.hpp"
#include "core/nn/chain_dataset.hpp"
#include "core/nn/trainer.hpp"

using namespace reachdb;
using namespace reachdb::nn;

namespace {

struct Options {
    long motions = 20000;
    int network = 5;  // mid-chain: the pose moves most between keyframes 5 and 6
    int epochs = 5;
    int threads = 2;
    int seeds = 1;
    float dropout = 0.5f;     // the paper's, on each hidden layer
    bool same_start = false;  // PyTorch starts from reachdb's weights and uses its order
    std::filesystem::path dir = std::filesystem::temp_directory_path() / "reachdb-torch-bench";
};

struct EpochFigures {
    double samples_per_s = 0, validation_mse = 0;
};

[[noreturn]] void die(const std::string& what) {
    std::fprintf(stderr, "nn_torch_bench: %s\n", what.c_str());
    std::exit(2);
}

void write_floats(const std::filesystem::path& path, const MatrixRM& m) {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(m.data()), std::streamsize(m.size() * sizeof(float)));
    if (!out) die("cannot write " + path.string());
}

// reachdb's initial weights of one seed, each layer's weights (#inputs by
// #outputs, row-major, as Layer stores them) then its bias, float32; and
// every epoch's sample order, int64, one epoch after another.
void write_same_start(const std::filesystem::path& dir, const SupervisedSet& train,
                      const TrainParams& params, std::uint64_t seed) {
    auto state = start_training(train, params, seed);
    if (!state) die(state.error().message);
    std::ofstream weights(dir / "start_weights.f32", std::ios::binary);
    for (const Layer& layer : state->model.mlp.layers) {
        weights.write(reinterpret_cast<const char*>(layer.weights.data()),
                      std::streamsize(layer.weights.size() * sizeof(float)));
        weights.write(reinterpret_cast<const char*>(layer.bias.data()),
                      std::streamsize(layer.bias.size() * sizeof(float)));
    }
    if (!weights) die("cannot write " + (dir / "start_weights.f32").string());
    std::ofstream order(dir / "order.i64", std::ios::binary);
    for (int epoch = 0; epoch < params.epochs; ++epoch) {
        std::vector<std::int64_t> rows;
        for (long r : epoch_order(seed, epoch, train.size())) rows.push_back(r);
        order.write(reinterpret_cast<const char*>(rows.data()),
                    std::streamsize(rows.size() * sizeof(std::int64_t)));
    }
    if (!order) die("cannot write " + (dir / "order.i64").string());
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--same-start") {
            o.same_start = true;
            --i;  // a flag: no value
            continue;
        }
        if (i + 1 == argc) die("option " + a + " needs a value");
        const char* v = argv[i + 1];
        if (a == "--motions")
            o.motions = std::atol(v);
        else if (a == "--network")
            o.network = std::atoi(v);
        else if (a == "--epochs")
            o.epochs = std::atoi(v);
        else if (a == "--threads")
            o.threads = std::atoi(v);
        else if (a == "--seeds")
            o.seeds = std::atoi(v);
        else if (a == "--dropout")
            o.dropout = float(std::atof(v));
        else if (a == "--dir")
            o.dir = v;
        else
            die("unknown option " + a +
                ": valid are --motions --network --epochs --threads --seeds --dropout "
                "--same-start --dir");
    }
    if (o.motions < 100 || o.network < 0 || o.network >= kNetworkCount || o.epochs < 1 ||
        o.threads < 1 || o.seeds < 1 || !(o.dropout >= 0 && o.dropout < 1))
        die("--motions >= 100, --network 0..9, --epochs >= 1, --threads >= 1, --seeds >= 1, "
            "0 <= --dropout < 1");
    return o;
}

constexpr std::uint64_t kFirstSeed = 7;

// reachdb's run of one seed: figures per epoch, printed as they come.
std::vector<EpochFigures> train_reachdb(const SupervisedSet& train, const SupervisedSet& val,
                                        const TrainParams& params, std::uint64_t seed) {
    auto state = start_training(train, params, seed);
    if (!state) die(state.error().message);
    std::vector<EpochFigures> figures;
    NetworkTrainer trainer(train, val, params, seed, *state);
    while (!state->finished) {
        const EpochReport r = trainer.run_epoch();
        figures.push_back({r.samples_per_s, r.record.validation_loss});
        std::printf(
            "reachdb seed %llu epoch %d: %.2f s, %.0f samples/s, loss %.7f, validation %.7f\n",
            static_cast<unsigned long long>(seed), r.epoch, r.seconds, r.samples_per_s,
            r.record.train_loss, r.record.validation_loss);
    }
    return figures;
}

// PyTorch's run of one seed on the data written to dir.
std::vector<EpochFigures> train_torch(const Options& o, const TrainParams& params,
                                      std::uint64_t seed) {
    const std::string command =
        std::string("/usr/bin/python3 ") + REACHDB_SOURCE_DIR + "/bench/torch_train.py " +
        o.dir.string() + " " + std::to_string(o.epochs) + " " + std::to_string(params.batch_size) +
        " 0.01 " + std::to_string(params.dropout_rate) + " " + std::to_string(o.threads) + " " +
        std::to_string(seed) + (o.same_start ? " --same-start" : "");
    std::FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) die("cannot run " + command);
    std::vector<EpochFigures> figures;
    char line[256];
    while (std::fgets(line, sizeof line, pipe)) {
        int epoch = 0;
        double seconds = 0, rate = 0, loss = 0, val_loss = 0;
        if (std::sscanf(line, "epoch %d %lf %lf %lf %lf", &epoch, &seconds, &rate, &loss,
                        &val_loss) == 5) {
            figures.push_back({rate, val_loss});
            std::printf(
                "pytorch seed %llu epoch %d: %.2f s, %.0f samples/s, loss %.7f, validation %.7f\n",
                static_cast<unsigned long long>(seed), epoch, seconds, rate, loss, val_loss);
        } else {
            std::fputs(line, stdout);
        }
    }
    if (::pclose(pipe) != 0 || int(figures.size()) != o.epochs)
        die("the PyTorch run failed (is python3-torch installed? apt-get install python3-torch)");
    return figures;
}

struct Summary {
    double best_rate = 0, mean_mse = 0, sd_mse = 0;
};

// Best samples/s over every epoch of every seed; mean and sample standard
// deviation of the final validation MSE over the seeds.
Summary summarize(const std::vector<std::vector<EpochFigures>>& runs) {
    Summary s;
    for (const auto& run : runs) {
        for (const EpochFigures& e : run) s.best_rate = std::max(s.best_rate, e.samples_per_s);
        s.mean_mse += run.back().validation_mse / double(runs.size());
    }
    for (const auto& run : runs) s.sd_mse += std::pow(run.back().validation_mse - s.mean_mse, 2);
    s.sd_mse = runs.size() > 1 ? std::sqrt(s.sd_mse / double(runs.size() - 1)) : 0.0;
    return s;
}

// Paired runs (--same-start): the final validation MSE's difference
// reachdb - PyTorch per seed as mean and standard error, the seeds where
// reachdb is lower, and the largest relative difference over every epoch.
void print_paired(const std::vector<std::vector<EpochFigures>>& ours,
                  const std::vector<std::vector<EpochFigures>>& torch) {
    const std::size_t n = ours.size();
    double mean = 0, sd = 0, largest_relative = 0;
    int lower = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const double d = ours[k].back().validation_mse - torch[k].back().validation_mse;
        mean += d / double(n);
        lower += d < 0 ? 1 : 0;
        for (std::size_t e = 0; e < ours[k].size(); ++e)
            largest_relative = std::max(
                largest_relative, std::abs(ours[k][e].validation_mse - torch[k][e].validation_mse) /
                                      torch[k][e].validation_mse);
    }
    for (std::size_t k = 0; k < n; ++k)
        sd += std::pow(ours[k].back().validation_mse - torch[k].back().validation_mse - mean, 2);
    sd = n > 1 ? std::sqrt(sd / double(n - 1)) : 0.0;
    const double se = sd / std::sqrt(double(n));
    std::printf(
        "paired (same start and order): final validation MSE reachdb - pytorch %.3e +- %.3e "
        "(mean +- standard error, %zu seeds; %.1f standard errors), reachdb lower in %d of %zu\n",
        mean, se, n, se > 0 ? mean / se : 0.0, lower, n);
    std::printf("largest relative validation MSE difference over all epochs: %.3g\n",
                largest_relative);
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse(argc, argv);
    BatchOptions batch;
    batch.seed = 11;
    batch.count = std::uint64_t(o.motions);
    auto items = generate_batch(batch);
    if (!items) die(items.error().message);
    std::vector<Motion> motions;
    std::vector<long> training, validation;
    for (const BatchItem& item : *items) {
        if (!item.outcome.accepted()) continue;
        (item.validation ? validation : training).push_back(long(motions.size()));
        motions.push_back(item.outcome.motion());
    }
    auto data = make_chain_dataset(motions);
    if (!data) die(data.error().message);
    const SupervisedSet train = network_set(*data, o.network, training);
    const SupervisedSet val = network_set(*data, o.network, validation);
    std::printf(
        "data: %zu ground-truth motions (core/generate, seed 11), network %d: %ld training, "
        "%ld validation samples; %d threads, %d epochs, dropout %g%s\n",
        motions.size(), o.network, train.size(), val.size(), o.threads, o.epochs, o.dropout,
        o.same_start ? ", same start and order" : "");

    TrainParams params;  // the paper's: 800/600, SGD 0.01, batch 128, dropout 0.5, Glorot
    params.epochs = o.epochs;
    params.patience = 0;
    params.threads = o.threads;
    params.dropout_rate = o.dropout;
    // The normalisers are the training set's statistics: the same for every seed.
    auto fitted = start_training(train, params, kFirstSeed);
    if (!fitted) die(fitted.error().message);

    // The same normalised data for PyTorch (its MSE is then the same measure).
    std::filesystem::create_directories(o.dir);
    MatrixRM tx = train.inputs, ty = train.targets, vx = val.inputs, vy = val.targets;
    fitted->model.input_norm.normalize(tx);
    fitted->model.output_norm.normalize(ty);
    fitted->model.input_norm.normalize(vx);
    fitted->model.output_norm.normalize(vy);
    write_floats(o.dir / "train_x.f32", tx);
    write_floats(o.dir / "train_y.f32", ty);
    write_floats(o.dir / "val_x.f32", vx);
    write_floats(o.dir / "val_y.f32", vy);
    {
        std::ofstream shape(o.dir / "shape.txt");
        shape << tx.rows() << " " << vx.rows() << " " << tx.cols() << " " << ty.cols();
        for (int h : params.hidden_dims) shape << " " << h;
    }

    std::vector<std::vector<EpochFigures>> ours, torch;
    for (int k = 0; k < o.seeds; ++k) {
        const std::uint64_t seed = kFirstSeed + std::uint64_t(k);
        if (o.same_start) write_same_start(o.dir, train, params, seed);
        ours.push_back(train_reachdb(train, val, params, seed));
        torch.push_back(train_torch(o, params, seed));
    }
    const Summary a = summarize(ours), b = summarize(torch);
    std::printf("samples/s (best epoch): reachdb %.0f, pytorch %.0f: %.1fx\n", a.best_rate,
                b.best_rate, a.best_rate / b.best_rate);
    std::printf(
        "validation MSE (normalised) after %d epochs, %d seeds (mean, sd): reachdb %.5f +- %.5f, "
        "pytorch %.5f +- %.5f: reachdb/pytorch %.3f\n",
        o.epochs, o.seeds, a.mean_mse, a.sd_mse, b.mean_mse, b.sd_mse, a.mean_mse / b.mean_mse);
    if (o.same_start) print_paired(ours, torch);
    std::filesystem::remove_all(o.dir);
    return 0;
}
