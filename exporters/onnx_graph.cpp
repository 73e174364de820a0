#include "exporters/onnx_graph.hpp"

#include "core/text.hpp"

namespace reachdb {

namespace {
void set_shape(onnx::ValueInfoProto& value, std::string_view name,
               std::initializer_list<std::int64_t> dims) {
    value.set_name(std::string(name));
    onnx::TypeProto_Tensor& tensor = *value.mutable_type()->mutable_tensor_type();
    tensor.set_elem_type(onnx::TensorProto::FLOAT);
    for (std::int64_t d : dims) {
        onnx::TensorShapeProto_Dimension& dim = *tensor.mutable_shape()->add_dim();
        if (d < 0)
            dim.set_dim_param("batch");
        else
            dim.set_dim_value(d);
    }
}
}  // namespace

std::string OnnxGraphBuilder::floats(std::string_view name, std::span<const float> values,
                                     std::initializer_list<std::int64_t> dims) {
    onnx::TensorProto& t = *graph_.add_initializer();
    t.set_name(std::string(name));
    t.set_data_type(onnx::TensorProto::FLOAT);
    for (std::int64_t d : dims) t.add_dims(d);
    // raw_data: little-endian float32, as every runtime reads it (x86-64 and
    // ARM64 are little-endian); a repeated float_data field is 25 % larger.
    t.set_raw_data(values.data(), values.size_bytes());
    return t.name();
}

std::string OnnxGraphBuilder::int64s(std::string_view name, std::span<const std::int64_t> values) {
    const std::int64_t size = std::int64_t(values.size());
    return int64s(name, values, std::span(&size, 1));
}

std::string OnnxGraphBuilder::int64s(std::string_view name, std::span<const std::int64_t> values,
                                     std::span<const std::int64_t> dims) {
    onnx::TensorProto& t = *graph_.add_initializer();
    t.set_name(std::string(name));
    t.set_data_type(onnx::TensorProto::INT64);
    for (std::int64_t d : dims) t.add_dims(d);
    for (std::int64_t v : values) t.add_int64_data(v);
    return t.name();
}

std::string OnnxGraphBuilder::node(std::string_view op, std::initializer_list<std::string> inputs,
                                   std::string_view hint,
                                   std::initializer_list<OnnxIntAttribute> attributes) {
    return node(op, std::vector<std::string>(inputs), hint, attributes);
}

std::string OnnxGraphBuilder::node(std::string_view op, const std::vector<std::string>& inputs,
                                   std::string_view hint,
                                   std::initializer_list<OnnxIntAttribute> attributes) {
    onnx::NodeProto& n = *graph_.add_node();
    n.set_op_type(std::string(op));
    const std::string out = cat(hint, "_", next_++);
    n.set_name(out);
    for (const std::string& in : inputs) n.add_input(in);
    n.add_output(out);
    for (const OnnxIntAttribute& a : attributes) {
        onnx::AttributeProto& attr = *n.add_attribute();
        attr.set_name(a.name);
        if (a.list) {
            attr.set_type(onnx::AttributeProto::INTS);
            for (std::int64_t v : a.values) attr.add_ints(v);
        } else {
            attr.set_type(onnx::AttributeProto::INT);
            attr.set_i(a.values.front());
        }
    }
    return out;
}

std::string OnnxGraphBuilder::input(std::string_view name,
                                    std::initializer_list<std::int64_t> dims) {
    set_shape(*graph_.add_input(), name, dims);
    return std::string(name);
}

void OnnxGraphBuilder::output(const std::string& value, std::string_view name,
                              std::initializer_list<std::int64_t> dims) {
    for (onnx::NodeProto& n : *graph_.mutable_node())
        for (std::string& out : *n.mutable_output())
            if (out == value) out = std::string(name);
    set_shape(*graph_.add_output(), name, dims);
}

}  // namespace reachdb
