#include "core/nn/keyframe_spline.hpp"

#include <algorithm>
#include <cmath>

#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// An interpolated quaternion shorter than this has no direction (the
// hemisphere alignment keeps them near unit length; this is a guard).
constexpr double kMinQuaternionNorm = 1e-9;
constexpr int kSplineDegree = 3;

// What Eigen::SplineFitting::Interpolate computes from the parameters alone:
// the keyframes sit at the same u = k / 10 in every motion, so the knots and
// the QR factorisation of the basis matrix are the same for all of them and
// are made once. Built as Interpolate builds them, so solving with them gives
// Interpolate's control points bit for bit (a third of the fit's time was the
// factorisation and its allocations).
struct InterpolationSystem {
    PoseSpline::KnotVectorType knots;
    Eigen::HouseholderQR<Eigen::MatrixXd> qr;
};

const InterpolationSystem& interpolation_system() {
    static const InterpolationSystem system = [] {
        PoseSpline::KnotVectorType u(kKeyframeCount);  // Interpolate's parameter type
        for (int k = 0; k < kKeyframeCount; ++k) u[k] = double(k) / (kKeyframeCount - 1);
        InterpolationSystem s;
        Eigen::KnotAveraging(u, kSplineDegree, s.knots);
        Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kKeyframeCount, kKeyframeCount);
        for (int i = 1; i + 1 < kKeyframeCount; ++i) {
            const Eigen::DenseIndex span = PoseSpline::Span(u[i], kSplineDegree, s.knots);
            a.row(i).segment(span - kSplineDegree, kSplineDegree + 1) =
                PoseSpline::BasisFunctions(u[i], kSplineDegree, s.knots);
        }
        a(0, 0) = 1.0;
        a(kKeyframeCount - 1, kKeyframeCount - 1) = 1.0;
        s.qr.compute(a);
        return s;
    }();
    return system;
}
}  // namespace

Result<KeyframeSpline> fit_keyframe_spline(std::span<const PoseVector> keyframes) {
    if (int(keyframes.size()) != kKeyframeCount)
        return Error{cat("spline needs ", kKeyframeCount, " keyframes, got ", keyframes.size())};
    Eigen::Matrix<double, kPoseDims, kKeyframeCount> points;
    for (int k = 0; k < kKeyframeCount; ++k)
        for (int c = 0; c < kPoseDims; ++c) {
            const float v = keyframes[std::size_t(k)][std::size_t(c)];
            if (!std::isfinite(v))
                return Error{cat("keyframe ", k, " entry ", c, " is not finite")};
            points(c, k) = v;
        }
    for (int j = 0; j < kJointCount; ++j) {
        const int q = joint_quat_index(j);
        for (int k = 1; k < kKeyframeCount; ++k)
            if (points.col(k).segment<4>(q).dot(points.col(k - 1).segment<4>(q)) < 0)
                points.col(k).segment<4>(q) *= -1.0;
    }
    const InterpolationSystem& system = interpolation_system();
    const PoseSpline::ControlPointVectorType control =
        system.qr.solve(Eigen::MatrixXd(points.transpose())).transpose();
    return KeyframeSpline{PoseSpline(system.knots, control)};
}

PoseVector evaluate_pose(const KeyframeSpline& s, double u) {
    const PoseSpline::PointType p = s.spline(std::clamp(u, 0.0, 1.0));
    PoseVector v;
    for (int c = 0; c < 3; ++c) v[std::size_t(c)] = float(p[c]);
    for (int j = 0; j < kJointCount; ++j) {
        const int q = joint_quat_index(j);
        Eigen::Vector4d quat = p.segment<4>(q);
        const double norm = quat.norm();
        if (norm < kMinQuaternionNorm)
            quat = Eigen::Vector4d(1, 0, 0, 0);
        else
            quat /= (quat[0] < 0 ? -norm : norm);
        for (int c = 0; c < 4; ++c) v[std::size_t(q + c)] = float(quat[c]);
    }
    return v;
}

std::vector<PoseVector> sample_frames(const KeyframeSpline& s, int frame_count) {
    std::vector<PoseVector> frames;
    const int n = std::max(2, frame_count);
    frames.reserve(std::size_t(n));
    for (int f = 0; f < n; ++f) frames.push_back(evaluate_pose(s, double(f) / (n - 1)));
    return frames;
}

}  // namespace reachdb::nn
