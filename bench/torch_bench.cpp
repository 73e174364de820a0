// reachdb's trainer against PyTorch from Debian (python3-torch 1.13, run by
// Debian's /usr/bin/python3) in one run: the same network (the paper's
// 100-800-600-91, ELU, dropout 0.5, Glorot-uniform), the same optimizer (SGD,
// learning rate 0.01, batch 128), the same thread count and the same
// normalised data: one network's training set from ground-truth motions of
// core/generate, split by the generator's held-out flag. Prints samples/s and
// the validation MSE after every epoch for both, and the ratios. Figures in
// docs/network.md.
//   nn_torch_bench [--motions N] [--network K] [--epochs E] [--threads T] [--dir D]
#include <algorithm>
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

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        const char* v = argv[i + 1];
        if (a == "--motions")
            o.motions = std::atol(v);
        else if (a == "--network")
            o.network = std::atoi(v);
        else if (a == "--epochs")
            o.epochs = std::atoi(v);
        else if (a == "--threads")
            o.threads = std::atoi(v);
        else if (a == "--dir")
            o.dir = v;
        else
            die("unknown option " + a + ": valid are --motions --network --epochs --threads --dir");
    }
    if (o.motions < 100 || o.network < 0 || o.network >= kNetworkCount || o.epochs < 1 ||
        o.threads < 1)
        die("--motions >= 100, --network 0..9, --epochs >= 1, --threads >= 1");
    return o;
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
        "%ld validation samples; %d threads, %d epochs\n",
        motions.size(), o.network, train.size(), val.size(), o.threads, o.epochs);

    TrainParams params;  // the paper's: 800/600, SGD 0.01, batch 128, dropout 0.5, Glorot
    params.epochs = o.epochs;
    params.patience = 0;
    params.threads = o.threads;
    auto state = start_training(train, params, 7);
    if (!state) die(state.error().message);
    const Normalizer input_norm = state->model.input_norm, output_norm = state->model.output_norm;
    std::vector<EpochFigures> ours;
    {
        NetworkTrainer trainer(train, val, params, 7, *state);
        while (!state->finished) {
            const EpochReport r = trainer.run_epoch();
            ours.push_back({r.samples_per_s, r.record.validation_loss});
            std::printf("reachdb epoch %d: %.2f s, %.0f samples/s, loss %.5f, validation %.5f\n",
                        r.epoch, r.seconds, r.samples_per_s, r.record.train_loss,
                        r.record.validation_loss);
        }
    }

    // The same normalised data for PyTorch (its MSE is then the same measure).
    std::filesystem::create_directories(o.dir);
    MatrixRM tx = train.inputs, ty = train.targets, vx = val.inputs, vy = val.targets;
    input_norm.normalize(tx);
    output_norm.normalize(ty);
    input_norm.normalize(vx);
    output_norm.normalize(vy);
    write_floats(o.dir / "train_x.f32", tx);
    write_floats(o.dir / "train_y.f32", ty);
    write_floats(o.dir / "val_x.f32", vx);
    write_floats(o.dir / "val_y.f32", vy);
    {
        std::ofstream shape(o.dir / "shape.txt");
        shape << tx.rows() << " " << vx.rows() << " " << tx.cols() << " " << ty.cols();
        for (int h : params.hidden_dims) shape << " " << h;
    }
    const std::string command =
        std::string("/usr/bin/python3 ") + REACHDB_SOURCE_DIR + "/bench/torch_train.py " +
        o.dir.string() + " " + std::to_string(o.epochs) + " " + std::to_string(params.batch_size) +
        " 0.01 " + std::to_string(params.dropout_rate) + " " + std::to_string(o.threads) + " 7";
    std::FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) die("cannot run " + command);
    std::vector<EpochFigures> torch;
    char line[256];
    while (std::fgets(line, sizeof line, pipe)) {
        int epoch = 0;
        double seconds = 0, rate = 0, loss = 0, val_loss = 0;
        if (std::sscanf(line, "epoch %d %lf %lf %lf %lf", &epoch, &seconds, &rate, &loss,
                        &val_loss) == 5) {
            torch.push_back({rate, val_loss});
            std::printf("pytorch epoch %d: %.2f s, %.0f samples/s, loss %.5f, validation %.5f\n",
                        epoch, seconds, rate, loss, val_loss);
        } else {
            std::fputs(line, stdout);
        }
    }
    if (::pclose(pipe) != 0 || int(torch.size()) != o.epochs)
        die("the PyTorch run failed (is python3-torch installed? apt-get install python3-torch)");

    auto best_rate = [](const std::vector<EpochFigures>& v) {
        double best = 0;
        for (const EpochFigures& e : v) best = std::max(best, e.samples_per_s);
        return best;
    };
    const double ours_rate = best_rate(ours), torch_rate = best_rate(torch);
    std::printf("samples/s (best epoch): reachdb %.0f, pytorch %.0f: %.1fx\n", ours_rate,
                torch_rate, ours_rate / torch_rate);
    std::printf("validation MSE (normalised) after %d epochs: reachdb %.5f, pytorch %.5f\n",
                o.epochs, ours.back().validation_mse, torch.back().validation_mse);
    std::filesystem::remove_all(o.dir);
    return 0;
}
