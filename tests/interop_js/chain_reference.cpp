// The chain's keyframes as reachdb computes them, for the ONNX runtime to
// match (onnx_chain.mjs):
//   chain_reference MODEL COUNT SEED OUT.json [REPEATS]
// COUNT requests of the generator's sampler (sample_reach(SEED, i)), each
// with the standing start pose of its height, through run_chain on one
// thread as `reachdb synth` and `sweep` run it; OUT.json holds the network
// inputs and outputs as float32 values and how far float32 rounding alone
// moves them:
//   {"requests": [[9 floats]...], "start_poses": [[91]...],
//    "keyframes": [[10 x 91]...], "ulp_spread": [10]}
// ulp_spread[k - 1]: the largest change of any value of keyframe k when
// every value of keyframe 1 moves by one ulp (up or down, seeded) and the
// chain runs on from there; 0 for keyframe 1. A runtime that rounds one
// product differently from reachdb differs from it by about this much.
// stdout: the median time of REPEATS (default 1) runs of the whole batch.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "core/generate/reach_sampler.hpp"
#include "core/nn/network_model.hpp"
#include "core/postures.hpp"
#include "exporters/model_file.hpp"

using namespace reachdb;

namespace {

nlohmann::json row(const nn::MatrixRM& m, long r, long first, long count) {
    nlohmann::json out = nlohmann::json::array();
    for (long c = first; c < first + count; ++c) out.push_back(double(m(r, c)));
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 5 && argc != 6) {
        std::cerr << "usage: chain_reference MODEL COUNT SEED OUT.json [REPEATS]\n";
        return 2;
    }
    auto chain = load_model(argv[1]);
    if (!chain) return std::cerr << chain.error().message << "\n", 1;
    const long count = std::stol(argv[2]);
    const std::uint64_t seed = std::stoull(argv[3]);
    const int repeats = argc == 6 ? std::stoi(argv[5]) : 1;

    nn::MatrixRM starts(count, kPoseDims), conditions(count, nn::kConditionDims);
    for (long i = 0; i < count; ++i) {
        const ReachParams p = sample_reach(seed, std::uint64_t(i));
        const PoseVector start = pack_pose(standing_pose(*make_skeleton(p.height_m)));
        for (int c = 0; c < kPoseDims; ++c) starts(i, c) = start[std::size_t(c)];
        conditions.row(i) = nn::condition_row(p);
    }
    const nn::ThreadScope one_thread(1);
    nn::MatrixRM keyframes;
    std::vector<double> ms;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        nn::run_chain(*chain, starts, conditions, keyframes);
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
    }
    std::sort(ms.begin(), ms.end());
    std::cout << "run_chain: " << ms[ms.size() / 2] << " ms per batch of " << count
              << " on 1 thread (median of " << repeats << ")\n";

    // The chain from keyframe 1, every value one ulp off.
    nn::MatrixRM nudged = keyframes.middleCols(kPoseDims, kPoseDims), rerun;
    std::mt19937 rng(seed);
    for (long i = 0; i < nudged.size(); ++i)
        nudged.data()[i] = std::nextafter(nudged.data()[i], (rng() & 1) ? INFINITY : -INFINITY);
    nn::run_networks(std::span(chain->networks).subspan(1), chain->params, nudged, conditions,
                     rerun);
    nlohmann::json spread = nlohmann::json::array({0.0});
    for (int k = 2; k <= kNetworkCount; ++k)
        spread.push_back(double((rerun.middleCols((k - 1) * kPoseDims, kPoseDims) -
                                 keyframes.middleCols(k * kPoseDims, kPoseDims))
                                    .cwiseAbs()
                                    .maxCoeff()));

    nlohmann::json out{{"ulp_spread", spread},
                       {"requests", nlohmann::json::array()},
                       {"start_poses", nlohmann::json::array()},
                       {"keyframes", nlohmann::json::array()}};
    for (long i = 0; i < count; ++i) {
        out["requests"].push_back(row(conditions, i, 0, nn::kConditionDims));
        out["start_poses"].push_back(row(starts, i, 0, kPoseDims));
        out["keyframes"].push_back(row(keyframes, i, kPoseDims, kNetworkCount * kPoseDims));
    }
    std::ofstream file(argv[4]);
    file << out.dump();
    return file.good() ? 0 : 1;
}
