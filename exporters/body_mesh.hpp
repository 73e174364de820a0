#pragma once
// A low-polygon body for previews and for creating an engine Skeleton from
// the first import: one closed capsule per core/body_capsules.hpp segment,
// posed in the T-pose and rigidly bound to the capsule's joint.
#include <vector>

#include "core/math.hpp"
#include "core/motion.hpp"
#include "core/skeleton.hpp"

namespace reachdb {

struct BodyMesh {
    std::vector<Vec3> vertex_ws;          // #vertices, T-pose world space, metres
    std::vector<int> vertex_joint;        // #vertices, the core Joint each follows (weight 1)
    std::vector<std::vector<int>> faces;  // #faces lists of 3 or 4 vertex indices, outward CCW
};

BodyMesh make_body_mesh(const Skeleton& skeleton);

// How the previews colour a segment (exporters/preview_png.hpp and the
// viewer page): the reaching arm stands out, the left side is darker (the far
// side from the front-right camera), the rest is the body's colour.
enum class BodyPart { kReachingArm, kLeftSide, kBody };
BodyPart body_part(int joint, Hand reaching_hand);

struct Rgb {
    double r, g, b;  // 0..1
};
// The fill of each part in the previews; the palm path takes the arm's.
Rgb body_part_rgb(BodyPart part);

}  // namespace reachdb
