#include "core/character_rig.hpp"

#include <cmath>
#include <set>

#include "core/text.hpp"

namespace reachdb {

int CharacterRig::find(std::string_view name) const {
    for (int b = 0; b < bone_count(); ++b)
        if (names[std::size_t(b)] == name) return b;
    return -1;
}

Status CharacterRig::validate() const {
    const std::size_t n = names.size();
    if (n == 0) return Error{"the character has no bones"};
    if (parents.size() != n || rest_translation_m.size() != n || rest_rotation.size() != n)
        return Error{cat("the character's bone arrays disagree in size: ", n, " names, ",
                         parents.size(), " parents, ", rest_translation_m.size(), " translations, ",
                         rest_rotation.size(), " rotations")};
    std::set<std::string_view> seen;
    for (std::size_t b = 0; b < n; ++b) {
        if (!seen.insert(names[b]).second)
            return Error{
                cat("bone name ", quote(names[b]), " appears twice: names must be unique")};
        if (parents[b] < -1 || parents[b] >= int(b))
            return Error{cat("bone ", quote(names[b]), " has parent ", parents[b],
                             ": valid is -1 or an earlier bone")};
        const Quat& q = rest_rotation[b];
        if (!rest_translation_m[b].allFinite() || !q.coeffs().allFinite() ||
            std::abs(q.norm() - 1) > 1e-6)
            return Error{cat("bone ", quote(names[b]),
                             " has a non-finite rest transform or a non-unit rotation")};
    }
    return {};
}

std::vector<RigTransform> rest_world(const CharacterRig& rig) {
    std::vector<RigTransform> world(rig.names.size());
    for (std::size_t b = 0; b < world.size(); ++b) {
        const int p = rig.parents[b];
        if (p < 0) {
            world[b] = {rig.rest_translation_m[b], rig.rest_rotation[b]};
            continue;
        }
        const RigTransform& up = world[std::size_t(p)];
        world[b] = {up.translation_m + up.rotation * rig.rest_translation_m[b],
                    (up.rotation * rig.rest_rotation[b]).normalized()};
    }
    return world;
}

}  // namespace reachdb
