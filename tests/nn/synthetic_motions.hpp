#pragma once
// Synthetic ground truth for the network tests: an end pose from random
// shoulder, elbow, spine and wrist angles (the spine lean also depends on the
// speed), the goal where it puts the palm, and keyframes from the standing
// start to it on the minimum-jerk profile. Not a planned, collision-free
// reach, but a consistent one the chain can learn.
#include <vector>

#include "core/forward_kinematics.hpp"
#include "core/motion.hpp"
#include "core/nn/random.hpp"
#include "core/nn/synthesis.hpp"
#include "core/postures.hpp"

namespace reachdb::test {

// A reach drawn from random joint angles: the goal is where that end pose
// puts the palm, so the request is reachable and consistent with its motion.
struct SyntheticReach {
    ReachParams params;
    Pose start, end;
};

inline SyntheticReach random_reach(nn::Rng& rng) {
    SyntheticReach r;
    r.params.height_m = 1.5 + 0.5 * rng.uniform();
    r.params.velocity_mps = 0.8 + 1.2 * rng.uniform();
    const Skeleton sk = *make_skeleton(r.params.height_m);
    r.start = standing_pose(sk);
    r.end = r.start;
    const double lift = rng.uniform(), swing = rng.uniform(), bend = rng.uniform();
    const double lean = rng.uniform(), twist = rng.uniform() - 0.5;
    r.end.local[kRightArm] = axis_rotation(2, -1.4 * lift) * axis_rotation(1, 1.2 * swing);
    r.end.local[kRightForeArm] = axis_rotation(1, 1.0 * bend);
    r.end.local[kSpine] =
        axis_rotation(0, 0.3 * lean) * axis_rotation(1, 0.1 * r.params.velocity_mps);
    r.end.local[kRightHand] = axis_rotation(0, twist);
    r.end.root_ws.y() -= 0.03 * lean;
    const WorldPose w = forward_kinematics(sk, r.end);
    r.params.goal_ws = palm_position_ws(sk, w);
    r.params.goal_rot = palm_rotation_ws(w);
    return r;
}

inline ReachParams random_request(nn::Rng& rng) { return random_reach(rng).params; }

// Keyframes from the start to the end pose on the minimum-jerk profile.
inline Motion synthetic_motion(const SyntheticReach& r) {
    Motion m;
    m.params = r.params;
    for (int k = 0; k < kKeyframeCount; ++k) {
        const double w = nn::min_jerk_weight(double(k) / (kKeyframeCount - 1));
        Pose pose;
        pose.root_ws = r.start.root_ws + w * (r.end.root_ws - r.start.root_ws);
        for (int j = 0; j < kJointCount; ++j)
            pose.local[j] = r.start.local[j].slerp(w, r.end.local[j]);
        m.keyframes.push_back(pack_pose(pose));
    }
    return m;
}

inline std::vector<Motion> synthetic_motions(int count, std::uint64_t seed) {
    nn::Rng rng(seed);
    std::vector<Motion> motions;
    for (int i = 0; i < count; ++i) motions.push_back(synthetic_motion(random_reach(rng)));
    return motions;
}

}  // namespace reachdb::test
