#pragma once
// A small builder of ONNX graphs on the protobuf classes of Debian's
// libonnx-dev (onnx/onnx_pb.h): float32 and int64 initialisers and nodes
// whose outputs get unique names, so a graph reads as the expressions it
// computes. Only the exporters include it; nothing outside sees protobuf.
#include <onnx/onnx_pb.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace reachdb {

// An integer or integer-list attribute of a node (axis, axes, keepdims).
struct OnnxIntAttribute {
    std::string name;
    std::vector<std::int64_t> values;
    bool list = false;  // INTS (axes) rather than INT (axis, keepdims)
};

class OnnxGraphBuilder {
  public:
    explicit OnnxGraphBuilder(onnx::GraphProto& graph) : graph_(graph) {}

    // A float32 initialiser of shape dims (row-major); returns its name.
    std::string floats(std::string_view name, std::span<const float> values,
                       std::initializer_list<std::int64_t> dims);
    // A one-dimensional int64 initialiser (shapes, slice bounds, axes), or
    // one of shape dims (gather indices).
    std::string int64s(std::string_view name, std::span<const std::int64_t> values);
    std::string int64s(std::string_view name, std::span<const std::int64_t> values,
                       std::span<const std::int64_t> dims);
    // One node of the default domain; returns the name of its one output,
    // `hint` and a counter.
    std::string node(std::string_view op, std::initializer_list<std::string> inputs,
                     std::string_view hint,
                     std::initializer_list<OnnxIntAttribute> attributes = {});
    // The same with its inputs in a vector (Concat of many).
    std::string node(std::string_view op, const std::vector<std::string>& inputs,
                     std::string_view hint,
                     std::initializer_list<OnnxIntAttribute> attributes = {});

    // A graph input of element type float and shape dims, where a
    // dimension of -1 is the symbolic batch size `batch`; returns its name.
    std::string input(std::string_view name, std::initializer_list<std::int64_t> dims);
    // The node output `value` made the graph output `name`, shaped as input's.
    void output(const std::string& value, std::string_view name,
                std::initializer_list<std::int64_t> dims);

  private:
    onnx::GraphProto& graph_;
    int next_ = 0;
};

}  // namespace reachdb
