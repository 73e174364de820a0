// Six fixed reach requests drawn as keyframe strips from the side and from
// three-quarters, with the head's direction, for judging how natural the
// ground truth looks (issue 13; docs/img/natural-before-*.png). The requests
// are fixed here, not sampled, so pictures of one generator and the next
// show the same reaches.
// usage: natural_strip <out_prefix> [seed=1] [model.rdbn]
// writes <out_prefix>-side.png and <out_prefix>-34.png and prints each
// reach's naturalness figures (core/generate/naturalness.hpp). With a model,
// the rows are the chain's synthesized twins of the same requests,
// post-processed as reachdb synth makes them.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/generate/naturalness.hpp"
#include "core/generate/reach_generator.hpp"
#include "core/generate/reach_sampler.hpp"
#include "core/nn/ik_correction.hpp"
#include "core/nn/synthesis.hpp"
#include "exporters/model_file.hpp"
#include "exporters/preview_png.hpp"

using namespace reachdb;

namespace {
struct Request {
    const char* name;
    ReachParams params;
};

ReachParams request(double height_m, double velocity_mps, const Vec3& goal_ws,
                    const Quat& goal_rot) {
    ReachParams p;
    p.height_m = height_m;
    p.velocity_mps = velocity_mps;
    p.goal_ws = goal_ws;
    p.goal_rot = goal_rot.normalized();
    return p;
}

// World space of the standing body (facing +Z, its right at -X), metres.
// The hand rotations are ReachWorkspace::natural_rotation of each goal as
// the sampler of 2026-12-16 made them (fingers from the shoulder toward the
// goal, thumb up, the wrist at the middle of its range), written out so a
// changed sampler does not change the pictures' requests.
std::vector<Request> requests() {
    return {
        {"low in front",
         request(1.8, 1.0, Vec3(-0.15, 0.55, 0.45), Quat(0.652427, -0.071717, 0.188080, 0.730631))},
        {"overhead",
         request(1.7, 1.2, Vec3(-0.25, 1.85, 0.20), Quat(0.249771, -0.670480, 0.691076, 0.102396))},
        {"far forward",
         request(1.6, 1.6, Vec3(-0.15, 1.10, 0.75), Quat(0.541861, -0.370552, 0.442023, 0.611305))},
        {"near the hip", request(2.0, 0.8, Vec3(-0.32, 1.05, 0.18),
                                 Quat(0.675536, -0.231939, -0.049726, 0.698128))},
        {"across the body",
         request(1.75, 1.4, Vec3(0.10, 1.20, 0.40), Quat(0.427336, -0.121841, 0.547869, 0.708786))},
        {"far lateral, hip height", request(1.9, 1.9, Vec3(-0.75, 1.00, 0.10),
                                            Quat(0.651503, -0.615988, -0.211048, 0.389308))},
    };
}
}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: natural_strip <out_prefix> [seed] [model.rdbn]\n");
        return 2;
    }
    const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
    std::vector<Motion> rows;
    std::vector<const char*> names;
    StripOptions o;
    o.cell_width_px = 210;
    o.draw_gaze = true;
    for (Request r : requests()) {
        auto out = generate_reach(r.params, {}, seed);
        std::string title = r.name;
        if (out && !out->accepted() && out->rejected().reason == RejectReason::kUnnatural) {
            // A hand rotation the generator now refuses as one a person
            // avoids: the same goal with today's natural rotation, said in the title.
            std::fprintf(stderr, "natural_strip: %s: %s; drawn with the natural hand rotation\n",
                         r.name, out->rejected().detail.c_str());
            r.params.goal_rot =
                make_reach_workspace(r.params.height_m)->natural_rotation(r.params.goal_ws);
            out = generate_reach(r.params, {}, seed);
            title += " (natural hand rotation)";
        }
        if (!out) {
            std::fprintf(stderr, "natural_strip: %s: %s\n", r.name, out.error().message.c_str());
            return 2;
        }
        if (!out->accepted()) {  // said, and left out of the pictures
            std::fprintf(stderr, "natural_strip: %s: rejected (%s: %s), not drawn\n", r.name,
                         std::string(reject_reason_name(out->rejected().reason)).c_str(),
                         out->rejected().detail.c_str());
            continue;
        }
        rows.push_back(out->motion());
        names.push_back(r.name);
        o.row_titles.push_back(title);
    }
    if (argc > 3) {
        auto chain = load_model(argv[3]);
        if (!chain) {
            std::fprintf(stderr, "natural_strip: %s\n", chain.error().message.c_str());
            return 2;
        }
        std::vector<ReachParams> requests;
        for (const Motion& m : rows) requests.push_back(m.params);
        nn::SynthesisParams sp;
        sp.corrector = nn::make_ik_corrector();
        auto out = nn::synthesize(*chain, requests, sp);
        if (!out) {
            std::fprintf(stderr, "natural_strip: %s\n", out.error().message.c_str());
            return 2;
        }
        for (std::size_t i = 0; i < rows.size(); ++i) {
            rows[i] = (*out)[i].motion;  // drawn at the keyframe times from the dense frames
            o.row_titles[i] += " (synthesized)";
        }
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const Motion& m = rows[i];
        const char* name = names[i];
        const auto n = measure_naturalness(*make_skeleton(m.params.height_m), m);
        if (!n) {
            std::fprintf(stderr, "natural_strip: %s: %s\n", name, n.error().message.c_str());
            return 2;
        }
        std::printf(
            "%-24s %.2f s: head-goal %.0f deg, gaze %s, trunk lean %.1f deg at %.0f deg from the "
            "goal, free arm up to %.0f deg from vertical (%s), knees min %.1f end %.1f deg, end "
            "speed %.3f m/s, drift %.2f mm\n",
            name, m.duration_s, rad_to_deg(n->head_goal_angle_end_rad),
            n->gaze_leads ? "leads" : "does not lead", rad_to_deg(n->trunk_lean_rad),
            rad_to_deg(n->trunk_lean_goal_angle_rad), rad_to_deg(n->free_arm_from_vertical_max_rad),
            n->free_arm_natural ? "natural" : "not natural", rad_to_deg(n->knee_flexion_min_rad),
            rad_to_deg(n->knee_flexion_end_rad), n->end_palm_speed_mps, 1000 * n->end_drift_m);
    }
    const std::string prefix = argv[1];
    for (const auto& [suffix, yaw_deg] :
         {std::pair{"-side.png", kSideViewYawDeg}, std::pair{"-34.png", kThreeQuarterViewYawDeg}}) {
        o.view_yaw_deg = yaw_deg;
        if (const Status s = write_keyframe_strip_png(prefix + suffix, rows, o); !s.ok()) {
            std::fprintf(stderr, "natural_strip: %s\n", s.error().message.c_str());
            return 1;
        }
    }
    return 0;
}
