#include "core/resample.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace reachdb {

namespace {
// count steps, step i at source frame min(i * frames_per_step, in_count - 1).
std::vector<ResampleStep> steps(std::size_t in_count, std::size_t count, double frames_per_step) {
    std::vector<ResampleStep> out(count);
    for (std::size_t i = 0; i < count; ++i) {
        const double src =
            std::min(static_cast<double>(i) * frames_per_step, static_cast<double>(in_count - 1));
        const auto k = std::min(static_cast<std::size_t>(src), in_count - 2);
        out[i] = {k, src - static_cast<double>(k)};
    }
    return out;
}

std::vector<Pose> sample_poses(std::span<const Pose> in, std::size_t count,
                               double frames_per_step) {
    const std::vector<ResampleStep> at = steps(in.size(), count, frames_per_step);
    std::vector<Pose> out(count);
    for (std::size_t i = 0; i < count; ++i) {
        const auto [k, a] = at[i];
        out[i].root_ws = (1 - a) * in[k].root_ws + a * in[k + 1].root_ws;
        for (int j = 0; j < kJointCount; ++j) {
            Quat q = in[k].local[j].slerp(a, in[k + 1].local[j]).normalized();
            if (q.w() < 0) q.coeffs() = -q.coeffs();
            out[i].local[j] = q;
        }
    }
    return out;
}

std::size_t resampled_count(std::size_t in_count, double fps_in, double fps_out) {
    const double span_s = static_cast<double>(in_count - 1) / fps_in;
    return static_cast<std::size_t>(std::llround(span_s * fps_out)) + 1;
}
}  // namespace

std::vector<ResampleStep> resample_steps(std::size_t in_count, double fps_in, double fps_out) {
    assert(in_count >= 2);
    return steps(in_count, resampled_count(in_count, fps_in, fps_out), fps_in / fps_out);
}

std::vector<Pose> resample_poses(std::span<const Pose> in, double fps_in, double fps_out) {
    if (in.size() < 2 || fps_in == fps_out) return {in.begin(), in.end()};
    return sample_poses(in, resampled_count(in.size(), fps_in, fps_out), fps_in / fps_out);
}

std::vector<Pose> resample_to_count(std::span<const Pose> in, std::size_t count) {
    assert(count >= 2);
    if (in.size() < 2) return {in.begin(), in.end()};
    return sample_poses(in, count,
                        static_cast<double>(in.size() - 1) / static_cast<double>(count - 1));
}

}  // namespace reachdb
