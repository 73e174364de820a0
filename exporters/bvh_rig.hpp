#pragma once
// BVH clips (exporters/bvh.hpp) as RigClips (exporters/export_rig.hpp) and
// back: how an imported mocap file of any skeleton reaches the FBX and glb
// writers, and how a clip on any rig is written as BVH.
#include "exporters/bvh.hpp"
#include "exporters/export_rig.hpp"

namespace reachdb {

// Any parsed BVH as a rig clip: the joints in file order with their OFFSETs
// (metres) as rest offsets, identity rest rotations, End Sites, and per frame
// each joint's local translation (its position channels where it has them,
// else its OFFSET) and rotation, at 1 / Frame Time.
RigClip bvh_rig_clip(const BvhClip& clip);

// A rig clip as BVH: the joints depth-first (children in rig order), OFFSETs
// the rest offsets (top joints' as root_offset says), position channels on
// the top joints and on every joint whose translation is animated
// (translation_animated), "Zrotation Xrotation Yrotation" on every joint,
// unwrapped frame to frame. A rest rotation is not representable in BVH: the
// local rotations are written as they are, so world transforms match and
// the BVH rest pose is the rig's with rest rotations identity. The clip is
// valid (RigClip::validate).
BvhClip rig_bvh_clip(const RigClip& clip, BvhUnits units = BvhUnits::kCentimetres,
                     BvhRootOffset root_offset = BvhRootOffset::kZero);

}  // namespace reachdb
