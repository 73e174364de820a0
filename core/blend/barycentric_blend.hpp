#pragma once
// Barycentric blending over a Delaunay tetrahedralisation (Feng, Huang,
// Kallmann & Shapiro 2012; SmartBody's example-based reach): the examples
// are binned into a grid of height x velocity cells (about cell_examples
// each; equal-width bins over each varying axis's range), the goal
// positions of each cell are tetrahedralised by CGAL's 3-D Delaunay
// triangulation, and a request blends the four examples of the tetrahedron
// holding its goal with the goal's barycentric coordinates (non-negative,
// summing to one). Height and velocity within the cell and the goal
// rotation do not enter the weights; the IK post-processing turns the hand.
//
// A goal outside the hull of its cell's goals (or a cell too small to hold a
// tetrahedron) falls back to the fallback_k examples of the cell nearest to
// the goal, inverse-distance weighted, and says so (BlendWeights::fallback).
#include "core/blend/blend_method.hpp"

namespace reachdb::blend {

Result<std::unique_ptr<BlendMethod>> make_barycentric(const ExampleSet& set,
                                                      const BlendOptions& options);

}  // namespace reachdb::blend
