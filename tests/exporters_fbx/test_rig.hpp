#pragma once
// A small rig that is not the humanoid, with what the generic writers must
// honour: joints not in depth-first order, rest rotations that are not
// identity (an A-pose arm, a leg bone turned as Blender's bones are), a
// non-top joint whose translation is animated (a stretching arm), and a
// skinned mesh with normals, two joints per vertex and a base colour.
#include <cstdint>

#include "exporters/export_rig.hpp"

namespace reachdb::test {

// frame_count frames at fps of seeded motion; the mesh only when with_mesh.
RigClip make_test_rig_clip(int frame_count, double fps, std::uint32_t seed, bool with_mesh);

}  // namespace reachdb::test
