// hand_check LIBRARY right|left|both: every motion of a generated library
// ends with the palm of its hand on the stored goal (within the acceptance
// tolerances) and the other palm elsewhere; for `both`, some of each hand.
// Exit 0 when so; else the first problems and exit 1. The library stores no
// hand column yet (schema v5 is another branch), so the hand is read off the
// frames: the palm that ends on the goal.
#include <cstdio>
#include <string>

#include "core/forward_kinematics.hpp"
#include "db/library.hpp"
#include "db/motion_store.hpp"

using namespace reachdb;

namespace {
constexpr double kPositionToleranceM = 0.001;  // generate's default acceptance
constexpr double kRotationToleranceRad = 0.5 * kPi / 180;
constexpr double kOtherPalmAwayM = 0.05;  // the idle palm hangs far from any goal

double palm_error_m(const Skeleton& s, const WorldPose& w, int hand, const Vec3& goal) {
    return (to_world(w, hand, s.end_site_ls[hand]) - goal).norm();
}
}  // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: hand_check LIBRARY right|left|both\n");
        return 2;
    }
    const std::string expected = argv[2];
    auto lib = db::Library::open(argv[1], {.access = db::Access::kReadOnly});
    if (!lib) {
        std::fprintf(stderr, "%s\n", lib.error().message.c_str());
        return 2;
    }
    auto ids = lib->cached("SELECT id FROM motions ORDER BY id");
    if (!ids) return 2;
    int counts[2] = {0, 0}, problems = 0;  // right, left
    for (;;) {
        auto row = (*ids)->step();
        if (!row || !*row) break;
        const auto id = (*ids)->column_int(0);
        auto m = db::read_motion(*lib, id);
        if (!m) {
            std::fprintf(stderr, "motion %lld: %s\n", static_cast<long long>(id),
                         m.error().message.c_str());
            return 1;
        }
        const Motion& motion = m->record.motion;
        const Skeleton s = *make_skeleton(motion.params.height_m);
        const WorldPose w = forward_kinematics(s, *unpack_pose(motion.frames.back()));
        const double right_m = palm_error_m(s, w, kRightHand, motion.params.goal_ws);
        const double left_m = palm_error_m(s, w, kLeftHand, motion.params.goal_ws);
        const bool left = left_m < right_m;
        const int hand = left ? kLeftHand : kRightHand;
        const double rot = rotation_angle_between(w.rotation_ws[hand], motion.params.goal_rot);
        ++counts[left ? 1 : 0];
        const bool ok = std::min(left_m, right_m) <= kPositionToleranceM &&
                        std::max(left_m, right_m) >= kOtherPalmAwayM &&
                        rot <= kRotationToleranceRad &&
                        (expected == "both" || expected == (left ? "left" : "right"));
        if (!ok && ++problems <= 5)
            std::fprintf(stderr,
                         "motion %lld: right palm %.4f m, left palm %.4f m from the goal, %s hand "
                         "%.3f deg\n",
                         static_cast<long long>(id), right_m, left_m, left ? "left" : "right",
                         rot * 180 / kPi);
    }
    std::printf("%d right, %d left motions\n", counts[0], counts[1]);
    if (expected == "both" && (counts[0] == 0 || counts[1] == 0)) return 1;
    return problems == 0 && counts[0] + counts[1] > 0 ? 0 : 1;
}
