#pragma once
// BVH (Biovision Hierarchy) motion files, read and written.
// The reader takes any valid BVH: arbitrary hierarchies and names, any
// channel order, 3 or 6 channels on any joint, CRLF, tabs. The writer writes
// the reachdb humanoid with the root's 6 channels and 3 rotations elsewhere.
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

struct BvhJoint {
    std::string name;
    int parent = -1;                      // index into BvhClip::joints, -1 for a root
    Vec3 offset = Vec3::Zero();           // file units, parent frame
    std::vector<BvhChannel> channels;     // in file order
    std::optional<Vec3> end_site;         // file units, this joint's frame
};

struct BvhClip {
    std::vector<BvhJoint> joints;         // in file (depth-first) order
    double frame_time_s = 1.0 / 30.0;
    // frames[f] holds every channel value of frame f in file order: positions
    // in file units, rotations in degrees.
    std::vector<std::vector<double>> frames;
    double metres_per_unit = 0.01;        // how to read the file's lengths

    int channel_count() const;
};

enum class BvhUnits { kCentimetres, kMetres };

// Parse BVH text. Errors name the line: "line 12: expected '{' after ROOT Hips".
Result<BvhClip> parse_bvh(std::string_view text, double metres_per_unit = 0.01);

// BVH text for a clip (Frame Time with 8+ significant digits).
std::string format_bvh(const BvhClip& clip);

// The humanoid as a clip: rest offsets from the skeleton, RightHand End Site
// at the palm centre (the reach point), one frame per pose. Euler angles are
// unwrapped frame to frame.
BvhClip humanoid_clip(const Skeleton& skeleton, std::span<const Pose> poses, double fps,
                      BvhUnits units = BvhUnits::kCentimetres);

// World positions (metres) of every joint of a clip at one frame.
std::vector<Vec3> bvh_world_positions(const BvhClip& clip, int frame);

}  // namespace reachdb
