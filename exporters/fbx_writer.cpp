#include "exporters/fbx_writer.hpp"

#include <cmath>

#include "core/euler.hpp"
#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/body_mesh.hpp"
#include "exporters/export_rig.hpp"
#include "exporters/fbx_binary.hpp"

namespace reachdb {

namespace {

// FBX XYZ order (RotationOrder 0): R = Rz * Ry * Rx, X applied first. In
// core/euler.hpp's intrinsic notation that is the order Z, Y, X.
constexpr EulerOrder kFbxXyz = {2, 1, 0};
// Frame rates with an FBX TimeMode of their own (fbx_utils.py FBX_FRAMERATES);
// anything else is TimeMode 14 (custom) with CustomFrameRate.
struct TimeMode {
    double fps;
    int mode;
};
constexpr TimeMode kTimeModes[] = {{120, 1}, {100, 2}, {60, 3},  {50, 4},  {48, 5},
                                   {30, 6},  {25, 10}, {24, 11}, {96, 15}, {72, 16}};
constexpr int kCustomTimeMode = 14;
// Relative tolerance for recognising a standard rate (24.0000001 is 24).
constexpr double kFpsMatchTolerance = 1e-9;
constexpr std::int64_t kFirstId = 1000000;  // object ids; 0 is the scene root
// FBX key flags: linear interpolation (0x4) with the tangent bits Blender writes.
constexpr std::int32_t kKeyFlagsLinear = (1 << 2) | (1 << 8) | (1 << 13) | (1 << 14);
constexpr int kAnimKeyVersion = 4008;
constexpr int kModelVersion = 232;
constexpr int kGeometryVersion = 124;
// Fixed FileId and CreationTime: the FBX SDK checks FileId against the
// creation time, and these two are a pair it accepts (encode_bin.py).
constexpr unsigned char kFileId[16] = {0x28, 0xb3, 0x2a, 0xeb, 0xb6, 0x24, 0xcc, 0xc2,
                                       0xbf, 0xc8, 0xb0, 0x2a, 0xa9, 0x2b, 0xfc, 0xf1};
constexpr const char* kCreationTime = "1970-01-01 10:00:00:000";

std::string creator() { return cat("reachdb ", REACHDB_VERSION); }

// "Name\x00\x01Class": how FBX 7 spells an object name with its class.
std::string name_class(std::string_view name, std::string_view cls) {
    std::string s(name);
    s.push_back('\0');
    s.push_back('\x01');
    s.append(cls);
    return s;
}

// A Properties70 entry: name, type, label, flags, then the values.
void prop(FbxNode& props70, std::string name, std::string type, std::string label,
          std::string flags, std::vector<FbxProperty> values = {}) {
    std::vector<FbxProperty> p{std::move(name), std::move(type), std::move(label),
                               std::move(flags)};
    for (auto& v : values) p.push_back(std::move(v));
    props70.add("P", std::move(p));
}
void prop_int(FbxNode& p70, std::string name, std::int32_t v) {
    prop(p70, std::move(name), "int", "Integer", "", {v});
}
void prop_enum(FbxNode& p70, std::string name, std::int32_t v) {
    prop(p70, std::move(name), "enum", "", "", {v});
}
void prop_double(FbxNode& p70, std::string name, double v) {
    prop(p70, std::move(name), "double", "Number", "", {v});
}
void prop_time(FbxNode& p70, std::string name, std::int64_t v) {
    prop(p70, std::move(name), "KTime", "Time", "", {v});
}
void prop_string(FbxNode& p70, std::string name, std::string v) {
    prop(p70, std::move(name), "KString", "", "", {std::move(v)});
}
void prop_vec3(FbxNode& p70, std::string name, const Vec3& v, bool animated) {
    std::string type = name;  // "Lcl Translation" is its own type name
    prop(p70, std::move(name), std::move(type), "", animated ? "A+" : "A", {v.x(), v.y(), v.z()});
}

// Column-major 4x4 (as FBX and Blender's matrix4_to_array store them), the
// translation given in metres and written in file units.
std::vector<double> matrix(const Eigen::Isometry3d& transform_m, double scale) {
    Eigen::Matrix4d m = transform_m.matrix();
    m.block<3, 1>(0, 3) *= scale;
    return std::vector<double>(m.data(), m.data() + 16);
}

// FBX Lcl Rotation in degrees (X, Y, Z), from the Z, Y, X angles of kFbxXyz.
Vec3 fbx_degrees(const EulerAngles& zyx_rad) {
    return Vec3(rad_to_deg(zyx_rad[2]), rad_to_deg(zyx_rad[1]), rad_to_deg(zyx_rad[0]));
}

int time_mode(double fps, double& file_fps) {
    for (const TimeMode& t : kTimeModes)
        if (std::abs(fps - t.fps) <= kFpsMatchTolerance * t.fps) {
            file_fps = t.fps;
            return t.mode;
        }
    file_fps = fps;
    return kCustomTimeMode;
}

void add_header(std::vector<FbxNode>& doc) {
    FbxNode& ext = doc.emplace_back(FbxNode{"FBXHeaderExtension", {}, {}});
    ext.add("FBXHeaderVersion", {std::int32_t{1003}});
    ext.add("FBXVersion", {static_cast<std::int32_t>(kFbxVersion)});
    ext.add("EncryptionType", {std::int32_t{0}});
    FbxNode& stamp = ext.add("CreationTimeStamp");
    const std::pair<const char*, int> fields[] = {
        {"Version", 1000}, {"Year", 1970}, {"Month", 1},  {"Day", 1},
        {"Hour", 10},      {"Minute", 0},  {"Second", 0}, {"Millisecond", 0}};
    for (const auto& [name, value] : fields) stamp.add(name, {std::int32_t{value}});
    ext.add("Creator", {creator()});
    // SceneInfo: the FBX SDK refuses files without it (export_fbx_bin.py).
    FbxNode& info =
        ext.add("SceneInfo", {name_class("GlobalInfo", "SceneInfo"), std::string("UserData")});
    info.add("Type", {std::string("UserData")});
    info.add("Version", {std::int32_t{100}});
    FbxNode& meta = info.add("MetaData");
    meta.add("Version", {std::int32_t{100}});
    for (const char* field : {"Title", "Subject", "Author", "Keywords", "Revision", "Comment"})
        meta.add(field, {std::string()});
    FbxNode& p70 = info.add("Properties70");
    prop(p70, "Original", "Compound", "", "");
    prop_string(p70, "Original|ApplicationVendor", "reachdb");
    prop_string(p70, "Original|ApplicationName", "reachdb");
    prop_string(p70, "Original|ApplicationVersion", REACHDB_VERSION);
    prop(p70, "Original|DateTime_GMT", "DateTime", "", "",
         {std::string("01/01/1970 00:00:00.000")});
    prop(p70, "LastSaved", "Compound", "", "");
    prop_string(p70, "LastSaved|ApplicationVendor", "reachdb");
    prop_string(p70, "LastSaved|ApplicationName", "reachdb");
    prop_string(p70, "LastSaved|ApplicationVersion", REACHDB_VERSION);
    prop(p70, "LastSaved|DateTime_GMT", "DateTime", "", "",
         {std::string("01/01/1970 00:00:00.000")});

    doc.push_back(
        FbxNode{"FileId", {FbxBytes{std::string(reinterpret_cast<const char*>(kFileId), 16)}}, {}});
    doc.push_back(FbxNode{"CreationTime", {std::string(kCreationTime)}, {}});
    doc.push_back(FbxNode{"Creator", {creator()}, {}});
}

void add_global_settings(std::vector<FbxNode>& doc, double unit_scale_factor, double fps,
                         std::int64_t stop_time) {
    FbxNode& gs = doc.emplace_back(FbxNode{"GlobalSettings", {}, {}});
    gs.add("Version", {std::int32_t{1000}});
    FbxNode& p70 = gs.add("Properties70");
    // Y up, Z front (parity), X right: right-handed Y-up, reachdb's own axes.
    prop_int(p70, "UpAxis", 1);
    prop_int(p70, "UpAxisSign", 1);
    prop_int(p70, "FrontAxis", 2);
    prop_int(p70, "FrontAxisSign", 1);
    prop_int(p70, "CoordAxis", 0);
    prop_int(p70, "CoordAxisSign", 1);
    prop_int(p70, "OriginalUpAxis", 1);
    prop_int(p70, "OriginalUpAxisSign", 1);
    prop_double(p70, "UnitScaleFactor", unit_scale_factor);
    prop_double(p70, "OriginalUnitScaleFactor", unit_scale_factor);
    prop(p70, "AmbientColor", "ColorRGB", "Color", "", {0.0, 0.0, 0.0});
    prop_string(p70, "DefaultCamera", "Producer Perspective");
    double file_fps = fps;
    prop_enum(p70, "TimeMode", time_mode(fps, file_fps));
    prop_time(p70, "TimeSpanStart", 0);
    prop_time(p70, "TimeSpanStop", stop_time);
    prop_double(p70, "CustomFrameRate", file_fps);
}

struct Connection {
    std::int64_t child, parent;
    std::string property;  // empty: object-object
};

class Builder {
  public:
    Builder(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
            const FbxOptions& options)
        : skeleton_(skeleton),
          frames_(frames),
          fps_(fps),
          options_(options),
          rig_(make_export_rig(skeleton, options.with_root_joint)),
          scale_(options.units == FbxUnits::kCentimetres ? 100.0 : 1.0) {}

    std::vector<FbxNode> build() {
        const std::int64_t stop =
            fbx_frame_time(static_cast<std::int64_t>(frames_.size()) - 1, fps_);
        std::vector<FbxNode> doc;
        add_header(doc);
        add_global_settings(doc, options_.units == FbxUnits::kCentimetres ? 1.0 : 100.0, fps_,
                            stop);
        add_documents(doc);
        doc.push_back(FbxNode{"References", {}, {}});
        FbxNode objects{"Objects", {}, {}};
        add_skeleton(objects);
        if (options_.with_mesh) add_mesh(objects);
        add_animation(objects, stop);
        add_definitions(doc);
        doc.push_back(std::move(objects));
        FbxNode& connections = doc.emplace_back(FbxNode{"Connections", {}, {}});
        for (const Connection& c : connections_) {
            if (c.property.empty())
                connections.add("C", {std::string("OO"), c.child, c.parent});
            else
                connections.add("C", {std::string("OP"), c.child, c.parent, c.property});
        }
        FbxNode& takes = doc.emplace_back(FbxNode{"Takes", {}, {}});
        takes.add("Current", {std::string()});
        FbxNode& take = takes.add("Take", {options_.clip_name});
        take.add("FileName", {options_.clip_name + ".tak"});
        take.add("LocalTime", {std::int64_t{0}, stop});
        take.add("ReferenceTime", {std::int64_t{0}, stop});
        return doc;
    }

  private:
    std::int64_t new_id() { return next_id_++; }
    void connect(std::int64_t child, std::int64_t parent, std::string property = {}) {
        connections_.push_back({child, parent, std::move(property)});
    }

    void add_documents(std::vector<FbxNode>& doc) {
        FbxNode& docs = doc.emplace_back(FbxNode{"Documents", {}, {}});
        docs.add("Count", {std::int32_t{1}});
        FbxNode& d = docs.add("Document", {new_id(), std::string("Scene"), std::string("Scene")});
        FbxNode& p70 = d.add("Properties70");
        prop(p70, "SourceObject", "object", "", "");
        prop_string(p70, "ActiveAnimStackName", options_.clip_name);
        d.add("RootNode", {std::int64_t{0}});
    }

    void add_definitions(std::vector<FbxNode>& doc) {
        FbxNode& defs = doc.emplace_back(FbxNode{"Definitions", {}, {}});
        defs.add("Version", {std::int32_t{100}});
        std::int32_t total = 0;
        for (const auto& [type, count] : counts_) total += count;
        defs.add("Count", {total + 1});
        defs.add("ObjectType", {std::string("GlobalSettings")}).add("Count", {std::int32_t{1}});
        for (const auto& [type, count] : counts_)
            defs.add("ObjectType", {type}).add("Count", {count});
    }

    FbxNode& add_object(FbxNode& objects, const std::string& type, std::vector<FbxProperty> props) {
        bump(type);
        return objects.add(type, std::move(props));
    }
    void bump(const std::string& type) {
        for (auto& [t, c] : counts_)
            if (t == type) {
                ++c;
                return;
            }
        counts_.emplace_back(type, 1);
    }

    void add_skeleton(FbxNode& objects) {
        const int n = rig_.joint_count();
        model_ids_.resize(n);
        for (int r = 0; r < n; ++r) {
            const std::string& name = rig_.names[r];
            const std::int64_t attr = new_id();
            FbxNode& na =
                add_object(objects, "NodeAttribute",
                           {attr, name_class(name, "NodeAttribute"), std::string("LimbNode")});
            na.add("TypeFlags", {std::string("Skeleton")});

            const std::int64_t model = model_ids_[r] = new_id();
            FbxNode& m = add_object(objects, "Model",
                                    {model, name_class(name, "Model"), std::string("LimbNode")});
            m.add("Version", {std::int32_t{kModelVersion}});
            FbxNode& p70 = m.add("Properties70");
            prop_enum(p70, "RotationOrder", 0);  // XYZ
            prop_enum(p70, "InheritType", 1);    // RSrs: parent scale does not shear children
            prop_int(p70, "DefaultAttributeIndex", 0);
            const bool moves = rig_.parents[r] < 0 || rig_.humanoid_joint[r] == kHips;
            prop_vec3(p70, "Lcl Translation", scale_ * rig_.rest_offset_m[r], moves);
            prop_vec3(p70, "Lcl Rotation",
                      fbx_degrees(euler_from_quat(rig_.rest_rotation[r], kFbxXyz)), true);
            prop_vec3(p70, "Lcl Scaling", Vec3::Ones(), false);
            m.add("MultiLayer", {std::int32_t{0}});
            m.add("MultiTake", {std::int32_t{0}});
            m.add("Shading", {true});
            m.add("Culling", {std::string("CullingOff")});

            connect(attr, model);
            connect(model, rig_.parents[r] < 0 ? 0 : model_ids_[rig_.parents[r]]);
        }
    }

    void add_mesh(FbxNode& objects) {
        const BodyMesh mesh = make_body_mesh(skeleton_);
        const std::int64_t geometry = new_id();
        FbxNode& g = add_object(objects, "Geometry",
                                {geometry, name_class("Body", "Geometry"), std::string("Mesh")});
        g.add("Properties70");
        g.add("GeometryVersion", {std::int32_t{kGeometryVersion}});
        std::vector<double> vertices;
        for (const Vec3& v : mesh.vertex_ws)
            for (int k = 0; k < 3; ++k) vertices.push_back(scale_ * v[k]);
        std::vector<std::int32_t> polygons;
        for (const auto& face : mesh.faces)
            for (std::size_t k = 0; k < face.size(); ++k)
                polygons.push_back(k + 1 == face.size() ? ~face[k]
                                                        : face[k]);  // last index negated - 1
        g.add("Vertices", {std::move(vertices)});
        g.add("PolygonVertexIndex", {std::move(polygons)});

        const std::int64_t body = new_id();
        FbxNode& m =
            add_object(objects, "Model", {body, name_class("Body", "Model"), std::string("Mesh")});
        m.add("Version", {std::int32_t{kModelVersion}});
        FbxNode& p70 = m.add("Properties70");
        prop_int(p70, "DefaultAttributeIndex", 0);
        prop_enum(p70, "InheritType", 1);
        m.add("MultiLayer", {std::int32_t{0}});
        m.add("MultiTake", {std::int32_t{0}});
        m.add("Shading", {true});
        m.add("Culling", {std::string("CullingOff")});
        connect(geometry, body);
        connect(body, 0);

        // Bind pose: the T-pose, every joint's world transform.
        const std::vector<Eigen::Isometry3d> rest_ws = rig_rest_world(rig_);

        const std::int64_t skin = new_id();
        FbxNode& s = add_object(objects, "Deformer",
                                {skin, name_class("Body", "Deformer"), std::string("Skin")});
        s.add("Version", {std::int32_t{101}});
        s.add("Link_DeformAcuracy", {50.0});
        connect(skin, geometry);
        for (int r = 0; r < rig_.joint_count(); ++r) {
            std::vector<std::int32_t> indexes;
            std::vector<double> weights;
            for (std::size_t v = 0; v < mesh.vertex_joint.size(); ++v)
                if (rig_.index_of(mesh.vertex_joint[v]) == r) {
                    indexes.push_back(static_cast<std::int32_t>(v));
                    weights.push_back(1.0);
                }
            const std::int64_t cluster = new_id();
            FbxNode& c = add_object(
                objects, "Deformer",
                {cluster, name_class(rig_.names[r], "SubDeformer"), std::string("Cluster")});
            c.add("Version", {std::int32_t{100}});
            c.add("UserData", {std::string(), std::string()});
            if (!indexes.empty()) {
                c.add("Indexes", {std::move(indexes)});
                c.add("Weights", {std::move(weights)});
            }
            // Transform: mesh to bone space at bind time; TransformLink: bone to world.
            c.add("Transform", {matrix(rest_ws[r].inverse(), scale_)});
            c.add("TransformLink", {matrix(rest_ws[r], scale_)});
            connect(cluster, skin);
            connect(model_ids_[r], cluster);
        }

        const std::int64_t pose = new_id();
        FbxNode& p = add_object(objects, "Pose",
                                {pose, name_class("Body", "Pose"), std::string("BindPose")});
        p.add("Type", {std::string("BindPose")});
        p.add("Version", {std::int32_t{100}});
        p.add("NbPoseNodes", {std::int32_t{rig_.joint_count() + 1}});
        FbxNode& mesh_node = p.add("PoseNode");
        mesh_node.add("Node", {body});
        mesh_node.add("Matrix", {matrix(Eigen::Isometry3d::Identity(), scale_)});
        for (int r = 0; r < rig_.joint_count(); ++r) {
            FbxNode& pn = p.add("PoseNode");
            pn.add("Node", {model_ids_[r]});
            pn.add("Matrix", {matrix(rest_ws[r], scale_)});
        }
    }

    void add_curve_node(FbxNode& objects, std::int64_t layer, std::int64_t model,
                        const char* short_name, const char* property,
                        const std::vector<std::array<double, 3>>& values,
                        const std::vector<std::int64_t>& times) {
        const std::int64_t node = new_id();
        FbxNode& cn = add_object(objects, "AnimationCurveNode",
                                 {node, name_class(short_name, "AnimCurveNode"), std::string()});
        FbxNode& p70 = cn.add("Properties70");
        const char* axes[] = {"d|X", "d|Y", "d|Z"};
        for (int k = 0; k < 3; ++k) prop(p70, axes[k], "Number", "", "A", {values[0][k]});
        connect(node, layer);
        connect(node, model, property);
        for (int k = 0; k < 3; ++k) {
            const std::int64_t curve = new_id();
            FbxNode& c = add_object(objects, "AnimationCurve",
                                    {curve, name_class("", "AnimCurve"), std::string()});
            std::vector<float> keys(values.size());
            for (std::size_t f = 0; f < values.size(); ++f)
                keys[f] = static_cast<float>(values[f][k]);
            c.add("Default", {values[0][k]});
            c.add("KeyVer", {std::int32_t{kAnimKeyVersion}});
            c.add("KeyTime", {times});
            c.add("KeyValueFloat", {std::move(keys)});
            c.add("KeyAttrFlags", {std::vector<std::int32_t>{kKeyFlagsLinear}});
            c.add("KeyAttrDataFloat", {std::vector<float>{0, 0, 0, 0}});
            c.add("KeyAttrRefCount",
                  {std::vector<std::int32_t>{static_cast<std::int32_t>(values.size())}});
            connect(curve, node, axes[k]);
        }
    }

    void add_animation(FbxNode& objects, std::int64_t stop) {
        const std::int64_t stack = new_id();
        FbxNode& st =
            add_object(objects, "AnimationStack",
                       {stack, name_class(options_.clip_name, "AnimStack"), std::string()});
        FbxNode& p70 = st.add("Properties70");
        prop_time(p70, "LocalStart", 0);
        prop_time(p70, "LocalStop", stop);
        prop_time(p70, "ReferenceStart", 0);
        prop_time(p70, "ReferenceStop", stop);
        const std::int64_t layer = new_id();
        add_object(objects, "AnimationLayer",
                   {layer, name_class("BaseLayer", "AnimLayer"), std::string()});
        connect(layer, stack);

        const int n = rig_.joint_count();
        const std::size_t count = frames_.size();
        std::vector<std::int64_t> times(count);
        for (std::size_t f = 0; f < count; ++f)
            times[f] = fbx_frame_time(static_cast<std::int64_t>(f), fps_);
        std::vector<std::vector<std::array<double, 3>>> rotation_deg(n), translation(n);
        std::vector<EulerAngles> previous(n);  // Z, Y, X angles of the last frame, for unwrapping
        for (std::size_t f = 0; f < count; ++f) {
            const RigFrame frame = rig_frame(rig_, skeleton_, frames_[f]);
            for (int r = 0; r < n; ++r) {
                const EulerAngles zyx =
                    f == 0 ? euler_from_quat(frame.rotation[r], kFbxXyz)
                           : euler_from_quat_near(frame.rotation[r], kFbxXyz, previous[r]);
                previous[r] = zyx;
                const Vec3 deg = fbx_degrees(zyx);
                rotation_deg[r].push_back({deg.x(), deg.y(), deg.z()});
                const Vec3 t = scale_ * frame.translation_m[r];
                translation[r].push_back({t.x(), t.y(), t.z()});
            }
        }
        for (int r = 0; r < n; ++r) {
            const bool moves = rig_.parents[r] < 0 || rig_.humanoid_joint[r] == kHips;
            if (moves)
                add_curve_node(objects, layer, model_ids_[r], "T", "Lcl Translation",
                               translation[r], times);
            add_curve_node(objects, layer, model_ids_[r], "R", "Lcl Rotation", rotation_deg[r],
                           times);
        }
    }

    const Skeleton& skeleton_;
    std::span<const Pose> frames_;
    double fps_;
    const FbxOptions& options_;
    ExportRig rig_;
    double scale_;  // file units per metre
    std::int64_t next_id_ = kFirstId;
    std::vector<std::int64_t> model_ids_;
    std::vector<Connection> connections_;
    std::vector<std::pair<std::string, std::int32_t>> counts_;  // Definitions, in first-use order
};

}  // namespace

std::int64_t fbx_frame_time(std::int64_t frame, double fps) {
    return std::llround(static_cast<long double>(frame) * kFbxTicksPerSecond / fps);
}

Status FbxOptions::validate() const {
    if (clip_name.empty() || clip_name.size() > 200)
        return Error{cat("clip name '", clip_name, "': valid is 1 to 200 characters")};
    for (char c : clip_name)
        if (static_cast<unsigned char>(c) < 0x20)
            return Error{cat("clip name '", clip_name,
                             "' has a control character: valid is printable text")};
    return Status::success();
}

Result<std::string> encode_fbx(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
                               const FbxOptions& options) {
    REACHDB_TRY(options.validate());
    REACHDB_TRY(validate_clip(frames, fps));
    return encode_fbx_binary(Builder(skeleton, frames, fps, options).build());
}

Status write_fbx(const std::filesystem::path& path, const Skeleton& skeleton,
                 std::span<const Pose> frames, double fps, const FbxOptions& options) {
    Result<std::string> bytes = encode_fbx(skeleton, frames, fps, options);
    if (!bytes) return bytes.error();
    return write_file_atomic(path, *bytes);
}

}  // namespace reachdb
