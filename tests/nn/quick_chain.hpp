#pragma once
// A small chain trained in seconds on synthetic motions, for the tests that
// need a trained chain (accuracy, resume, synthesis, post-processing).
#include <catch2/catch.hpp>

#include "core/nn/chain_trainer.hpp"

namespace reachdb::test {

// 64-64 hidden units, batch 32, light dropout, Adam 2e-3, no early stop, seed 5.
inline nn::TrainParams quick_params(int epochs) {
    nn::TrainParams p;
    p.hidden_dims = {64, 64};
    p.epochs = epochs;
    p.batch_size = 32;
    p.dropout_rate = 0.1f;
    p.patience = 0;
    p.optimizer.kind = nn::OptimizerKind::kAdam;
    p.optimizer.learning_rate = 2e-3;
    p.seed = 5;
    return p;
}

inline nn::NetworkChain train_quick(const nn::ChainDataset& d, const nn::TrainParams& p) {
    nn::ChainTrainingState s = *nn::start_chain_training(d, p, "synthetic");
    REQUIRE(nn::train_chain(d, s, {}).ok());
    return *nn::finish_chain(s);
}

}  // namespace reachdb::test
