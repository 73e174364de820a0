#include "exporters/gltf_writer.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/humanoid_rig.hpp"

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
constexpr int kUnsignedShort = 5123;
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

    // Vertex joint indices, 4 per vertex: VEC4 of UNSIGNED_BYTE for up to
    // 256 joints, else of UNSIGNED_SHORT (glTF 2.0 3.7.3.1).
    int add_joints(const std::vector<std::uint16_t>& values, int joint_count) {
        if (joint_count > 256)
            return push(view(values.data(), values.size() * sizeof(std::uint16_t), kUnsignedShort,
                             values.size() / 4, 4, kArrayBuffer));
        const std::vector<std::uint8_t> bytes(values.begin(), values.end());
        return push(
            view(bytes.data(), bytes.size(), kUnsignedByte, bytes.size() / 4, 4, kArrayBuffer));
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

// The clip's mesh as mesh 0 (JOINTS_0 indexes the skin's joints, which are
// the rig joints in order). Vertices are in the rig's world frame at bind
// time, the pose of the inverse bind matrices, so the mesh node needs no
// transform.
json skinned_mesh(BinBuilder& bin, json& doc, const SkinnedMesh& mesh, int joint_count) {
    std::vector<float> positions, normals, weights;
    std::vector<std::uint16_t> joints;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        const Vec3& p = mesh.position_m[v];
        positions.insert(positions.end(), {float(p.x()), float(p.y()), float(p.z())});
        if (!mesh.normal.empty()) {
            const Vec3 n = mesh.normal[v].normalized();
            normals.insert(normals.end(), {float(n.x()), float(n.y()), float(n.z())});
        }
        for (int k = 0; k < 4; ++k) {
            joints.push_back(static_cast<std::uint16_t>(mesh.joint[v][k]));
            weights.push_back(static_cast<float>(mesh.weight[v][k]));
        }
    }
    std::vector<std::uint32_t> indices;
    for (const auto& face : mesh.faces)  // fans of convex counter-clockwise polygons
        for (std::size_t k = 1; k + 1 < face.size(); ++k)
            indices.insert(indices.end(), {std::uint32_t(face[0]), std::uint32_t(face[k]),
                                           std::uint32_t(face[k + 1])});
    json attributes = {{"POSITION", bin.add(positions, 3, true, kArrayBuffer)},
                       {"JOINTS_0", bin.add_joints(joints, joint_count)},
                       {"WEIGHTS_0", bin.add(weights, 4, false, kArrayBuffer)}};
    if (!normals.empty()) attributes["NORMAL"] = bin.add(normals, 3, false, kArrayBuffer);
    json primitive = {{"attributes", attributes}, {"indices", bin.add_indices(indices)}};
    if (mesh.base_colour) {
        const Vec3& c = *mesh.base_colour;
        doc["materials"] = {
            {{"name", mesh.name},
             {"pbrMetallicRoughness",
              {{"baseColorFactor", {c.x(), c.y(), c.z(), 1.0}}, {"metallicFactor", 0.0}}}}};
        primitive["material"] = 0;
    }
    return {{"name", mesh.name}, {"primitives", json::array({primitive})}};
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

// The file of a validated clip.
std::string glb_of(const RigClip& clip, const GltfOptions& options) {
    const ExportRig& rig = clip.rig;
    const int n = rig.joint_count();
    const bool with_mesh = options.with_mesh && clip.mesh;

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
    // Inverse bind matrices: the inverse bind-time world transform of each
    // joint (the rest pose without a mesh), column-major (glTF 2.0 5.28).
    const std::vector<Eigen::Isometry3d> bind_ws = mesh_bind_world(clip);
    std::vector<float> inverse_bind;
    json joints = json::array();
    for (int r = 0; r < n; ++r) {
        const Eigen::Matrix4d m = bind_ws[r].inverse().matrix();
        for (int k = 0; k < 16; ++k) inverse_bind.push_back(static_cast<float>(m.data()[k]));
        joints.push_back(r + 1);
    }
    doc["skins"] = {{{"name", "Armature"},
                     {"joints", joints},
                     {"skeleton", 1},
                     {"inverseBindMatrices", bin.add(inverse_bind, 16)}}};
    if (with_mesh) {
        // A skinned mesh node is a scene root without a transform: its
        // joints place it, and the glTF Validator warns otherwise
        // (NODE_SKINNED_MESH_NON_ROOT, NODE_SKINNED_MESH_LOCAL_TRANSFORMS).
        doc["meshes"] = json::array({skinned_mesh(bin, doc, *clip.mesh, n)});
        doc["nodes"].push_back({{"name", clip.mesh->name}, {"mesh", 0}, {"skin", 0}});
        doc["scenes"][0]["nodes"].push_back(n + 1);
    }

    const std::size_t count = clip.frames.size();
    std::vector<float> times(count);
    for (std::size_t f = 0; f < count; ++f) times[f] = static_cast<float>(f / clip.fps);
    const int input = bin.add(times, 1, true);
    std::vector<std::vector<float>> rotation(n), translation(n);
    std::vector<Quat> previous(n, Quat::Identity());
    for (std::size_t f = 0; f < count; ++f) {
        const RigFrame& frame = clip.frames[f];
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
        if (translation_animated(clip, r)) channel(r, "translation", bin.add(translation[r], 3));
        channel(r, "rotation", bin.add(rotation[r], 4));
    }
    doc["animations"] = {
        {{"name", options.clip_name}, {"samplers", samplers}, {"channels", channels}}};
    doc["buffers"] = {{{"byteLength", bin.bytes().size()}}};
    return glb(doc, bin.bytes());
}

}  // namespace

Status GltfOptions::validate() const {
    if (clip_name.empty() || clip_name.size() > 200)
        return Error{cat("clip name '", clip_name, "': valid is 1 to 200 characters")};
    return Status::success();
}

Result<std::string> encode_glb(const RigClip& clip, const GltfOptions& options) {
    REACHDB_TRY(options.validate());
    REACHDB_TRY(clip.validate());
    if (options.with_root_joint) {
        REACHDB_ASSIGN_OR_RETURN(const RigClip rooted, with_root_joint(clip));
        return glb_of(rooted, options);
    }
    return glb_of(clip, options);
}

Status write_glb(const std::filesystem::path& path, const RigClip& clip,
                 const GltfOptions& options) {
    REACHDB_ASSIGN_OR_RETURN(auto bytes, encode_glb(clip, options));
    return write_file_atomic(path, bytes);
}

Result<std::string> encode_glb(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
                               const GltfOptions& options) {
    REACHDB_TRY(options.validate());
    REACHDB_ASSIGN_OR_RETURN(const RigClip clip,
                             humanoid_rig_clip(skeleton, frames, fps, options.with_mesh));
    return encode_glb(clip, options);
}

Status write_glb(const std::filesystem::path& path, const Skeleton& skeleton,
                 std::span<const Pose> frames, double fps, const GltfOptions& options) {
    REACHDB_ASSIGN_OR_RETURN(auto bytes, encode_glb(skeleton, frames, fps, options));
    return write_file_atomic(path, bytes);
}

}  // namespace reachdb
