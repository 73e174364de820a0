#include "core/nn/hand_loss.hpp"

#include <cmath>

#include "core/forward_kinematics.hpp"
#include "core/pose.hpp"
#include "core/text.hpp"

namespace reachdb::nn {

namespace {
// As the chain's renormalisation (network_chain.cpp): a shorter quaternion is the identity.
constexpr double kMinQuaternionNorm = 1e-6;

using Vec4 = Eigen::Vector4d;
Vec4 wxyz(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Eigen::Matrix3d skew(const Vec3& r) {  // skew(r) * v = r x v
    Eigen::Matrix3d m;
    m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    return m;
}

// d (q r q*) / d (w, x, y, z) at a unit q, from q r q* = r + 2w (v x r) + 2 v x (v x r).
Eigen::Matrix<double, 3, 4> rotation_jacobian(const Quat& q, const Vec3& r) {
    const double w = q.w();
    const Vec3 v = q.vec();
    Eigen::Matrix<double, 3, 4> j;
    j.col(0) = 2 * v.cross(r);
    j.rightCols<3>() =
        -2 * w * skew(r) +
        2 * (v * r.transpose() + v.dot(r) * Eigen::Matrix3d::Identity() - 2 * r * v.transpose());
    return j;
}

bool finite_weight(double w) { return std::isfinite(w) && w >= 0; }
}  // namespace

Status HandLossParams::validate() const {
    if (!finite_weight(position_weight))
        return Error{cat("hand position weight ", position_weight, ": valid is >= 0")};
    if (!finite_weight(rotation_weight))
        return Error{cat("hand rotation weight ", rotation_weight, ": valid is >= 0")};
    if (networks < 1 || networks > kNetworkCount)
        return Error{cat("hand loss networks ", networks, ": valid is 1 to ", kNetworkCount)};
    return {};
}

HandLossParams HandLossParams::for_network(int index) const {
    if (index >= kNetworkCount - networks) return *this;
    HandLossParams off = *this;
    off.position_weight = off.rotation_weight = 0;
    return off;
}

Result<HandLossFrom> parse_hand_loss_from(std::string_view text) {
    for (HandLossFrom f : {HandLossFrom::kRoot, HandLossFrom::kPelvis, HandLossFrom::kSpine})
        if (text == hand_loss_from_name(f)) return f;
    return Error{cat("hand loss from '", text, "': valid is root, pelvis or spine")};
}

std::string_view hand_loss_from_name(HandLossFrom from) {
    switch (from) {
        case HandLossFrom::kRoot:
            return "root";
        case HandLossFrom::kPelvis:
            return "pelvis";
        case HandLossFrom::kSpine:
            return "spine";
    }
    return "?";
}

Result<HandTarget> make_hand_target(double height_m, std::span<const float> target_pose) {
    REACHDB_ASSIGN_OR_RETURN(auto skeleton, make_skeleton(height_m));
    REACHDB_ASSIGN_OR_RETURN(auto pose, unpack_pose(target_pose));
    const WorldPose world = forward_kinematics(skeleton, pose);
    HandTarget t;
    for (int k = 0; k + 1 < kHandChainLength; ++k)
        t.offsets_ls[std::size_t(k)] = skeleton.offset_ls[kHandChain[std::size_t(k + 1)]];
    t.palm_ls = skeleton.end_site_ls[kRightHand];
    t.palm_ws = palm_position_ws(skeleton, world);
    t.hand_rot = palm_rotation_ws(world);
    return t;
}

Vec3 pose_palm_ws(std::span<const float> pose, double height_m) {
    const Skeleton skeleton = *make_skeleton(height_m);  // heights of validated motions
    Vec3 origin_ws(pose[0], pose[1], pose[2]);
    Quat world = Quat::Identity();
    for (int k = 0; k < kHandChainLength; ++k) {
        const int joint = kHandChain[std::size_t(k)];
        if (k > 0) origin_ws += world * skeleton.offset_ls[joint];
        const float* c = &pose[std::size_t(joint_quat_index(joint))];
        const Quat raw(c[0], c[1], c[2], c[3]);
        const double norm = raw.norm();
        world = world * (norm >= kMinQuaternionNorm ? Quat(raw.coeffs() / norm) : Quat::Identity());
    }
    return origin_ws + world * skeleton.end_site_ls[kRightHand];
}

void goal_from_palm(Eigen::Ref<MatrixRM> inputs) {
    for (long r = 0; r < inputs.rows(); ++r) {
        auto row = inputs.row(r);
        const Vec3 palm =
            pose_palm_ws(std::span<const float>(row.data(), kPoseDims), row[kInputHeightIndex]);
        for (int a = 0; a < 3; ++a) row[kInputGoalPosIndex + a] -= float(palm[a]);
    }
}

HandError hand_error(std::span<const float> pose, const HandTarget& target,
                     const HandLossParams& params, std::span<float> grad) {
    constexpr int n = kHandChainLength;
    std::array<Quat, n> local, world;  // unit
    std::array<double, n> norm{};
    std::array<Vec3, n> origin_ws;
    for (int k = 0; k < n; ++k) {
        const float* c = &pose[std::size_t(joint_quat_index(kHandChain[std::size_t(k)]))];
        const Quat raw(c[0], c[1], c[2], c[3]);
        norm[k] = raw.norm();
        local[k] = norm[k] >= kMinQuaternionNorm ? Quat(raw.coeffs() / norm[k]) : Quat::Identity();
        world[k] = k == 0 ? local[k] : world[k - 1] * local[k];
        origin_ws[k] = k == 0 ? Vec3(pose[0], pose[1], pose[2])
                              : Vec3(origin_ws[k - 1] + world[k - 1] * target.offsets_ls[k - 1]);
    }
    HandError e;
    e.palm_ws = origin_ws[n - 1] + world[n - 1] * target.palm_ls;
    const Vec3 d_palm = e.palm_ws - target.palm_ws;
    const Vec4 hand = wxyz(world[n - 1]), goal = wxyz(target.hand_rot);
    const Vec4 d_rot = hand - (hand.dot(goal) < 0 ? -goal : goal);
    // (2 |d_rot|)^2 is the squared angle for small errors.
    const double cp = params.position_weight / (kHandLossLengthM * kHandLossLengthM);
    const double cr = params.rotation_weight * 4 / (kHandLossAngleRad * kHandLossAngleRad);
    e.position_m = d_palm.norm();
    e.rotation_rad = 2 * d_rot.norm();
    e.loss = cp * d_palm.squaredNorm() + cr * d_rot.squaredNorm();
    if (grad.empty()) return e;

    const Vec3 g_palm = 2 * cp * d_palm;
    const Vec4 g_hand = 2 * cr * d_rot;
    if (params.from == HandLossFrom::kRoot)
        for (int a = 0; a < 3; ++a) grad[std::size_t(kPoseRootIndex + a)] += float(g_palm[a]);
    const int first_moved = params.from == HandLossFrom::kSpine ? 1 : 0;  // index in kHandChain
    // after[k] = local[k + 1] * ... * local[n - 1]: the hand's rotation in joint k's frame.
    std::array<Quat, n> after;
    after[n - 1] = Quat::Identity();
    for (int k = n - 2; k >= 0; --k) after[k] = local[k + 1] * after[k + 1];
    for (int k = first_moved; k < n; ++k) {
        if (norm[k] < kMinQuaternionNorm) continue;  // the identity taken: no gradient
        const Quat before = k == 0 ? Quat::Identity() : world[k - 1];
        // palm - origin_k = before * (local_k r local_k*), r in joint k's frame.
        const Vec3 r = world[k].conjugate() * (e.palm_ws - origin_ws[k]);
        Vec4 g = rotation_jacobian(local[k], r).transpose() *
                 (before.toRotationMatrix().transpose() * g_palm);
        // The hand's world rotation before * local_k * after_k is linear in local_k.
        for (int i = 0; i < 4; ++i) {
            Vec4 basis = Vec4::Zero();
            basis[i] = 1;
            g[i] +=
                g_hand.dot(wxyz(before * Quat(basis[0], basis[1], basis[2], basis[3]) * after[k]));
        }
        // Through the normalisation q / |q|: the tangent part over |q|.
        const Vec4 q = wxyz(local[k]);
        const Vec4 g_raw = (g - q * q.dot(g)) / norm[k];
        const std::size_t at = std::size_t(joint_quat_index(kHandChain[std::size_t(k)]));
        for (int i = 0; i < 4; ++i) grad[at + std::size_t(i)] += float(g_raw[i]);
    }
    return e;
}

}  // namespace reachdb::nn
