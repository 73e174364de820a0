#pragma once
// Which bone of a character plays each of reachdb's 22 joints
// (core/skeleton.hpp): found by name for the common naming conventions, with
// a user's overrides on top (a mapping file, exporters/mapping_file.hpp).
// Bones no joint maps to (fingers, twist and roll bones, props) keep their
// rest pose relative to their parent (docs/retarget.md).
#include <array>
#include <span>
#include <string>
#include <string_view>

#include "core/character_rig.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

struct JointMapping {
    std::string convention;               // the naming convention the names matched
    std::array<int, kJointCount> bone{};  // character bone of each joint, -1: none
};

// Joints a character may lack: the middle spine joint, the neck, the
// clavicles and the toes. Every other joint needs a bone.
bool is_optional_joint(int joint);

// A user's entry: `joint` played by the bone named `bone`, or by none when
// `bone` is empty (only for optional joints).
struct MappingOverride {
    int joint = -1;
    std::string bone;
};

// The conventions map_joints knows, for messages and docs: "Mixamo", ...
std::span<const std::string_view> naming_conventions();

// The mapping by the convention whose names match most joints (bone names
// compared without case, '_', '-', '.', spaces and a namespace prefix such as
// "mixamorig:"), then the overrides. Fails naming every required joint left
// without a bone, a bone used twice, an override naming no bone of the rig,
// or a bone that does not hang below its parent joint's bone.
Result<JointMapping> map_joints(const CharacterRig& rig,
                                std::span<const MappingOverride> overrides = {});

// The mapping as a table, one line per joint: "RightForeArm  ->  lowerarm_r".
std::string mapping_table(const CharacterRig& rig, const JointMapping& mapping);

}  // namespace reachdb
