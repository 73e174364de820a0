#pragma once
// The body model (core/generate/reach_body.hpp) for any skeleton of the 22
// joints in the T-pose convention: a character's proportions
// (core/retarget.hpp) instead of make_skeleton's. make_reach_body(height_m)
// is this on make_skeleton(height_m).
#include "core/generate/reach_body.hpp"

namespace reachdb {

Result<ReachBody> make_reach_body(const Skeleton& skeleton, const PelvisTravel& travel = {});

}  // namespace reachdb
