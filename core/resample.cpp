#include "core/resample.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace reachdb {

std::vector<Pose> resample_poses(std::span<const Pose> in, double fps_in, double fps_out) {
    if (in.size() < 2 || fps_in == fps_out) return {in.begin(), in.end()};
    const double span_s = static_cast<double>(in.size() - 1) / fps_in;
    const auto count = static_cast<std::size_t>(std::llround(span_s * fps_out)) + 1;
    std::vector<Pose> out(count);
    for (std::size_t i = 0; i < count; ++i) {
        const double src =
            std::min(static_cast<double>(i) / fps_out * fps_in, static_cast<double>(in.size() - 1));
        const auto k = std::min(static_cast<std::size_t>(src), in.size() - 2);
        const double a = src - static_cast<double>(k);
        out[i].root_ws = (1 - a) * in[k].root_ws + a * in[k + 1].root_ws;
        for (int j = 0; j < kJointCount; ++j) {
            Quat q = in[k].local[j].slerp(a, in[k + 1].local[j]).normalized();
            if (q.w() < 0) q.coeffs() = -q.coeffs();
            out[i].local[j] = q;
        }
    }
    return out;
}

}  // namespace reachdb
