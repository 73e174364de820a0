#pragma once
// A user's character as a reachdb body, and reachdb poses on that character
// (issue 18, docs/retarget.md).
//
// The proxy is reachdb's 22-joint skeleton with the character's proportions:
// the character turned into reachdb's axes (Y up, facing +Z, its left +X) and
// posed into reachdb's T-pose by swinging each limb bone onto the T-pose
// direction (the rest-pose alignment A_j of each joint, a world rotation that
// keeps the bone's own roll), whose joint offsets then are the proxy's.
// reachdb's IK, limits and networks work on the proxy as on any of its
// skeletons; its world rotations D_j are changes from the T-pose, and a frame
// goes onto the character as the same world changes from the character's own
// rest pose: bone world rotation = D_j * A_j * rest_j. Every mapped bone then
// sits exactly where its proxy joint is, and the reach point, fixed in the
// hand bone, is the proxy's palm.
#include <array>
#include <string_view>
#include <vector>

#include "core/character_rig.hpp"
#include "core/joint_mapping.hpp"
#include "core/pose.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

// The point that meets the goal: reachdb's palm centre (kPalmFractionOfHand
// along the hand, below its axis) or the hand bone's end (the mean of its
// child bones' heads: the knuckles when it has finger bones).
enum class ReachPoint { kPalm, kHandEnd };
std::string_view reach_point_name(ReachPoint point);  // "palm", "hand-end"
Result<ReachPoint> parse_reach_point(std::string_view text);

struct CharacterProxy {
    Skeleton skeleton;  // the 22 joints with the character's proportions, T-pose
    // The character in reachdb's axes and metres: the top bones' rest
    // transforms turned and moved so it stands facing +Z, hips over the origin.
    CharacterRig rig;
    JointMapping mapping;
    // A_j: world rotation from the character's rest pose to the T-pose, per joint.
    std::array<Quat, kJointCount> alignment;
    RigTransform to_reachdb;  // file axes to reachdb's: rotation, then translation
};

// The proxy of a mapped character. Its height is the one whose make_skeleton
// has its Head joint as high as the character's Head bone; fails when that is outside the heights
// reachdb's bodies have (a unit mistake, mostly), or when the rig is too
// degenerate to tell up from left.
Result<CharacterProxy> make_character_proxy(const CharacterRig& rig, const JointMapping& mapping,
                                            ReachPoint point = ReachPoint::kPalm);

// A pose of the proxy on the character: each bone's local transform (parent
// frame, metres; top bones in reachdb's world). Unmapped bones keep their rest.
std::vector<RigTransform> character_pose(const CharacterProxy& proxy, const Pose& pose);

// The mirror image of a skeleton across x = 0 (core/mirror.hpp): left and
// right joints swapped, so a left-hand reach is solved as the mirrored
// right-hand one on a character that need not be symmetric.
Skeleton mirror_skeleton(const Skeleton& skeleton);

}  // namespace reachdb
