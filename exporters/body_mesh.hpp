#pragma once
// A low-polygon body for previews and for creating an engine Skeleton from
// the first import: one closed capsule per core/body_capsules.hpp segment,
// posed in the T-pose and rigidly bound to the capsule's joint.
#include <vector>

#include "core/math.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

struct BodyMesh {
    std::vector<Vec3> vertex_ws;          // #vertices, T-pose world space, metres
    std::vector<int> vertex_joint;        // #vertices, the core Joint each follows (weight 1)
    std::vector<std::vector<int>> faces;  // #faces lists of 3 or 4 vertex indices, outward CCW
};

BodyMesh make_body_mesh(const Skeleton& skeleton);

}  // namespace reachdb
