#include "core/retarget.hpp"

#include <cmath>

#include "core/forward_kinematics.hpp"
#include "core/mirror.hpp"
#include "core/text.hpp"

namespace reachdb {

namespace {
// The limb joints swung onto the T-pose, and the joint each one aims at
// (kRightHand / kLeftHand: at the hand's end). The torso keeps the
// character's own shape: its bones already stand as reachdb's do in an A-
// or T-pose, and a branch joint (Hips, Spine2) has no single direction.
struct Swing {
    int joint, aims_at;
};
constexpr std::array<Swing, 12> kSwings = {{
    {kLeftShoulder, kLeftArm},
    {kLeftArm, kLeftForeArm},
    {kLeftForeArm, kLeftHand},
    {kLeftHand, -1},
    {kRightShoulder, kRightArm},
    {kRightArm, kRightForeArm},
    {kRightForeArm, kRightHand},
    {kRightHand, -1},
    {kLeftUpLeg, kLeftLeg},
    {kLeftLeg, kLeftFoot},
    {kRightUpLeg, kRightLeg},
    {kRightLeg, kRightFoot},
}};

// Shorter than this a segment has no direction (a bone on top of another).
constexpr double kMinSegmentM = 1e-4;

int mapped_ancestor(const JointMapping& m, int joint) {
    for (int a = kJointParents[joint]; a >= 0; a = kJointParents[a])
        if (m.bone[a] >= 0) return a;
    return -1;
}

double rest_head_y_m(const Skeleton& s) {
    double y = 0;
    for (int j = kHead; j >= 0; j = kJointParents[j]) y += s.offset_ls[j].y();
    return y;
}

// The file axis nearest a direction, as a unit vector (files are axis-aligned).
Vec3 nearest_axis(const Vec3& v) {
    int axis = 0;
    v.cwiseAbs().maxCoeff(&axis);
    return Vec3::Unit(axis) * (v[axis] < 0 ? -1.0 : 1.0);
}

// The hand bone's end: the mean of its child bones' heads, world space.
bool hand_end_ws(const CharacterRig& rig, const std::vector<RigTransform>& world, int hand,
                 Vec3& end_ws) {
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (int b = 0; b < rig.bone_count(); ++b)
        if (rig.parents[std::size_t(b)] == hand) sum += world[std::size_t(b)].translation_m, ++n;
    if (n == 0) return false;
    end_ws = sum / n;
    return (end_ws - world[std::size_t(hand)].translation_m).norm() > kMinSegmentM;
}
}  // namespace

std::string_view reach_point_name(ReachPoint point) {
    return point == ReachPoint::kHandEnd ? "hand-end" : "palm";
}

Result<ReachPoint> parse_reach_point(std::string_view text) {
    for (ReachPoint p : {ReachPoint::kPalm, ReachPoint::kHandEnd})
        if (reach_point_name(p) == text) return p;
    return Error{cat("reach point ", quote(text), " is unknown: valid are palm, hand-end")};
}

Result<CharacterProxy> make_character_proxy(const CharacterRig& rig, const JointMapping& mapping,
                                            ReachPoint point) {
    REACHDB_TRY(rig.validate());
    CharacterProxy out;
    out.mapping = mapping;
    const auto& bone = mapping.bone;
    {
        // Up from the hips to the head, left from the right thigh to the left.
        const std::vector<RigTransform> file = rest_world(rig);
        const auto at = [&](int j) { return file[std::size_t(bone[j])].translation_m; };
        const Vec3 up = nearest_axis(at(kHead) - at(kHips));
        const Vec3 left =
            nearest_axis(at(kLeftUpLeg) - at(kRightUpLeg) + at(kLeftArm) - at(kRightArm));
        if (std::abs(up.dot(left)) > 0.5)
            return Error{
                "the character's left-right axis is its up axis: its hips, legs or arms "
                "are not where a standing humanoid has them"};
        Mat3 c;
        c.row(0) = left;
        c.row(1) = up;
        c.row(2) = left.cross(up);  // forward
        out.to_reachdb.rotation = Quat(c);
        Vec3 hips = c * at(kHips);
        out.to_reachdb.translation_m = Vec3(-hips.x(), 0, -hips.z());
    }
    out.rig = rig;
    for (int b = 0; b < rig.bone_count(); ++b) {
        if (rig.parents[std::size_t(b)] >= 0) continue;
        const RigTransform& t = out.to_reachdb;
        out.rig.rest_translation_m[std::size_t(b)] =
            t.rotation * rig.rest_translation_m[std::size_t(b)] + t.translation_m;
        out.rig.rest_rotation[std::size_t(b)] =
            (t.rotation * rig.rest_rotation[std::size_t(b)]).normalized();
    }
    const std::vector<RigTransform> world = rest_world(out.rig);
    std::array<Vec3, kJointCount> p, q;  // rest and T-posed joint positions, reachdb axes
    for (int j = 0; j < kJointCount; ++j)
        p[j] = bone[j] >= 0 ? world[std::size_t(bone[j])].translation_m : Vec3::Zero();

    // The Head joint's height as a fraction of body height, as make_skeleton has it.
    const Skeleton unit = *make_skeleton(kMinHeightM);
    const double head_fraction = rest_head_y_m(unit) / unit.height_m;
    const double height_m = p[kHead].y() / head_fraction;
    auto base = make_skeleton(height_m);
    if (!base)
        return Error{cat("the character is ", height_m, " m tall (its head bone ", p[kHead].y(),
                         " m above the floor): reachdb's bodies are ", kMinHeightM, " to ",
                         kMaxHeightM, " m; is the file's unit right?")};
    Skeleton& s = out.skeleton;
    s = *base;

    // T-pose: parents first, each joint carried by its mapped ancestor's
    // turn, then swung onto the T-pose direction of its segment.
    std::array<Quat, kJointCount>& a = out.alignment;
    a.fill(Quat::Identity());
    std::array<Vec3, 2> hand_end{Vec3::Zero(), Vec3::Zero()};
    std::array<bool, 2> has_hand_end{false, false};
    for (int side = 0; side < 2; ++side) {
        const int hand = side ? kRightHand : kLeftHand;
        has_hand_end[side] = hand_end_ws(out.rig, world, bone[hand], hand_end[side]);
    }
    for (int j = 0; j < kJointCount; ++j) {
        if (bone[j] < 0) continue;
        const int up = mapped_ancestor(mapping, j);
        q[j] = up < 0 ? p[j] : Vec3(q[up] + a[up] * (p[j] - p[up]));
        a[j] = up < 0 ? Quat::Identity() : a[up];
        for (const Swing& sw : kSwings) {
            if (sw.joint != j) continue;
            const bool hand = sw.aims_at < 0;
            const int side = j >= kRightShoulder && j <= kRightHand;
            if (hand && !has_hand_end[side]) continue;
            const Vec3 to = hand ? hand_end[side] : p[sw.aims_at];
            const Vec3 now = a[j] * (to - p[j]);
            const Vec3 want = hand ? Vec3(side ? -1.0 : 1.0, 0, 0) : base->offset_ls[sw.aims_at];
            if (now.norm() < kMinSegmentM) continue;
            a[j] = (Quat::FromTwoVectors(now, want) * a[j]).normalized();
        }
    }
    // A joint without a bone sits on its one child (the limb or the spine
    // bends where the character's bones do), a toe without one on its foot.
    for (int j = 0; j < kJointCount; ++j) {
        if (bone[j] >= 0) continue;
        const int up = mapped_ancestor(mapping, j);
        a[j] = a[up];
        q[j] = q[kJointParents[j]];
        for (int c = j + 1; c < kJointCount; ++c)
            if (kJointParents[c] == j) q[j] = q[c];
    }
    s.offset_ls[kHips] = q[kHips];
    for (int j = 1; j < kJointCount; ++j) s.offset_ls[j] = q[j] - q[kJointParents[j]];
    for (int side = 0; side < 2; ++side) {
        if (point != ReachPoint::kHandEnd) break;
        const int hand = side ? kRightHand : kLeftHand;
        if (!has_hand_end[side])
            return Error{cat("hand bone ", quote(rig.names[std::size_t(bone[hand])]),
                             " has no child bones, so its end is unknown: use --reach-point palm")};
        s.end_site_ls[hand] = a[hand] * (hand_end[side] - p[hand]);
    }
    // Heels and toe tips on the floor under the character's own ankles.
    const double ankle_m = 0.5 * (q[kLeftFoot].y() + q[kRightFoot].y());
    s.heel_ls.y() = s.toe_tip_ls.y() = -ankle_m;
    return out;
}

std::vector<RigTransform> character_pose(const CharacterProxy& proxy, const Pose& pose) {
    const CharacterRig& rig = proxy.rig;
    const WorldPose w = forward_kinematics(proxy.skeleton, pose);
    const std::vector<RigTransform> rest = rest_world(rig);
    std::vector<int> joint_of(rig.names.size(), -1);
    for (int j = 0; j < kJointCount; ++j)
        if (proxy.mapping.bone[j] >= 0) joint_of[std::size_t(proxy.mapping.bone[j])] = j;
    // Unmapped bones and every translation but the hips' stay exactly at
    // rest (writers animate only what moves off it).
    std::vector<RigTransform> world(rig.names.size()), local(rig.names.size());
    for (std::size_t b = 0; b < world.size(); ++b) {
        const int parent = rig.parents[b], j = joint_of[b];
        const RigTransform up = parent < 0 ? RigTransform{} : world[std::size_t(parent)];
        const Quat inv = up.rotation.conjugate();
        local[b] = {rig.rest_translation_m[b], rig.rest_rotation[b]};
        if (j == kHips) local[b].translation_m = inv * (w.position_ws[kHips] - up.translation_m);
        if (j >= 0)
            local[b].rotation =
                (inv * w.rotation_ws[j] * proxy.alignment[j] * rest[b].rotation).normalized();
        world[b] = {up.translation_m + up.rotation * local[b].translation_m,
                    (up.rotation * local[b].rotation).normalized()};
    }
    return local;
}

Skeleton mirror_skeleton(const Skeleton& s) {
    Skeleton m = s;
    for (int j = 0; j < kJointCount; ++j) {
        m.offset_ls[j] = mirror_point(s.offset_ls[kMirrorJoint[j]]);
        m.end_site_ls[j] = mirror_point(s.end_site_ls[kMirrorJoint[j]]);
    }
    m.heel_ls = mirror_point(s.heel_ls);
    m.toe_tip_ls = mirror_point(s.toe_tip_ls);
    m.mid_eye_ls = mirror_point(s.mid_eye_ls);
    return m;
}

}  // namespace reachdb
