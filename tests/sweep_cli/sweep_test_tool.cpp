// The sweep tests' helper:
//   sweep_test_tool train LIBRARY OUT.rdbn: a tiny network chain (100-16-16-91,
//     a few epochs of Adam) trained with the library API on the ground-truth
//     motions of LIBRARY; the tests need a real model file, not a good one
//     (reachdb train is another branch's).
//   sweep_test_tool bvh FILE: "FRAMES FRAME_TIME_S" as the BVH reader reads it.
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/nn/chain_trainer.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"
#include "db/query.hpp"
#include "exporters/bvh.hpp"
#include "exporters/model_file.hpp"

using namespace reachdb;

namespace {

int bvh_frames(const char* path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    auto clip = parse_bvh(text.str());
    if (!clip) return std::cerr << path << ": " << clip.error().message << "\n", 1;
    std::cout.precision(12);
    std::cout << clip->frames.size() << " " << clip->frame_time_s << "\n";
    return 0;
}

int train(int argc, char** argv) {
    if (argc != 4) {
        std::cerr << "usage: sweep_test_tool train LIBRARY OUT.rdbn | bvh FILE\n";
        return 2;
    }
    argv += 1;
    auto lib = db::Library::open(argv[1], {.access = db::Access::kReadOnly});
    if (!lib) return std::cerr << lib.error().message << "\n", 1;
    db::Query q;
    q.source = MotionSource::kGroundTruth;
    auto rows = db::run_query(*lib, q);
    if (!rows) return std::cerr << rows.error().message << "\n", 1;
    std::vector<Motion> motions;
    for (const db::MotionSummary& m : *rows) {
        auto stored = db::read_motion(*lib, m.id);
        if (!stored) return std::cerr << stored.error().message << "\n", 1;
        motions.push_back(std::move(stored->record.motion));
    }
    auto data = nn::make_chain_dataset(motions);
    if (!data) return std::cerr << data.error().message << "\n", 1;
    nn::TrainParams p;
    p.hidden_dims = {16, 16};
    p.epochs = 3;
    p.batch_size = 16;
    p.dropout_rate = 0.0f;
    p.patience = 0;
    p.optimizer.kind = nn::OptimizerKind::kAdam;
    p.optimizer.learning_rate = 2e-3;
    p.seed = 3;
    p.threads = 1;
    auto state = nn::start_chain_training(*data, p, argv[1]);
    if (!state) return std::cerr << state.error().message << "\n", 1;
    if (auto s = nn::train_chain(*data, *state, {}); !s)
        return std::cerr << s.error().message << "\n", 1;
    auto chain = nn::finish_chain(*state);
    if (!chain) return std::cerr << chain.error().message << "\n", 1;
    if (auto s = save_model(argv[2], *chain); !s) return std::cerr << s.error().message << "\n", 1;
    std::cout << "trained on " << motions.size() << " motions: " << argv[2] << "\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "bvh" && argc == 3) return bvh_frames(argv[2]);
    return train(argc, argv);
}
