// Writes the model fuzzer's seeds into a folder: a small trained chain as a
// model file and a checkpoint taken mid-training. Made at build time rather
// than committed, so the seeds always carry the current file version.
//   model_fuzz_seeds DIR
#include <filesystem>
#include <iostream>

#include "exporters/model_file.hpp"
#include "tests/nn/synthetic_motions.hpp"

using namespace reachdb;

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: model_fuzz_seeds DIR\n";
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    const auto data = nn::make_chain_dataset(test::synthetic_motions(20, 3));
    if (!data) return std::cerr << data.error().message << "\n", 1;
    nn::TrainParams params;
    params.hidden_dims = {3};  // small seeds keep the fuzzer's mutations meaningful
    params.epochs = 1;
    auto state = nn::start_chain_training(*data, params, "fuzz seeds");
    if (!state) return std::cerr << state.error().message << "\n", 1;
    bool saved_checkpoint = false;
    Status checkpoint;
    const Status trained = nn::train_chain(*data, *state, [&](const nn::ChainProgress& p) {
        if (p.network == 1 && !saved_checkpoint) {
            checkpoint = save_checkpoint(dir / "mid-training.ckpt", *state);
            saved_checkpoint = true;
        }
        return true;
    });
    const auto chain = nn::finish_chain(*state);
    if (!trained || !checkpoint || !chain) return std::cerr << "cannot train the seed chain\n", 1;
    if (Status s = save_model(dir / "small.model", *chain); !s)
        return std::cerr << s.error().message << "\n", 1;
    std::cout << "model_fuzz_seeds: wrote 2 seeds to " << dir.string() << "\n";
    return 0;
}
