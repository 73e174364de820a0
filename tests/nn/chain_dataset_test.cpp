// The normalisers the data alone fixes (data_normalizers, which `reachdb
// dataset` writes for trainers outside reachdb) against those the chain
// trainer fits, per recipe.
#include <catch2/catch.hpp>

#include "core/nn/chain_trainer.hpp"
#include "tests/nn/quick_chain.hpp"
#include "tests/nn/synthetic_motions.hpp"

using namespace reachdb;
using namespace reachdb::nn;

namespace {
bool unknown(const Normalizer& n) {
    return n.mean.array().isNaN().all() && n.stddev.array().isNaN().all();
}
bool same(const Normalizer& a, const Normalizer& b) {
    return a.mean == b.mean && a.stddev == b.stddev;  // bit for bit: the same fit
}
}  // namespace

TEST_CASE("the normalisers the data fixes are the trainer's", "[nn][chain_dataset]") {
    const ChainDataset d = *make_chain_dataset(test::synthetic_motions(120, 31));
    struct Case {
        TrainingInputs inputs;
        TrainingOutputs outputs;
        GoalInput goal;
    };
    for (const Case c :
         {Case{TrainingInputs::kGroundTruth, TrainingOutputs::kChange, GoalInput::kFromPalm},
          Case{TrainingInputs::kChained, TrainingOutputs::kPose, GoalInput::kWorld},
          Case{TrainingInputs::kChained, TrainingOutputs::kChange, GoalInput::kFromPalm}}) {
        TrainParams p = test::quick_params(1);
        p.hidden_dims = {8};
        p.inputs = c.inputs;
        p.outputs = c.outputs;
        p.goal_input = c.goal;
        const NetworkChain chain = test::train_quick(d, p);
        const DataNormalizers n = data_normalizers(d, training_split(chain.dataset, p), p);
        REQUIRE(n.inputs.size() == std::size_t(kNetworkCount));
        REQUIRE(n.targets.size() == std::size_t(kNetworkCount));
        const bool chained = c.inputs == TrainingInputs::kChained;
        for (int i = 0; i < kNetworkCount; ++i) {
            INFO("inputs " << training_inputs_name(c.inputs) << ", outputs "
                           << training_outputs_name(c.outputs) << ", network " << i);
            const NetworkModel& net = chain.networks[std::size_t(i)];
            const bool exact_input = i == 0 || !chained;
            const bool exact_target = exact_input || c.outputs == TrainingOutputs::kPose;
            if (exact_input)
                CHECK(same(n.inputs[std::size_t(i)], net.input_norm));
            else
                CHECK(unknown(n.inputs[std::size_t(i)]));
            if (exact_target)
                CHECK(same(n.targets[std::size_t(i)], net.output_norm));
            else
                CHECK(unknown(n.targets[std::size_t(i)]));
        }
    }
}
