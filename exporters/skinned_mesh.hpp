#pragma once
// A mesh skinned to an ExportRig (exporters/export_rig.hpp), as the FBX and
// glb writers write it: vertices in the bind pose, each following up to 4
// joints by weight (linear blend skinning), the bind pose of every joint.
// The humanoid's capsule body is one (exporters/humanoid_rig.hpp); a user's
// character mesh is another.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/result.hpp"

namespace reachdb {

struct SkinnedMesh {
    std::string name = "Body";     // the mesh's node / model name, unique among the joints'
    std::vector<Vec3> position_m;  // #vertices, bind pose, the rig's world frame, metres
    std::vector<Vec3> normal;      // #vertices unit normals (bind pose), or empty: none written
    std::vector<std::vector<int>> faces;    // #faces convex polygons (3 or more vertex indices),
                                            // counter-clockwise seen from outside
    std::vector<std::array<int, 4>> joint;  // #vertices, rig joint indices (unused: 0)
    std::vector<std::array<double, 4>> weight;  // #vertices, >= 0, summing to 1 (unused: 0)
    // #joints world transforms of the joints at bind time (metres), which the
    // positions are given in; empty: the rig's rest pose (rig_rest_world).
    std::vector<Eigen::Isometry3d> bind_ws;
    std::optional<Vec3> base_colour;  // linear RGB, 0..1; none: the importer's default material

    int vertex_count() const { return static_cast<int>(position_m.size()); }
    // Sizes, indices in range, finite values, weights that sum to 1; the
    // errors name the mesh and the vertex or face.
    Status validate(int joint_count) const;
};

}  // namespace reachdb
