#include "exporters/gltf_writer.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/body_mesh.hpp"
#include "exporters/export_rig.hpp"

namespace reachdb {

namespace {

using nlohmann::json;

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kGlbVersion = 2;
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

void put_u32(std::string& out, std::uint32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);
    out.append(b, 4);
}

// glTF 2.0 accessor component types and buffer view targets (the GL enums).
constexpr int kUnsignedByte = 5121;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

const char* element_type(int width) {
    switch (width) {
        case 1:
            return "SCALAR";
        case 3:
            return "VEC3";
        case 4:
            return "VEC4";
        default:
            return "MAT4";
    }
}

// The binary chunk and the accessors that view it, one bufferView each.
class BinBuilder {
  public:
    explicit BinBuilder(json& doc) : doc_(doc) {
        doc_["accessors"] = json::array();
        doc_["bufferViews"] = json::array();
    }

    // Accessor over floats, `width` per element (1 SCALAR, 3 VEC3, 4 VEC4,
    // 16 MAT4); with_bounds adds each component's min and max (glTF 2.0
    // requires them on animation inputs and on POSITION). target is a
    // bufferView target, 0 for none (animation and skin data).
    int add(const std::vector<float>& values, int width, bool with_bounds = false, int target = 0) {
        json accessor = view(values.data(), values.size() * sizeof(float), kFloat,
                             values.size() / width, width, target);
        if (with_bounds) {
            json min = json::array(), max = json::array();
            for (int c = 0; c < width; ++c) {
                float lo = values[c], hi = values[c];
                for (std::size_t i = c; i < values.size(); i += width) {
                    lo = std::min(lo, values[i]);
                    hi = std::max(hi, values[i]);
                }
                min.push_back(lo);
                max.push_back(hi);
            }
            accessor["min"] = std::move(min);
            accessor["max"] = std::move(max);
        }
        return push(std::move(accessor));
    }

    // Vertex joint indices: 4 bytes per vertex (VEC4 of UNSIGNED_BYTE).
    int add_joints(const std::vector<std::uint8_t>& values) {
        return push(
            view(values.data(), values.size(), kUnsignedByte, values.size() / 4, 4, kArrayBuffer));
    }

    // Triangle vertex indices (SCALAR UNSIGNED_INT).
    int add_indices(const std::vector<std::uint32_t>& values) {
        return push(view(values.data(), values.size() * sizeof(std::uint32_t), kUnsignedInt,
                         values.size(), 1, kElementArrayBuffer));
    }

    const std::string& bytes() const { return bin_; }

  private:
    // Appends the bytes as one bufferView (4-byte aligned, as vertex
    // attributes must be) and returns an accessor over it.
    json view(const void* data, std::size_t size, int component_type, std::size_t count, int width,
              int target) {
        while (bin_.size() % 4) bin_.push_back('\0');
        const std::size_t offset = bin_.size();
        bin_.append(static_cast<const char*>(data), size);
        json buffer_view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}};
        if (target) buffer_view["target"] = target;
        const int index = static_cast<int>(doc_["bufferViews"].size());
        doc_["bufferViews"].push_back(std::move(buffer_view));
        return {{"bufferView", index},
                {"componentType", component_type},
                {"count", count},
                {"type", element_type(width)}};
    }

    int push(json accessor) {
        const int index = static_cast<int>(doc_["accessors"].size());
        doc_["accessors"].push_back(std::move(accessor));
        return index;
    }

    json& doc_;
    std::string bin_;
};

// The capsule body as mesh 0, each vertex bound with weight 1 to its joint
// (JOINTS_0 indexes the skin's joints, which are the rig joints in order).
// Vertices are in the T-pose world frame, which is the bind pose of the
// inverse bind matrices, so the mesh node needs no transform.
json body_mesh(BinBuilder& bin, const Skeleton& skeleton, const ExportRig& rig) {
    const BodyMesh mesh = make_body_mesh(skeleton);
    std::vector<float> positions, weights;
    std::vector<std::uint8_t> joints;
    for (std::size_t v = 0; v < mesh.vertex_ws.size(); ++v) {
        const Vec3& p = mesh.vertex_ws[v];
        positions.insert(positions.end(), {float(p.x()), float(p.y()), float(p.z())});
        joints.insert(joints.end(),
                      {static_cast<std::uint8_t>(rig.index_of(mesh.vertex_joint[v])), 0, 0, 0});
        weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    std::vector<std::uint32_t> indices;
    for (const auto& face : mesh.faces)  // fans of counter-clockwise polygons
        for (std::size_t k = 1; k + 1 < face.size(); ++k)
            indices.insert(indices.end(), {std::uint32_t(face[0]), std::uint32_t(face[k]),
                                           std::uint32_t(face[k + 1])});
    const json attributes = {{"POSITION", bin.add(positions, 3, true, kArrayBuffer)},
                             {"JOINTS_0", bin.add_joints(joints)},
                             {"WEIGHTS_0", bin.add(weights, 4, false, kArrayBuffer)}};
    const json primitive = {{"attributes", attributes}, {"indices", bin.add_indices(indices)}};
    return {{"name", "Body"}, {"primitives", json::array({primitive})}};
}

std::string glb(const json& doc, std::string bin) {
    std::string text = doc.dump();
    while (text.size() % 4) text.push_back(' ');  // JSON chunk padded with spaces
    while (bin.size() % 4) bin.push_back('\0');
    std::string out;
    put_u32(out, kGlbMagic);
    put_u32(out, kGlbVersion);
    put_u32(out, static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    put_u32(out, static_cast<std::uint32_t>(text.size()));
    put_u32(out, kChunkJson);
    out += text;
    put_u32(out, static_cast<std::uint32_t>(bin.size()));
    put_u32(out, kChunkBin);
    out += bin;
    return out;
}

}  // namespace

Status GltfOptions::validate() const {
    if (clip_name.empty() || clip_name.size() > 200)
        return Error{cat("clip name '", clip_name, "': valid is 1 to 200 characters")};
    return Status::success();
}

Result<std::string> encode_glb(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
                               const GltfOptions& options) {
    REACHDB_TRY(options.validate());
    REACHDB_TRY(validate_clip(frames, fps));
    const ExportRig rig = make_export_rig(skeleton, options.with_root_joint);
    const int n = rig.joint_count();

    json doc;
    doc["asset"] = {{"version", "2.0"}, {"generator", cat("reachdb ", REACHDB_VERSION)}};
    doc["scene"] = 0;
    doc["scenes"] = {{{"nodes", {0}}}};
    // Node 0 is the armature; joint r is node r + 1. The armature node keeps
    // importers from turning the top joint into the armature itself.
    json nodes = json::array();
    nodes.push_back({{"name", "Armature"}, {"children", json::array()}});
    for (int r = 0; r < n; ++r) {
        const Vec3& t = rig.rest_offset_m[r];
        const Quat& q = rig.rest_rotation[r];
        nodes.push_back({{"name", rig.names[r]},
                         {"translation", {t.x(), t.y(), t.z()}},
                         {"rotation", {q.x(), q.y(), q.z(), q.w()}}});
    }
    for (int r = 0; r < n; ++r) {
        json& parent = rig.parents[r] < 0 ? nodes[0] : nodes[rig.parents[r] + 1];
        parent["children"].push_back(r + 1);
    }
    doc["nodes"] = std::move(nodes);

    BinBuilder bin(doc);
    // Inverse bind matrices: the inverse T-pose world transform of each joint,
    // column-major (glTF 2.0 5.28).
    const std::vector<Eigen::Isometry3d> rest_ws = rig_rest_world(rig);
    std::vector<float> inverse_bind;
    json joints = json::array();
    for (int r = 0; r < n; ++r) {
        const Eigen::Matrix4d m = rest_ws[r].inverse().matrix();
        for (int k = 0; k < 16; ++k) inverse_bind.push_back(static_cast<float>(m.data()[k]));
        joints.push_back(r + 1);
    }
    doc["skins"] = {{{"name", "Armature"},
                     {"joints", joints},
                     {"skeleton", 1},
                     {"inverseBindMatrices", bin.add(inverse_bind, 16)}}};
    if (options.with_mesh) {
        // A skinned mesh node is a scene root without a transform: its
        // joints place it, and the glTF Validator warns otherwise
        // (NODE_SKINNED_MESH_NON_ROOT, NODE_SKINNED_MESH_LOCAL_TRANSFORMS).
        doc["meshes"] = json::array({body_mesh(bin, skeleton, rig)});
        doc["nodes"].push_back({{"name", "Body"}, {"mesh", 0}, {"skin", 0}});
        doc["scenes"][0]["nodes"].push_back(n + 1);
    }

    std::vector<float> times(frames.size());
    for (std::size_t f = 0; f < frames.size(); ++f) times[f] = static_cast<float>(f / fps);
    const int input = bin.add(times, 1, true);
    std::vector<std::vector<float>> rotation(n), translation(n);
    std::vector<Quat> previous(n, Quat::Identity());
    for (std::size_t f = 0; f < frames.size(); ++f) {
        const RigFrame frame = rig_frame(rig, skeleton, frames[f]);
        for (int r = 0; r < n; ++r) {
            Quat q = frame.rotation[r].normalized();
            if (f > 0 && q.dot(previous[r]) < 0) q.coeffs() = -q.coeffs();  // continuous sign
            previous[r] = q;
            rotation[r].insert(rotation[r].end(),
                               {float(q.x()), float(q.y()), float(q.z()), float(q.w())});
            const Vec3& t = frame.translation_m[r];
            translation[r].insert(translation[r].end(), {float(t.x()), float(t.y()), float(t.z())});
        }
    }
    json samplers = json::array(), channels = json::array();
    auto channel = [&](int r, const char* path, int output) {
        channels.push_back(
            {{"sampler", samplers.size()}, {"target", {{"node", r + 1}, {"path", path}}}});
        samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    };
    for (int r = 0; r < n; ++r) {
        if (rig.parents[r] < 0 || rig.humanoid_joint[r] == kHips)
            channel(r, "translation", bin.add(translation[r], 3));
        channel(r, "rotation", bin.add(rotation[r], 4));
    }
    doc["animations"] = {
        {{"name", options.clip_name}, {"samplers", samplers}, {"channels", channels}}};
    doc["buffers"] = {{{"byteLength", bin.bytes().size()}}};
    return glb(doc, bin.bytes());
}

Status write_glb(const std::filesystem::path& path, const Skeleton& skeleton,
                 std::span<const Pose> frames, double fps, const GltfOptions& options) {
    REACHDB_ASSIGN_OR_RETURN(auto bytes, encode_glb(skeleton, frames, fps, options));
    return write_file_atomic(path, bytes);
}

}  // namespace reachdb
