#pragma once
// A user's character read from FBX, glTF / glb, BVH or Collada with Assimp's
// importers (issue 18, docs/retarget.md): the joint hierarchy and each
// bone's rest transform in metres, in the file's own axes (core/retarget.hpp
// turns it to reachdb's).
//
// Every node of the skeleton (with a skin: the subtree of the lowest node that
// holds all skinned bones, so an armature object above is none) is a bone but
// the root Assimp adds, mesh nodes without
// children, cameras and lights; Assimp's FBX pivot helpers ("$AssimpFbx$"
// nodes) are folded into the bone they belong to, and scale is dropped (bone
// lengths come out in metres). Units: FBX by its UnitScaleFactor (cm per
// unit), glTF metres, Collada by its <unit> (Assimp applies it), BVH (which
// has none) the one of metres, centimetres, inches and millimetres that gives
// a standing human's size.
#include <filesystem>
#include <optional>

#include "core/character_rig.hpp"
#include "exporters/skinned_mesh.hpp"

namespace reachdb {

// The file extensions read: .fbx, .glb, .gltf, .bvh, .dae.
bool has_character_extension(const std::filesystem::path& path);

struct Character {
    CharacterRig rig;
    // Every mesh of the file as one, skinned to the rig's bones (joint
    // indices are bone indices), in the same axes and metres; vertices that
    // no bone weighs ride the bone above their mesh node. Bind transforms
    // from the file's inverse bind matrices (the rest pose for bones no mesh
    // binds). None when the file has no mesh.
    std::optional<SkinnedMesh> mesh;
};

// Fails with kIo when the file cannot be read, kUnsupported for another
// extension, kCorrupt when Assimp cannot parse it or it holds no bones.
Result<Character> read_character(const std::filesystem::path& path);

}  // namespace reachdb
