// Draws a few generated reaches as keyframe strips (docs/img/generator-strip.png).
// usage: generate_strip <out.png> [seed=1] [model.rdbn]
// With a model (docs/img/synthesis-strip.png), each right-hand reach is
// followed by the network chain's motion for the same parameters, after the
// post-processing (the strip draws dense frames at the keyframe times).
// Picks, from motions 0, 1, 2, ... of the seed (hands chosen per index, as
// `reachdb generate --hand both`), the first accepted right-hand low front
// reach, overhead reach, far lateral reach and reach around the body (a
// detour or an RRT path), and the first left-hand reach.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/generate/batch.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/synthesis.hpp"
#include "exporters/model_file.hpp"
#include "exporters/preview_png.hpp"

using namespace reachdb;

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: generate_strip <out.png> [seed] [model.rdbn]\n");
        return 2;
    }
    BatchOptions o;
    o.seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
    o.count = 400;
    o.sampling.hands = HandChoice::kBoth;
    auto items = generate_batch(o);
    if (!items) {
        std::fprintf(stderr, "generate_strip: %s\n", items.error().message.c_str());
        return 2;
    }
    enum { kLow, kHigh, kSide, kAround, kLeft, kKinds };
    const char* names[kKinds] = {"low", "overhead", "lateral", "around", "left"};
    std::vector<Motion> picked(kKinds);
    std::vector<bool> have(kKinds, false);
    for (const BatchItem& it : *items) {
        if (!it.outcome.accepted()) continue;
        const Motion& m = it.outcome.motion();
        const double h = m.params.height_m;
        int kind = -1;
        if (it.hand == Hand::kLeft)
            kind = it.outcome.path_kind == PathKind::kStraight ? kLeft : -1;
        else if (it.outcome.path_kind != PathKind::kStraight)
            kind = kAround;
        else if (m.params.goal_ws.y() < 0.45 * h && m.params.goal_ws.z() > 0.2 * h)
            kind = kLow;
        else if (m.params.goal_ws.y() > 1.0 * h)
            kind = kHigh;
        else if (m.params.goal_ws.x() < -0.40 * h)
            kind = kSide;
        if (kind < 0 || have[kind]) continue;
        have[kind] = true;
        picked[kind] = m;
        std::printf(
            "%-9s motion %llu: height %.2f m, goal (%.3f %.3f %.3f) m, straightness %.3f%s\n",
            names[kind], static_cast<unsigned long long>(it.index), h, m.params.goal_ws.x(),
            m.params.goal_ws.y(), m.params.goal_ws.z(), m.metrics.path_straightness,
            it.outcome.path_kind == PathKind::kDetour    ? " (detour)"
            : it.outcome.path_kind == PathKind::kPlanned ? " (RRT)"
                                                         : "");
    }
    std::vector<Motion> rows;
    for (int k = 0; k < kKinds; ++k)
        if (have[k]) rows.push_back(picked[k]);
    if (argc > 3) {
        auto chain = load_model(argv[3]);
        if (!chain) {
            std::fprintf(stderr, "generate_strip: %s\n", chain.error().message.c_str());
            return 2;
        }
        std::vector<ReachParams> requests;
        std::vector<Motion> truth;
        for (const Motion& m : rows)
            if (m.hand == Hand::kRight) requests.push_back(m.params), truth.push_back(m);
        nn::SynthesisParams sp;
        sp.corrector = nn::make_ik_corrector();
        auto out = nn::synthesize(*chain, requests, sp);
        if (!out) {
            std::fprintf(stderr, "generate_strip: %s\n", out.error().message.c_str());
            return 2;
        }
        rows.clear();
        for (std::size_t i = 0; i < truth.size(); ++i) {
            // The strip draws the post-processed dense frames at the keyframe times.
            std::printf(
                "network for row %zu: palm error %.1f mm before, %.1f mm after post-processing\n",
                i, 1000 * (*out)[i].before.hand_position_m, 1000 * (*out)[i].after.hand_position_m);
            rows.push_back(truth[i]);
            rows.push_back((*out)[i].motion);
        }
    }
    if (const Status s = write_keyframe_strip_png(argv[1], rows); !s.ok()) {
        std::fprintf(stderr, "generate_strip: %s\n", s.error().message.c_str());
        return 1;
    }
    return 0;
}
