#include "exporters/fbx_writer.hpp"

#include <cmath>

#include "core/euler.hpp"
#include "core/text.hpp"
#include "exporters/atomic_file.hpp"
#include "exporters/fbx_scene.hpp"
#include "exporters/humanoid_rig.hpp"

namespace reachdb {

namespace {

// FBX key flags: linear interpolation (0x4) with the tangent bits Blender writes.
constexpr std::int32_t kKeyFlagsLinear = (1 << 2) | (1 << 8) | (1 << 13) | (1 << 14);
constexpr int kAnimKeyVersion = 4008;
constexpr int kModelVersion = 232;
constexpr int kGeometryVersion = 124;

class Builder {
  public:
    Builder(const RigClip& clip, const FbxOptions& options)
        : clip_(clip),
          rig_(clip.rig),
          options_(options),
          scale_(options.units == FbxUnits::kCentimetres ? 100.0 : 1.0),
          stop_(fbx_frame_time(static_cast<std::int64_t>(clip.frames.size()) - 1, clip.fps)),
          scene_(options.clip_name, clip.fps, stop_,
                 options.units == FbxUnits::kCentimetres ? 1.0 : 100.0) {
        for (int r = 0; r < rig_.joint_count(); ++r)
            translates_.push_back(translation_animated(clip_, r));
    }

    std::vector<FbxNode> build() {
        add_skeleton();
        if (options_.with_mesh && clip_.mesh) add_mesh(*clip_.mesh);
        add_animation();
        return scene_.finish();
    }

  private:
    void add_skeleton() {
        const int n = rig_.joint_count();
        model_ids_.resize(n);
        for (int r = 0; r < n; ++r) {
            const std::string& name = rig_.names[r];
            const std::int64_t attr = scene_.new_id();
            FbxNode& na = scene_.add_object(
                "NodeAttribute",
                {attr, fbx_name_class(name, "NodeAttribute"), std::string("LimbNode")});
            na.add("TypeFlags", {std::string("Skeleton")});

            const std::int64_t model = model_ids_[r] = scene_.new_id();
            FbxNode& m = scene_.add_object(
                "Model", {model, fbx_name_class(name, "Model"), std::string("LimbNode")});
            m.add("Version", {std::int32_t{kModelVersion}});
            FbxNode& p70 = m.add("Properties70");
            fbx_prop_enum(p70, "RotationOrder", 0);  // XYZ
            fbx_prop_enum(p70, "InheritType", 1);    // RSrs: parent scale does not shear children
            fbx_prop_int(p70, "DefaultAttributeIndex", 0);
            fbx_prop_vec3(p70, "Lcl Translation", scale_ * rig_.rest_offset_m[r], translates_[r]);
            fbx_prop_vec3(p70, "Lcl Rotation",
                          fbx_degrees(euler_from_quat(rig_.rest_rotation[r], kFbxXyz)), true);
            fbx_prop_vec3(p70, "Lcl Scaling", Vec3::Ones(), false);
            m.add("MultiLayer", {std::int32_t{0}});
            m.add("MultiTake", {std::int32_t{0}});
            m.add("Shading", {true});
            m.add("Culling", {std::string("CullingOff")});

            scene_.connect(attr, model);
            scene_.connect(model, rig_.parents[r] < 0 ? 0 : model_ids_[rig_.parents[r]]);
        }
    }

    void add_mesh(const SkinnedMesh& mesh) {
        const std::int64_t geometry = scene_.new_id();
        FbxNode& g = scene_.add_object(
            "Geometry", {geometry, fbx_name_class(mesh.name, "Geometry"), std::string("Mesh")});
        g.add("Properties70");
        g.add("GeometryVersion", {std::int32_t{kGeometryVersion}});
        std::vector<double> vertices;
        for (const Vec3& v : mesh.position_m)
            for (int k = 0; k < 3; ++k) vertices.push_back(scale_ * v[k]);
        std::vector<std::int32_t> polygons;
        for (const auto& face : mesh.faces)
            for (std::size_t k = 0; k < face.size(); ++k)
                polygons.push_back(k + 1 == face.size() ? ~face[k]
                                                        : face[k]);  // last index negated - 1
        g.add("Vertices", {std::move(vertices)});
        g.add("PolygonVertexIndex", {std::move(polygons)});
        add_layers(g, mesh);  // g is not used below: adding objects may move it

        const std::int64_t body = scene_.new_id();
        FbxNode& m = scene_.add_object(
            "Model", {body, fbx_name_class(mesh.name, "Model"), std::string("Mesh")});
        m.add("Version", {std::int32_t{kModelVersion}});
        FbxNode& p70 = m.add("Properties70");
        fbx_prop_int(p70, "DefaultAttributeIndex", 0);
        fbx_prop_enum(p70, "InheritType", 1);
        m.add("MultiLayer", {std::int32_t{0}});
        m.add("MultiTake", {std::int32_t{0}});
        m.add("Shading", {true});
        m.add("Culling", {std::string("CullingOff")});
        scene_.connect(geometry, body);
        scene_.connect(body, 0);
        if (mesh.base_colour) add_material(body, mesh.name, *mesh.base_colour);

        // Bind pose: every joint's world transform when the mesh was bound.
        const std::vector<Eigen::Isometry3d> bind_ws = mesh_bind_world(clip_);

        const std::int64_t skin = scene_.new_id();
        FbxNode& s = scene_.add_object(
            "Deformer", {skin, fbx_name_class(mesh.name, "Deformer"), std::string("Skin")});
        s.add("Version", {std::int32_t{101}});
        s.add("Link_DeformAcuracy", {50.0});
        scene_.connect(skin, geometry);
        for (int r = 0; r < rig_.joint_count(); ++r) {
            std::vector<std::int32_t> indexes;
            std::vector<double> weights;
            for (int v = 0; v < mesh.vertex_count(); ++v)
                for (int k = 0; k < 4; ++k)
                    if (mesh.joint[v][k] == r && mesh.weight[v][k] > 0) {
                        indexes.push_back(v);
                        weights.push_back(mesh.weight[v][k]);
                    }
            const std::int64_t cluster = scene_.new_id();
            FbxNode& c = scene_.add_object(
                "Deformer",
                {cluster, fbx_name_class(rig_.names[r], "SubDeformer"), std::string("Cluster")});
            c.add("Version", {std::int32_t{100}});
            c.add("UserData", {std::string(), std::string()});
            if (!indexes.empty()) {
                c.add("Indexes", {std::move(indexes)});
                c.add("Weights", {std::move(weights)});
            }
            // Transform: mesh to bone space at bind time; TransformLink: bone to world.
            c.add("Transform", {fbx_matrix(bind_ws[r].inverse(), scale_)});
            c.add("TransformLink", {fbx_matrix(bind_ws[r], scale_)});
            scene_.connect(cluster, skin);
            scene_.connect(model_ids_[r], cluster);
        }

        const std::int64_t pose = scene_.new_id();
        FbxNode& p = scene_.add_object(
            "Pose", {pose, fbx_name_class(mesh.name, "Pose"), std::string("BindPose")});
        p.add("Type", {std::string("BindPose")});
        p.add("Version", {std::int32_t{100}});
        p.add("NbPoseNodes", {std::int32_t{rig_.joint_count() + 1}});
        FbxNode& mesh_node = p.add("PoseNode");
        mesh_node.add("Node", {body});
        mesh_node.add("Matrix", {fbx_matrix(Eigen::Isometry3d::Identity(), scale_)});
        for (int r = 0; r < rig_.joint_count(); ++r) {
            FbxNode& pn = p.add("PoseNode");
            pn.add("Node", {model_ids_[r]});
            pn.add("Matrix", {fbx_matrix(bind_ws[r], scale_)});
        }
    }

    // The normals and the material index of the mesh, when it has them, and
    // the Layer that makes importers read them (FBX 7.4 LayerElementNormal
    // ByVertice, LayerElementMaterial AllSame, as Blender's exporter writes).
    static void add_layers(FbxNode& geometry, const SkinnedMesh& mesh) {
        std::vector<std::string> elements;
        if (!mesh.normal.empty()) {
            FbxNode& le = geometry.add("LayerElementNormal", {std::int32_t{0}});
            le.add("Version", {std::int32_t{101}});
            le.add("Name", {std::string()});
            le.add("MappingInformationType", {std::string("ByVertice")});
            le.add("ReferenceInformationType", {std::string("Direct")});
            std::vector<double> values;
            for (const Vec3& n : mesh.normal) values.insert(values.end(), {n.x(), n.y(), n.z()});
            le.add("Normals", {std::move(values)});
            elements.emplace_back("LayerElementNormal");
        }
        if (mesh.base_colour) {
            FbxNode& le = geometry.add("LayerElementMaterial", {std::int32_t{0}});
            le.add("Version", {std::int32_t{101}});
            le.add("Name", {std::string()});
            le.add("MappingInformationType", {std::string("AllSame")});
            le.add("ReferenceInformationType", {std::string("IndexToDirect")});
            le.add("Materials", {std::vector<std::int32_t>{0}});
            elements.emplace_back("LayerElementMaterial");
        }
        if (elements.empty()) return;
        FbxNode& layer = geometry.add("Layer", {std::int32_t{0}});
        layer.add("Version", {std::int32_t{100}});
        for (const std::string& type : elements) {
            FbxNode& element = layer.add("LayerElement");
            element.add("Type", {type});
            element.add("TypedIndex", {std::int32_t{0}});
        }
    }

    // A Lambert material of the base colour, on the mesh model (the
    // geometry's LayerElementMaterial puts it on every polygon).
    void add_material(std::int64_t model, const std::string& name, const Vec3& colour) {
        const std::int64_t material = scene_.new_id();
        FbxNode& m = scene_.add_object("Material",
                                       {material, fbx_name_class(name, "Material"), std::string()});
        m.add("Version", {std::int32_t{102}});
        m.add("ShadingModel", {std::string("lambert")});
        m.add("MultiLayer", {std::int32_t{0}});
        FbxNode& p70 = m.add("Properties70");
        fbx_prop(p70, "DiffuseColor", "Color", "", "A", {colour.x(), colour.y(), colour.z()});
        fbx_prop_double(p70, "DiffuseFactor", 1.0);
        scene_.connect(material, model);
    }

    void add_curve_node(std::int64_t layer, std::int64_t model, const char* short_name,
                        const char* property, const std::vector<std::array<double, 3>>& values,
                        const std::vector<std::int64_t>& times) {
        const std::int64_t node = scene_.new_id();
        FbxNode& cn =
            scene_.add_object("AnimationCurveNode",
                              {node, fbx_name_class(short_name, "AnimCurveNode"), std::string()});
        FbxNode& p70 = cn.add("Properties70");
        const char* axes[] = {"d|X", "d|Y", "d|Z"};
        for (int k = 0; k < 3; ++k) fbx_prop(p70, axes[k], "Number", "", "A", {values[0][k]});
        scene_.connect(node, layer);
        scene_.connect(node, model, property);
        for (int k = 0; k < 3; ++k) {
            const std::int64_t curve = scene_.new_id();
            FbxNode& c = scene_.add_object("AnimationCurve",
                                           {curve, fbx_name_class("", "AnimCurve"), std::string()});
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
            scene_.connect(curve, node, axes[k]);
        }
    }

    void add_animation() {
        const std::int64_t stack = scene_.new_id();
        FbxNode& st = scene_.add_object(
            "AnimationStack",
            {stack, fbx_name_class(options_.clip_name, "AnimStack"), std::string()});
        FbxNode& p70 = st.add("Properties70");
        fbx_prop_time(p70, "LocalStart", 0);
        fbx_prop_time(p70, "LocalStop", stop_);
        fbx_prop_time(p70, "ReferenceStart", 0);
        fbx_prop_time(p70, "ReferenceStop", stop_);
        const std::int64_t layer = scene_.new_id();
        scene_.add_object("AnimationLayer",
                          {layer, fbx_name_class("BaseLayer", "AnimLayer"), std::string()});
        scene_.connect(layer, stack);

        const int n = rig_.joint_count();
        const std::size_t count = clip_.frames.size();
        std::vector<std::int64_t> times(count);
        for (std::size_t f = 0; f < count; ++f)
            times[f] = fbx_frame_time(static_cast<std::int64_t>(f), clip_.fps);
        std::vector<std::vector<std::array<double, 3>>> rotation_deg(n), translation(n);
        std::vector<EulerAngles> previous(n);  // Z, Y, X angles of the last frame, for unwrapping
        for (std::size_t f = 0; f < count; ++f) {
            const RigFrame& frame = clip_.frames[f];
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
            if (translates_[r])
                add_curve_node(layer, model_ids_[r], "T", "Lcl Translation", translation[r], times);
            add_curve_node(layer, model_ids_[r], "R", "Lcl Rotation", rotation_deg[r], times);
        }
    }

    const RigClip& clip_;
    const ExportRig& rig_;
    const FbxOptions& options_;
    std::vector<bool> translates_;  // #joints: translation curves written
    double scale_;                  // file units per metre
    std::int64_t stop_;             // the last frame's FBX time
    FbxScene scene_;
    std::vector<std::int64_t> model_ids_;
};

// Blender's FBX importer aims each bone along its local +Y, as long as the
// mean distance to its child bones, connects a child whose head lies at that
// tail, and then drops the child's translation animation (a connected bone
// cannot move). A joint with such a moving child gets its frame turned +90
// degrees about X, as the root joint's is, so its +Y points away from the
// child; world positions and the skin do not change.
constexpr double kConnectRelTolerance = 1e-4;  // Blender compares to 1e-6 relative

RigClip unconnected(RigClip clip) {
    const ExportRig& rig = clip.rig;
    for (int p = 0; p < rig.joint_count(); ++p) {
        double length = 0;
        int children = 0;
        for (int c = p + 1; c < rig.joint_count(); ++c)
            if (rig.parents[c] == p) {
                length += rig.rest_offset_m[c].norm();
                ++children;
            }
        if (children == 0) continue;
        const Vec3 tail = Vec3::UnitY() * (length / children);
        bool connects = false;
        for (int c = p + 1; c < rig.joint_count(); ++c)
            connects = connects ||
                       (rig.parents[c] == p && translation_animated(clip, c) &&
                        (rig.rest_offset_m[c] - tail).norm() <= kConnectRelTolerance * tail.norm());
        if (connects) turn_joint_frame(clip, p, axis_rotation(0, kPi / 2));
    }
    return clip;
}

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

Result<std::string> encode_fbx(const RigClip& clip, const FbxOptions& options) {
    REACHDB_TRY(options.validate());
    REACHDB_TRY(clip.validate());
    if (!options.with_root_joint)
        return encode_fbx_binary(Builder(unconnected(clip), options).build());
    REACHDB_ASSIGN_OR_RETURN(RigClip rooted, with_root_joint(clip));
    return encode_fbx_binary(Builder(unconnected(std::move(rooted)), options).build());
}

Status write_fbx(const std::filesystem::path& path, const RigClip& clip,
                 const FbxOptions& options) {
    REACHDB_ASSIGN_OR_RETURN(auto bytes, encode_fbx(clip, options));
    return write_file_atomic(path, bytes);
}

Result<std::string> encode_fbx(const Skeleton& skeleton, std::span<const Pose> frames, double fps,
                               const FbxOptions& options) {
    REACHDB_TRY(options.validate());
    REACHDB_ASSIGN_OR_RETURN(const RigClip clip,
                             humanoid_rig_clip(skeleton, frames, fps, options.with_mesh));
    return encode_fbx(clip, options);
}

Status write_fbx(const std::filesystem::path& path, const Skeleton& skeleton,
                 std::span<const Pose> frames, double fps, const FbxOptions& options) {
    REACHDB_ASSIGN_OR_RETURN(auto bytes, encode_fbx(skeleton, frames, fps, options));
    return write_file_atomic(path, bytes);
}

}  // namespace reachdb
