// Quality and cost of the synthesis post-processing (docs/network.md,
// "Post-processing: limits and self-collision"), on the held-out motions of
// a library with a trained chain:
//   1. per joint and Euler angle, the share of motions with a frame beyond
//      the range by more than 0.1 degree and the mean largest excess;
//   2. the capsule pairs (by joint) of the frames below the 5 mm margin;
//   3. synthesis time per motion without post-processing, with it, and the
//      difference (wall and CPU time in one run).
//   post_process_bench LIBRARY MODEL [--motions N] [--no-ik]
// With SHOW_OFF_GOAL=1 in the environment it lists the motions whose palm
// ends more than 5 mm off the goal, and those that do not settle (issue 13:
// last-frame palm speed above 0.03 m/s or drift above 1 mm over the last
// 0.1 s) or whose free arm neither hangs nor counter-swings.
// The library is opened for writing so an older schema migrates: pass a copy.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "bench/process_cpu.hpp"
#include "core/generate/clearance.hpp"
#include "core/generate/naturalness.hpp"
#include "core/generate/reach_body.hpp"
#include "core/joint_limits.hpp"
#include "core/nn/ik_correction.hpp"
#include "db/library.hpp"
#include "db/training_data.hpp"
#include "exporters/model_file.hpp"

using namespace reachdb;
using namespace reachdb::nn;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kLimitToleranceRad = 1.745e-3;  // 0.1 degree, as reachdb eval counts
constexpr double kMarginM = 0.005;               // the generator's clearance margin
// A settled end (issue 13): last-frame palm speed and drift over the last 0.1 s.
constexpr double kSettledMps = 0.03, kSettledM = 0.001;
// A joint whose frame-to-frame turn changes by more than this in one frame pops.
constexpr double kPopReportRad = 0.5;

void die(const std::string& m) {
    std::fprintf(stderr, "post_process_bench: %s\n", m.c_str());
    std::exit(2);
}

struct Timed {
    std::vector<SynthesizedMotion> motions;
    double wall_s = 0, cpu_s = 0;
};

Timed run(const NetworkChain& chain, const std::vector<ReachParams>& requests, bool post) {
    SynthesisParams sp;
    sp.post_process = post;
    if (post) sp.corrector = make_ik_corrector();
    Timed t;
    const auto w0 = Clock::now();
    const double c0 = bench::process_cpu_seconds();
    constexpr std::size_t kBatch = 512;  // as reachdb eval
    for (std::size_t s = 0; s < requests.size(); s += kBatch) {
        const std::size_t n = std::min(kBatch, requests.size() - s);
        auto out = synthesize(chain, std::span(requests).subspan(s, n), sp);
        if (!out) die(out.error().message);
        for (auto& m : *out) t.motions.push_back(std::move(m));
    }
    t.wall_s = std::chrono::duration<double>(Clock::now() - w0).count();
    t.cpu_s = bench::process_cpu_seconds() - c0;
    return t;
}

void report(const char* label, const std::vector<SynthesizedMotion>& motions) {
    const bool show = std::getenv("SHOW_OFF_GOAL") != nullptr;
    // [joint][angle]: motions beyond tolerance, sum of the largest excess.
    std::array<std::array<long, 3>, kJointCount> count{};
    std::array<std::array<double, 3>, kJointCount> worst_sum{};
    std::map<std::string, long> pairs, kinks;
    long colliding = 0, violating = 0;
    double step_sum = 0, kink_sum = 0, max_step = 0, max_kink = 0, worst_goal_m = 0;
    long off_goal = 0;
    for (const SynthesizedMotion& sm : motions) {
        auto body = make_reach_body(sm.motion.params.height_m);
        if (!body) die(body.error().message);
        std::array<std::array<double, 3>, kJointCount> worst{};
        double min_clear = INFINITY;
        // Pops: the largest frame-to-frame turn of a joint's world rotation
        // and its largest change between two successive steps.
        double motion_step = 0, motion_kink = 0;
        std::array<Quat, kJointCount> prev_ws{}, prev_step{};
        int kink_joint = -1;
        std::string min_pair;
        for (const PoseVector& v : sm.motion.frames) {
            auto pose = unpack_pose(v);
            if (!pose) die(pose.error().message);
            for (int j = 0; j < kJointCount; ++j) {
                const JointLimits& l = joint_limits(j);
                const EulerAngles a = angles_nearest_range(j, pose->local[j]);
                for (int i = 0; i < 3; ++i)
                    worst[j][i] = std::max({worst[j][i], l.min_rad[i] - a[i], a[i] - l.max_rad[i]});
            }
            const WorldPose w = forward_kinematics(body->skeleton, *pose);
            const std::size_t f = std::size_t(&v - sm.motion.frames.data());
            for (int j = 0; j < kJointCount; ++j) {
                if (f > 0) {
                    const Quat step = w.rotation_ws[j] * prev_ws[j].conjugate();
                    motion_step = std::max(motion_step, step.angularDistance(Quat::Identity()));
                    if (f > 1 && step.angularDistance(prev_step[j]) > motion_kink) {
                        motion_kink = step.angularDistance(prev_step[j]);
                        kink_joint = j;
                    }
                    prev_step[j] = step;
                }
                prev_ws[j] = w.rotation_ws[j];
            }
            const Clearance c = fast_min_clearance(body->capsules, capsules_ws(body->capsules, w));
            if (c.distance_m < min_clear) {
                min_clear = c.distance_m;
                min_pair = std::string(kJointNames[body->capsules.capsules[c.capsule_a].joint]) +
                           "-" +
                           std::string(kJointNames[body->capsules.capsules[c.capsule_b].joint]);
            }
        }
        bool any = false;
        for (int j = 0; j < kJointCount; ++j)
            for (int i = 0; i < 3; ++i)
                if (worst[j][i] > kLimitToleranceRad) {
                    ++count[j][i];
                    worst_sum[j][i] += worst[j][i];
                    any = true;
                }
        violating += any;
        constexpr double kOffGoalM = 0.005;  // the tests' bar for a palm on the goal
        off_goal += sm.after.hand_position_m > kOffGoalM;
        if (show && sm.after.hand_position_m > kOffGoalM)
            std::printf(
                "    off goal: %.1f mm (network %.1f mm), goal %.2f %.2f %.2f, height %.2f\n",
                1e3 * sm.after.hand_position_m, 1e3 * sm.before.hand_position_m,
                sm.motion.params.goal_ws.x(), sm.motion.params.goal_ws.y(),
                sm.motion.params.goal_ws.z(), sm.motion.params.height_m);
        if (show && motion_kink > kPopReportRad)
            std::printf("    pop: %s %.1f deg, goal %.2f %.2f %.2f, height %.2f\n",
                        kJointNames[kink_joint].data(), rad_to_deg(motion_kink),
                        sm.motion.params.goal_ws.x(), sm.motion.params.goal_ws.y(),
                        sm.motion.params.goal_ws.z(), sm.motion.params.height_m);
        if (show) {
            const auto n = measure_naturalness(body->skeleton, sm.motion);
            if (n && (n->end_palm_speed_mps > kSettledMps || n->end_drift_m > kSettledM ||
                      !n->free_arm_natural))
                std::printf(
                    "    unsettled or stiff: end speed %.3f m/s, drift %.1f mm, free arm %s, "
                    "goal %.2f %.2f %.2f, height %.2f\n",
                    n->end_palm_speed_mps, 1e3 * n->end_drift_m,
                    n->free_arm_natural ? "natural" : "not natural", sm.motion.params.goal_ws.x(),
                    sm.motion.params.goal_ws.y(), sm.motion.params.goal_ws.z(),
                    sm.motion.params.height_m);
        }
        worst_goal_m = std::max(worst_goal_m, sm.after.hand_position_m);
        step_sum += motion_step;
        kink_sum += motion_kink;
        max_step = std::max(max_step, motion_step);
        max_kink = std::max(max_kink, motion_kink);
        constexpr double kKinkReportRad = 0.1;  // ~6 degrees: a visible pop
        if (motion_kink > kKinkReportRad) ++kinks[std::string(kJointNames[kink_joint])];
        if (min_clear < kMarginM) {
            ++colliding;
            ++pairs[min_pair];
        }
    }
    const double n = double(motions.size());
    std::printf("\n%s: %zu motions, %.1f %% beyond a limit by > 0.1 deg, %.1f %% below %.0f mm\n",
                label, motions.size(), 100.0 * violating / n, 100.0 * colliding / n,
                kMarginM * 1e3);
    std::printf("  final palm more than 5 mm off the goal: %ld motions (largest %.1f mm)\n",
                off_goal, 1e3 * worst_goal_m);
    std::printf(
        "  largest frame-to-frame joint turn, deg: mean %.2f, max %.2f; its largest "
        "change between successive frames: mean %.2f, max %.2f\n",
        rad_to_deg(step_sum / n), rad_to_deg(max_step), rad_to_deg(kink_sum / n),
        rad_to_deg(max_kink));
    std::printf("  joint          angle  axis  range deg          motions %%  mean excess deg\n");
    for (int j = 0; j < kJointCount; ++j) {
        const JointLimits& l = joint_limits(j);
        for (int i = 0; i < 3; ++i) {
            if (count[j][i] == 0) continue;
            std::printf("  %-14s %d      %c     %7.1f .. %-7.1f   %6.1f     %6.2f\n",
                        std::string(kJointNames[j]).c_str(), i, "XYZ"[l.order[i]],
                        rad_to_deg(l.min_rad[i]), rad_to_deg(l.max_rad[i]), 100.0 * count[j][i] / n,
                        rad_to_deg(worst_sum[j][i] / count[j][i]));
        }
    }
    std::printf("  joint of the largest step change above 6 deg (motions):\n");
    for (const auto& [joint, c] : kinks) std::printf("    %-28s %ld\n", joint.c_str(), c);
    std::printf("  closest pair of the colliding motions (motions):\n");
    for (const auto& [pair, c] : pairs) std::printf("    %-28s %ld\n", pair.c_str(), c);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) die("usage: post_process_bench LIBRARY MODEL [--motions N] [--no-ik]");
    long limit = 0;
    bool with_ik = true;
    for (int a = 3; a < argc; ++a) {
        if (!std::strcmp(argv[a], "--motions") && a + 1 < argc)
            limit = std::atol(argv[++a]);
        else if (!std::strcmp(argv[a], "--no-ik"))
            with_ik = false;
        else
            die(std::string("unknown argument ") + argv[a]);
    }
    auto chain = load_model(argv[2]);
    if (!chain) die(chain.error().message);
    auto lib = db::Library::open(argv[1], {.access = db::Access::kReadWrite});
    if (!lib) die(lib.error().message);
    auto data = db::load_training_data(*lib);
    if (!data) die(data.error().message);
    std::vector<ReachParams> requests;
    for (std::size_t i = 0; i < data->motions.size(); ++i)
        if (data->validation[i] == 1 && (limit == 0 || long(requests.size()) < limit))
            requests.push_back(data->motions[i].params);
    std::printf("%zu held-out requests of %s, model %s\n", requests.size(), argv[1], argv[2]);

    const Timed raw = run(*chain, requests, false);
    report("network + spline, no post-processing", raw.motions);
    if (!with_ik) return 0;
    const Timed post = run(*chain, requests, true);
    report("with post-processing", post.motions);
    const double n = double(requests.size());
    std::printf(
        "\ntime per motion, us (wall / CPU):  without %.1f / %.1f   with %.1f / %.1f   "
        "added %.1f / %.1f\n",
        1e6 * raw.wall_s / n, 1e6 * raw.cpu_s / n, 1e6 * post.wall_s / n, 1e6 * post.cpu_s / n,
        1e6 * (post.wall_s - raw.wall_s) / n, 1e6 * (post.cpu_s - raw.cpu_s) / n);
    return 0;
}
