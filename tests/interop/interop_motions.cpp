#include "tests/interop/interop_motions.hpp"

#include <random>

#include "core/demo_motion.hpp"
#include "core/postures.hpp"
#include "tests/support/random_pose.hpp"

namespace reachdb::interop {

std::vector<InteropMotion> interop_motions() {
    std::vector<InteropMotion> motions;
    {
        InteropMotion m{"rest", *make_skeleton(1.80), {}, 30, BvhUnits::kCentimetres, {0}};
        m.poses = {rest_pose(m.skeleton)};
        motions.push_back(std::move(m));
    }
    {
        InteropMotion m{"demo", *make_skeleton(1.80), {}, 30, BvhUnits::kCentimetres, {}};
        m.poses = demo_motion(m.skeleton, m.fps);
        const int last = static_cast<int>(m.poses.size()) - 1;
        // Multiples of 5 too: the frames a 24 fps export shares with 30 fps.
        m.checked_frames = {0, 1, 10, last / 4, 20, last / 2, last - 3, last};
        motions.push_back(std::move(m));
    }
    {
        InteropMotion m{"random", *make_skeleton(1.62), {}, 24, BvhUnits::kMetres, {0, 3, 5, 8, 9}};
        std::mt19937 rng(2024);
        for (int i = 0; i < 10; ++i)
            m.poses.push_back(testing::random_pose_within_limits(m.skeleton, rng));
        motions.push_back(std::move(m));
    }
    {
        InteropMotion m{"turning", *make_skeleton(1.95),   {},
                        25,        BvhUnits::kCentimetres, {0, 10, 20, 30, 40, 49}};
        constexpr int kFrames = 50;
        for (int f = 0; f < kFrames; ++f) {
            Pose p = standing_pose(m.skeleton);
            const double t = double(f) / (kFrames - 1);
            p.root_ws += Vec3(0.3 * t, 0.02 * std::sin(6 * t), -0.5 * t);
            p.local[kHips] = axis_rotation(1, 3 * kPi * t) * axis_rotation(0, 0.2 * t);
            p.local[kRightArm] = axis_rotation(1, 1.2 * t) * axis_rotation(2, 1.4 * (1 - t));
            p.local[kSpine1] = axis_rotation(2, 0.2 * t) * axis_rotation(1, 0.25 * t);
            p.local[kLeftUpLeg] = axis_rotation(0, -0.6 * t);
            m.poses.push_back(p);
        }
        motions.push_back(std::move(m));
    }
    return motions;
}

}  // namespace reachdb::interop
