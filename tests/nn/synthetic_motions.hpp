#pragma once
// Synthetic ground truth for the network tests: a known smooth map from
// reach parameters to an end pose, and keyframes that move from the standing
// start to it along the minimum-jerk profile. Not a plausible reach, just a
// function the chain can learn that depends on every parameter.
#include <vector>

#include "core/motion.hpp"
#include "core/nn/random.hpp"
#include "core/nn/synthesis.hpp"
#include "core/postures.hpp"

namespace reachdb::test {

inline ReachParams random_request(nn::Rng& rng) {
    ReachParams p;
    p.height_m = 1.5 + 0.5 * rng.uniform();
    p.speed_mps = 0.8 + 1.2 * rng.uniform();
    const double s = p.height_m / 1.75;
    p.goal_ws = Vec3((-0.6 + 0.5 * rng.uniform()) * s, (0.8 + 0.7 * rng.uniform()) * s,
                     (0.2 + 0.4 * rng.uniform()) * s);
    p.goal_rot = axis_rotation(1, (rng.uniform() - 0.5) * kPi);
    return p;
}

inline Motion synthetic_motion(const ReachParams& p) {
    const Skeleton sk = *make_skeleton(p.height_m);
    const Pose start = standing_pose(sk);
    Pose end = start;
    const Vec3 g = p.goal_ws / (p.height_m / 1.75);
    end.local[kRightArm] = axis_rotation(2, -1.2 * (g.y() - 0.8)) * axis_rotation(1, 1.5 * g.z());
    end.local[kRightForeArm] = axis_rotation(1, 0.8 * (0.6 + g.x()));
    end.local[kSpine] = axis_rotation(0, 0.4 * g.z()) * axis_rotation(2, 0.3 * g.x());
    end.local[kRightHand] = p.goal_rot * axis_rotation(0, 0.1 * p.speed_mps);
    end.root_ws.y() -= 0.05 * g.z();
    Motion m;
    m.params = p;
    for (int k = 0; k < kKeyframeCount; ++k) {
        const double w = nn::min_jerk_weight(double(k) / (kKeyframeCount - 1));
        Pose pose;
        pose.root_ws = start.root_ws + w * (end.root_ws - start.root_ws);
        for (int j = 0; j < kJointCount; ++j) pose.local[j] = start.local[j].slerp(w, end.local[j]);
        m.keyframes.push_back(pack_pose(pose));
    }
    return m;
}

inline std::vector<Motion> synthetic_motions(int count, std::uint64_t seed) {
    nn::Rng rng(seed);
    std::vector<Motion> motions;
    for (int i = 0; i < count; ++i) motions.push_back(synthetic_motion(random_request(rng)));
    return motions;
}

}  // namespace reachdb::test
