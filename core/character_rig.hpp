#pragma once
// A user's character as the retargeter sees it: any joint hierarchy, flat in
// depth-first order (parent index < child index), each bone's rest (bind)
// transform relative to its parent in metres, without scale. The axes are
// the file's own (exporters/character_reader.hpp reads them; core/retarget.hpp
// finds which way is up and forward).
#include <string>
#include <string_view>
#include <vector>

#include "core/math.hpp"
#include "core/result.hpp"

namespace reachdb {

struct CharacterRig {
    std::vector<std::string> names;        // #bones, unique
    std::vector<int> parents;              // #bones, -1 for a top bone, parent < child
    std::vector<Vec3> rest_translation_m;  // #bones, parent frame (top bones: world), metres
    std::vector<Quat> rest_rotation;       // #bones, relative to the parent frame, unit

    int bone_count() const { return static_cast<int>(names.size()); }
    // Index of a bone name, -1 when there is none.
    int find(std::string_view name) const;
    // Sizes agree, parents precede children, names unique, values finite.
    Status validate() const;
};

// Rest world transform of every bone (rotation and translation only).
struct RigTransform {
    Vec3 translation_m = Vec3::Zero();
    Quat rotation = Quat::Identity();
};
std::vector<RigTransform> rest_world(const CharacterRig& rig);

}  // namespace reachdb
