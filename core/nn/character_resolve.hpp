#pragma once
// A reach motion re-solved on a character's proportions (issue 18,
// docs/retarget.md): the motion's rotations kept, its root motion scaled by
// the leg-length ratio, then the synthesis post-processing run on the
// character's skeleton (core/retarget.hpp's proxy) as it runs on reachdb's:
// joint ranges, the end pose corrected so the reach point meets the goal and
// the correction blended in, the feet planted, self-collisions pushed apart.
// The metrics are then measured on the character.
#include "core/motion.hpp"
#include "core/skeleton.hpp"

namespace reachdb::nn {

// `motion` (any source, either hand) on reachdb's skeleton of its height,
// re-solved on `character` (in reachdb's T-pose convention). Fails on a bad
// pose vector or a character the body model cannot be made for.
Result<Motion> resolve_on_character(const Motion& motion, const Skeleton& character);

}  // namespace reachdb::nn
