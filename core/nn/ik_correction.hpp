#pragma once
// The synthesis post-processing on core/generate's whole-body IK: the end
// pose is solved from the network's end pose so the palm meets the goal
// (damped least squares with joint limits and balance, feet planted by
// two-bone leg IK), and every frame's legs are re-solved onto the planted
// feet, the pelvis moved toward standing where a leg would leave its range.
// Frames below the generator's self-collision margin are pushed apart: the
// left arm lifted, the rest by the IK's collision rows (docs/network.md,
// "Post-processing: limits and self-collision"). Separate target
// (reachdb_nn_ik) so reachdb_nn needs no planner.
#include "core/generate/whole_body_ik.hpp"
#include "core/nn/synthesis.hpp"

namespace reachdb::nn {

// The active configuration nearest a pose: the pelvis offset, each DOF
// group's Euler angles (the spine group's three joints averaged), clamped
// to the body's bounds when `clamp`.
ActiveConfig config_from_pose(const ReachBody& body, const Pose& pose, bool clamp);

// A corrector factory for SynthesisParams::corrector.
CorrectorFactory make_ik_corrector(const IkOptions& options = {});

}  // namespace reachdb::nn
