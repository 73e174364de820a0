#pragma once
// BVH (Biovision Hierarchy) motion files, read and written (docs/bvh.md).
// The reader takes any valid BVH: arbitrary hierarchies and names, any
// channel order, 0 to 6 channels on any joint, several roots, CRLF, tabs,
// scientific notation. The writer writes the reachdb humanoid with the
// root's 6 channels and 3 rotations elsewhere.
//
// Joint transform convention (the one Blender's and Assimp's importers use,
// and Blender's exporter writes): a joint's local translation is its OFFSET,
// unless it has position channels, which then give the translation and the
// OFFSET only describes the rest pose. So the root's position channels hold
// the absolute Hips position. three.js's BVHLoader adds OFFSET and channels
// instead; the writer's root OFFSET 0 0 0 (the default) makes both readings
// agree. Rotation channels compose in file order:
// "Zrotation Xrotation Yrotation" is R = Rz * Rx * Ry (intrinsic).
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/math.hpp"
#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

std::string_view channel_name(BvhChannel channel);

struct BvhJoint {
    std::string name;
    int parent = -1;                   // index into BvhClip::joints, -1 for a root
    Vec3 offset = Vec3::Zero();        // file units, parent frame
    std::vector<BvhChannel> channels;  // in file order, each at most once
    std::optional<Vec3> end_site;      // file units, this joint's frame
};

struct BvhClip {
    std::vector<BvhJoint> joints;  // in file (depth-first) order
    double frame_time_s = 1.0 / 30.0;
    // frames[f] holds every channel value of frame f in file order: positions
    // in file units, rotations in degrees.
    std::vector<std::vector<double>> frames;
    double metres_per_unit = 0.01;  // how to read the file's lengths

    int channel_count() const;
    // Index in a frame of joint j's first channel.
    int first_channel(int joint) const;
};

enum class BvhUnits { kCentimetres, kMetres };

inline double metres_per_unit(BvhUnits units) { return units == BvhUnits::kMetres ? 1.0 : 0.01; }

// The root (Hips) OFFSET the writer puts in the hierarchy. The position
// channels hold the absolute Hips position either way.
//   kZero: 0 0 0, as in common mocap files: readers that replace OFFSET by
//          the channels (Blender, Assimp, ours) and readers that add them
//          (three.js BVHLoader) agree.
//   kRest: the rest Hips position (0.545 H up), the form reachdb wrote before
//          issue 14 and Blender's exporter writes; readers that add put every
//          joint that much too high.
enum class BvhRootOffset { kZero, kRest };

std::string_view root_offset_name(BvhRootOffset root_offset);  // "zero", "rest"
// "unknown BVH root offset 'x': valid are zero, rest" for anything else.
Result<BvhRootOffset> parse_root_offset(std::string_view name);

// Bounds of what the reader accepts (a fuzzer's input must not exhaust memory).
inline constexpr int kBvhMaxJoints = 10000;
inline constexpr long long kBvhMaxValues = 200'000'000;  // frames x channels

// Parse BVH text. Errors name the line: "line 12: expected '{' after ROOT Hips".
Result<BvhClip> parse_bvh(std::string_view text, double metres_per_unit = 0.01);

// BVH text for a clip (Frame Time with 10 significant digits, values with 6
// decimals). The clip must be in depth-first order, as parse_bvh and
// humanoid_clip make it.
std::string format_bvh(const BvhClip& clip);

// The humanoid as a clip: rest offsets from the skeleton, the root OFFSET as
// `root_offset` says and root position channels the absolute Hips position,
// End Sites on the leaves with RightHand's at the palm centre (the reach
// point), one frame per pose. Euler angles (ZXY) are unwrapped frame to
// frame, so a joint turning through 180 degrees does not jump. fps > 0.
BvhClip humanoid_clip(const Skeleton& skeleton, std::span<const Pose> poses, double fps,
                      BvhUnits units = BvhUnits::kCentimetres,
                      BvhRootOffset root_offset = BvhRootOffset::kZero);

// The rest (T-pose) Hips position, metres, of a clip of the reachdb humanoid:
// its root OFFSET, or, when that is 0 0 0 (BvhRootOffset::kZero, common in
// mocap), the height that puts the T-pose toe tips (the ToeBase End Sites)
// on the floor, which is where the humanoid's rest Hips are. The clip must
// be one that humanoid_poses accepts.
Vec3 humanoid_rest_hips_m(const BvhClip& clip);

// The poses of a clip of the reachdb humanoid (any channel order, root with
// or without position channels). Fails when the hierarchy is not ours (joint
// names and parents) or a non-root joint has position channels. The rest
// offsets are not checked: the poses are those of whatever skeleton the
// caller applies them to.
Result<std::vector<Pose>> humanoid_poses(const BvhClip& clip);

// The humanoid skeleton a clip of the reachdb humanoid's joints describes:
// its own offsets and end sites in metres; the rest (heel and toe, which the
// writers do not use for joints) from the standard humanoid.
Skeleton humanoid_skeleton_of(const BvhClip& clip);

// The unit of a file whose joint offsets are known in metres (a library
// stores imported skeletons in metres, not the unit they came in): 1 when
// the first non-zero offset read as metres matches, else the clip's own.
double metres_per_unit_from_offsets(const BvhClip& clip, std::span<const Vec3> offsets_m);

// Local rotation and translation (metres) of a joint at a frame.
Quat bvh_local_rotation(const BvhClip& clip, int joint, int frame);
Vec3 bvh_local_translation_m(const BvhClip& clip, int joint, int frame);

// World positions (metres) of every joint of a clip at one frame.
std::vector<Vec3> bvh_world_positions(const BvhClip& clip, int frame);
// World rotations of every joint of a clip at one frame.
std::vector<Quat> bvh_world_rotations(const BvhClip& clip, int frame);

}  // namespace reachdb
