#pragma once
// The network chain as one ONNX graph (docs/onnx.md), for the runtimes of
// game engines (Unity Sentis, Unreal NNE, Godot through onnxruntime):
//   inputs  request     batch x 9       height_m, velocity_mps, goal_ws x y z
//                                       (m), goal rotation w x y z: the
//                                       chain's condition_row
//           start_pose  batch x 91      keyframe 0, the pose vector of
//                                       docs/conventions.md
//   output  keyframes   batch x 10 x 91 keyframes 1 to 10
// with each network's normalisation, the goal made relative to the palm and
// the outputs added to the previous keyframe as the model file says
// (TrainParams goal_input, outputs), and the quaternions renormalised
// between networks as run_chain does. Float16 weights become float32
// initialisers of the same values. The spline, timing and IK stay on the
// engine side.
#include <filesystem>
#include <string>

#include "core/nn/network_chain.hpp"

namespace reachdb {

// The opset the graph is written for: ONNX 1.8's, which every engine
// runtime above reads (Unity Sentis takes opsets 7 to 15).
inline constexpr int kOnnxOpset = 13;

// The serialised ModelProto; fails on a chain of the wrong shape.
Result<std::string> encode_onnx_chain(const nn::NetworkChain& chain);
// Written whole or not at all (write_file_atomic).
Status write_onnx_chain(const std::filesystem::path& path, const nn::NetworkChain& chain);

}  // namespace reachdb
