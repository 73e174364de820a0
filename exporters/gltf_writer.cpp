#include "exporters/gltf_writer.hpp"

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/export_rig.hpp"

namespace reachdb {

namespace {

using nlohmann::json;

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kGlbVersion = 2;
constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"
constexpr int kFloat = 5126;                      // componentType FLOAT

void put_u32(std::string& out, std::uint32_t v) {
    char b[4];
    std::memcpy(b, &v, 4);
    out.append(b, 4);
}

// The binary chunk and the accessors that view it, one bufferView each.
class BinBuilder {
  public:
    explicit BinBuilder(json& doc) : doc_(doc) {
        doc_["accessors"] = json::array();
        doc_["bufferViews"] = json::array();
    }

    // Accessor over floats, `width` per element (1 SCALAR, 3 VEC3, 4 VEC4, 16 MAT4).
    int add(const std::vector<float>& values, int width, bool with_bounds = false) {
        const std::size_t offset = bin_.size();
        bin_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
        const int view = static_cast<int>(doc_["bufferViews"].size());
        doc_["bufferViews"].push_back(
            {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(float)}});
        static const char* const kTypes[] = {"", "SCALAR", "", "VEC3", "VEC4"};
        json accessor = {{"bufferView", view},
                         {"componentType", kFloat},
                         {"count", values.size() / width},
                         {"type", width == 16 ? "MAT4" : kTypes[width]}};
        if (with_bounds) {  // required on animation inputs (glTF 2.0 3.11)
            accessor["min"] = {values.front()};
            accessor["max"] = {values.back()};
        }
        const int index = static_cast<int>(doc_["accessors"].size());
        doc_["accessors"].push_back(std::move(accessor));
        return index;
    }

    const std::string& bytes() const { return bin_; }

  private:
    json& doc_;
    std::string bin_;  // every view is floats, so 4-byte alignment holds throughout
};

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
