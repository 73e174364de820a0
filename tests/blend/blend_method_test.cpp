// The blending methods on real ground truth: each reproduces an example at
// its own parameters, and its weights are what the method promises.
#include "core/blend/blend_method.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "core/blend/generator_maker.hpp"
#include "core/generate/batch.hpp"
#include "core/nn/ik_correction.hpp"

namespace reachdb {
namespace {

// Right-hand ground truth (~1.4 ms a motion): enough examples that every
// height x velocity cell of the barycentric method holds a tetrahedron.
const std::vector<Motion>& examples() {
    static const std::vector<Motion> motions = [] {
        BatchOptions o;
        o.seed = 16;
        o.count = 240;
        o.threads = 1;
        const auto batch = generate_batch(o);
        std::vector<Motion> m;
        for (const BatchItem& item : *batch)
            if (item.outcome.accepted() && item.hand == Hand::kRight)
                m.push_back(item.outcome.motion());
        return m;
    }();
    return motions;
}

// Weights are sums of doubles: equal to one up to their rounding.
constexpr double kSumTolerance = 1e-9;
// A reproduced keyframe value: the blend goes float -> double -> float, and a
// joint quaternion is renormalised in double.
constexpr double kKeyframeTolerance = 1e-6;

blend::BlendOptions small_cells() {
    blend::BlendOptions o;
    o.cell_examples = 60;  // a few cells even in a small library
    return o;
}

}  // namespace

TEST_CASE("every method reproduces an example at its own parameters", "[blend]") {
    const auto& motions = examples();
    REQUIRE(motions.size() > 100);
    const auto set = blend::ExampleSet::make(motions);
    REQUIRE(set);
    for (auto kind :
         {blend::MethodKind::kKnn, blend::MethodKind::kRbf, blend::MethodKind::kBarycentric}) {
        INFO(blend::method_name(kind));
        auto method = blend::make_method(kind, *set, small_cells());
        REQUIRE(method);
        for (std::size_t i = 0; i < motions.size(); i += 7) {
            INFO("example " << i);
            const blend::BlendWeights w = (*method)->weights(motions[i].params);
            const nn::KeyframeRequest r = blend::blend_keyframes(*set, w, motions[i].params);
            CHECK(r.duration_s == Approx(motions[i].duration_s).epsilon(1e-9));
            double worst = 0;
            for (int k = 0; k < kKeyframeCount; ++k)
                for (int c = 0; c < kPoseDims; ++c)
                    worst = std::max(
                        worst,
                        double(std::abs(r.keyframes[std::size_t(k)][std::size_t(c)] -
                                        motions[i].keyframes[std::size_t(k)][std::size_t(c)])));
            CHECK(worst <= kKeyframeTolerance);
        }
    }
}

TEST_CASE("weights sum to one, non-negative for knn and barycentric", "[blend]") {
    const auto& motions = examples();
    const auto set = blend::ExampleSet::make(motions);
    REQUIRE(set);
    // Requests between examples: each goal halfway to the next example's.
    std::vector<ReachParams> requests;
    for (std::size_t i = 0; i + 1 < motions.size(); i += 5) {
        ReachParams p = motions[i].params;
        p.goal_ws = 0.5 * (p.goal_ws + motions[i + 1].params.goal_ws);
        p.velocity_mps = 0.5 * (p.velocity_mps + motions[i + 1].params.velocity_mps);
        requests.push_back(p);
    }
    // A goal far outside every hull: barycentric falls back, and says so.
    ReachParams outside = motions[0].params;
    outside.goal_ws = Vec3(-3, 0.2, 3);
    requests.push_back(outside);
    for (auto kind :
         {blend::MethodKind::kKnn, blend::MethodKind::kRbf, blend::MethodKind::kBarycentric}) {
        INFO(blend::method_name(kind));
        auto method = blend::make_method(kind, *set, small_cells());
        REQUIRE(method);
        bool some_negative = false, some_blend = false;
        for (const ReachParams& p : requests) {
            const blend::BlendWeights w = (*method)->weights(p);
            REQUIRE(w.examples.size() == w.weights.size());
            double sum = 0;
            for (double x : w.weights) {
                sum += x;
                some_negative = some_negative || x < 0;
            }
            some_blend = some_blend || w.examples.size() > 1;
            CHECK(std::abs(sum - 1) <= kSumTolerance);
            if (kind != blend::MethodKind::kRbf)
                for (double x : w.weights) CHECK(x >= 0);
        }
        CHECK(some_blend);
        // RBF's cardinal weights extrapolate: some are negative between examples.
        if (kind == blend::MethodKind::kRbf) CHECK(some_negative);
        if (kind == blend::MethodKind::kBarycentric) {
            const blend::BlendWeights w = (*method)->weights(outside);
            CHECK(w.fallback);
            CHECK(w.note.find("outside the hull") != std::string::npos);
            CHECK_FALSE((*method)->weights(requests.front()).fallback);
        }
    }
}

TEST_CASE("a blend becomes a motion through the synthesis, raw and corrected", "[blend]") {
    const auto& motions = examples();
    const auto set = blend::ExampleSet::make(motions);
    REQUIRE(set);
    auto method = blend::make_method(blend::MethodKind::kKnn, *set);
    REQUIRE(method);
    ReachParams p = motions[3].params;
    p.goal_ws = 0.5 * (p.goal_ws + motions[4].params.goal_ws);
    nn::SynthesisParams sp;
    sp.corrector = nn::make_ik_corrector();
    const auto made = blend::blend_maker(**method, *set)(std::span(&p, 1), sp);
    REQUIRE(made);
    const nn::SynthesizedMotion& m = made->front();
    CHECK(m.post_processed);
    CHECK(m.after.hand_position_m < m.before.hand_position_m);
    CHECK(m.after.hand_position_m < 0.01);
    CHECK(m.motion.frames.size() > 10);
}

TEST_CASE("the generator as a maker reproduces its own ground truth", "[blend]") {
    const Motion& truth = examples().front();
    nn::SynthesisParams sp;
    const auto made = blend::generator_maker()(std::span(&truth.params, 1), sp);
    REQUIRE(made);
    const Motion& m = made->front().motion;
    REQUIRE(m.frames.size() == truth.frames.size());
    CHECK(m.frames.back() == truth.frames.back());
    CHECK(m.keyframes == truth.keyframes);
}

TEST_CASE("bad method names and options are refused", "[blend]") {
    CHECK(blend::parse_method("idw").error().kind == ErrorKind::kInvalidInput);
    CHECK(blend::ExampleSet::make({}).error().kind == ErrorKind::kInvalidInput);
    const auto set = blend::ExampleSet::make(examples());
    blend::BlendOptions o;
    o.knn_k = 0;
    CHECK(blend::make_method(blend::MethodKind::kKnn, *set, o).error().kind ==
          ErrorKind::kInvalidInput);
}

}  // namespace reachdb
