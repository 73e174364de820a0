#pragma once
// What every FBX 7.4 scene file holds around its objects: the header
// extension with the fixed file id the FBX SDK accepts, GlobalSettings
// (reachdb's Y-up right-handed axes, the unit scale, the time mode), the
// scene Document, Definitions counting the objects by type, the
// Connections and the Take. Objects are added by type; finish() assembles
// the top-level nodes in the order the FBX SDK and Blender write them.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/euler.hpp"
#include "core/math.hpp"
#include "exporters/fbx_binary.hpp"

namespace reachdb {

// FBX XYZ order (RotationOrder 0): R = Rz * Ry * Rx, X applied first. In
// core/euler.hpp's intrinsic notation that is the order Z, Y, X.
inline constexpr EulerOrder kFbxXyz = {2, 1, 0};

// "Name\x00\x01Class": how FBX 7 spells an object name with its class.
std::string fbx_name_class(std::string_view name, std::string_view cls);

// Properties70 entries: name, type, label, flags, then the values.
void fbx_prop(FbxNode& props70, std::string name, std::string type, std::string label,
              std::string flags, std::vector<FbxProperty> values = {});
void fbx_prop_int(FbxNode& p70, std::string name, std::int32_t v);
void fbx_prop_enum(FbxNode& p70, std::string name, std::int32_t v);
void fbx_prop_double(FbxNode& p70, std::string name, double v);
void fbx_prop_time(FbxNode& p70, std::string name, std::int64_t v);
void fbx_prop_string(FbxNode& p70, std::string name, std::string v);
void fbx_prop_vec3(FbxNode& p70, std::string name, const Vec3& v, bool animated);

// Column-major 4x4 (as FBX and Blender's matrix4_to_array store them), the
// translation given in metres and written in file units.
std::vector<double> fbx_matrix(const Eigen::Isometry3d& transform_m, double file_units_per_m);

// FBX Lcl Rotation in degrees (X, Y, Z), from the Z, Y, X angles of kFbxXyz.
Vec3 fbx_degrees(const EulerAngles& zyx_rad);

class FbxScene {
  public:
    // unit_scale_factor: centimetres per file unit (1 = cm files, 100 = m
    // files); stop_time: the animation's end in FBX ticks.
    FbxScene(std::string take_name, double fps, std::int64_t stop_time, double unit_scale_factor);

    std::int64_t new_id() { return next_id_++; }
    // Object-object, or object-property when `property` is given ("Lcl Rotation").
    void connect(std::int64_t child, std::int64_t parent, std::string property = {});
    // A new child of Objects, counted in Definitions under its type.
    FbxNode& add_object(const std::string& type, std::vector<FbxProperty> properties);

    // The file's top-level nodes; the scene is empty afterwards.
    std::vector<FbxNode> finish();

  private:
    struct Connection {
        std::int64_t child, parent;
        std::string property;  // empty: object-object
    };

    std::string take_name_;
    double fps_;
    std::int64_t stop_time_;
    double unit_scale_factor_;
    std::int64_t next_id_;
    std::int64_t document_id_;
    FbxNode objects_{"Objects", {}, {}};
    std::vector<Connection> connections_;
    std::vector<std::pair<std::string, std::int32_t>> counts_;  // Definitions, in first-use order
};

}  // namespace reachdb
