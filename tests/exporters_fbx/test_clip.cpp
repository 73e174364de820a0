#include "tests/exporters_fbx/test_clip.hpp"

#include <random>

#include "core/postures.hpp"

namespace reachdb::test {

namespace {
constexpr double kJointAmplitudeRad = 0.6;  // per-axis swing of every joint, up to ~34 degrees
constexpr double kHipsSpinRad = 1.4 * kPi;  // total yaw over the clip: crosses +-180 degrees
}  // namespace

std::vector<Pose> make_test_clip(const Skeleton& skeleton, int frame_count, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::array<Vec3, kJointCount> amplitude, phase;
    for (int j = 0; j < kJointCount; ++j) {
        amplitude[j] = kJointAmplitudeRad * Vec3(unit(rng), unit(rng), unit(rng));
        phase[j] = kPi * Vec3(unit(rng), unit(rng), unit(rng));
    }
    const Pose start = standing_pose(skeleton);
    std::vector<Pose> frames;
    for (int f = 0; f < frame_count; ++f) {
        const double s =
            frame_count > 1 ? double(f) / (frame_count - 1) : 0.0;  // 0..1 over the clip
        Pose p = start;
        for (int j = 0; j < kJointCount; ++j) {
            Quat swing = Quat::Identity();
            for (int axis = 0; axis < 3; ++axis)
                swing = swing * axis_rotation(axis, amplitude[j][axis] *
                                                        std::sin(2 * kPi * s + phase[j][axis]));
            p.local[j] = canonical((start.local[j] * swing).normalized());
        }
        p.local[kHips] =
            canonical((axis_rotation(1, kHipsSpinRad * s) * p.local[kHips]).normalized());
        p.root_ws =
            start.root_ws + Vec3(0.4 * s, -0.05 * std::sin(kPi * s), 0.3 * std::sin(2 * kPi * s));
        frames.push_back(p);
    }
    return frames;
}

}  // namespace reachdb::test
