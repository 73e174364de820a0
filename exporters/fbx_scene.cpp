#include "exporters/fbx_scene.hpp"

#include <algorithm>
#include <cmath>

#include "core/text.hpp"

namespace reachdb {

namespace {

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
// Fixed FileId and CreationTime: the FBX SDK checks FileId against the
// creation time, and these two are a pair it accepts (encode_bin.py).
constexpr unsigned char kFileId[16] = {0x28, 0xb3, 0x2a, 0xeb, 0xb6, 0x24, 0xcc, 0xc2,
                                       0xbf, 0xc8, 0xb0, 0x2a, 0xa9, 0x2b, 0xfc, 0xf1};
constexpr const char* kCreationTime = "1970-01-01 10:00:00:000";

std::string creator() { return cat("reachdb ", REACHDB_VERSION); }

// The standard rate's TimeMode, or the custom mode; file_fps is the rate as written.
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
        ext.add("SceneInfo", {fbx_name_class("GlobalInfo", "SceneInfo"), std::string("UserData")});
    info.add("Type", {std::string("UserData")});
    info.add("Version", {std::int32_t{100}});
    FbxNode& meta = info.add("MetaData");
    meta.add("Version", {std::int32_t{100}});
    for (const char* field : {"Title", "Subject", "Author", "Keywords", "Revision", "Comment"})
        meta.add(field, {std::string()});
    FbxNode& p70 = info.add("Properties70");
    for (const char* stamp_name : {"Original", "LastSaved"}) {
        const std::string s = stamp_name;
        fbx_prop(p70, s, "Compound", "", "");
        fbx_prop_string(p70, s + "|ApplicationVendor", "reachdb");
        fbx_prop_string(p70, s + "|ApplicationName", "reachdb");
        fbx_prop_string(p70, s + "|ApplicationVersion", REACHDB_VERSION);
        fbx_prop(p70, s + "|DateTime_GMT", "DateTime", "", "",
                 {std::string("01/01/1970 00:00:00.000")});
    }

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
    fbx_prop_int(p70, "UpAxis", 1);
    fbx_prop_int(p70, "UpAxisSign", 1);
    fbx_prop_int(p70, "FrontAxis", 2);
    fbx_prop_int(p70, "FrontAxisSign", 1);
    fbx_prop_int(p70, "CoordAxis", 0);
    fbx_prop_int(p70, "CoordAxisSign", 1);
    fbx_prop_int(p70, "OriginalUpAxis", 1);
    fbx_prop_int(p70, "OriginalUpAxisSign", 1);
    fbx_prop_double(p70, "UnitScaleFactor", unit_scale_factor);
    fbx_prop_double(p70, "OriginalUnitScaleFactor", unit_scale_factor);
    fbx_prop(p70, "AmbientColor", "ColorRGB", "Color", "", {0.0, 0.0, 0.0});
    fbx_prop_string(p70, "DefaultCamera", "Producer Perspective");
    double file_fps = fps;
    fbx_prop_enum(p70, "TimeMode", time_mode(fps, file_fps));
    fbx_prop_time(p70, "TimeSpanStart", 0);
    fbx_prop_time(p70, "TimeSpanStop", stop_time);
    fbx_prop_double(p70, "CustomFrameRate", file_fps);
}

}  // namespace

std::string fbx_name_class(std::string_view name, std::string_view cls) {
    std::string s(name);
    s.push_back('\0');
    s.push_back('\x01');
    s.append(cls);
    return s;
}

void fbx_prop(FbxNode& props70, std::string name, std::string type, std::string label,
              std::string flags, std::vector<FbxProperty> values) {
    std::vector<FbxProperty> p{std::move(name), std::move(type), std::move(label),
                               std::move(flags)};
    for (auto& v : values) p.push_back(std::move(v));
    props70.add("P", std::move(p));
}
void fbx_prop_int(FbxNode& p70, std::string name, std::int32_t v) {
    fbx_prop(p70, std::move(name), "int", "Integer", "", {v});
}
void fbx_prop_enum(FbxNode& p70, std::string name, std::int32_t v) {
    fbx_prop(p70, std::move(name), "enum", "", "", {v});
}
void fbx_prop_double(FbxNode& p70, std::string name, double v) {
    fbx_prop(p70, std::move(name), "double", "Number", "", {v});
}
void fbx_prop_time(FbxNode& p70, std::string name, std::int64_t v) {
    fbx_prop(p70, std::move(name), "KTime", "Time", "", {v});
}
void fbx_prop_string(FbxNode& p70, std::string name, std::string v) {
    fbx_prop(p70, std::move(name), "KString", "", "", {std::move(v)});
}
void fbx_prop_vec3(FbxNode& p70, std::string name, const Vec3& v, bool animated) {
    std::string type = name;  // "Lcl Translation" is its own type name
    fbx_prop(p70, std::move(name), std::move(type), "", animated ? "A+" : "A",
             {v.x(), v.y(), v.z()});
}

std::vector<double> fbx_matrix(const Eigen::Isometry3d& transform_m, double file_units_per_m) {
    Eigen::Matrix4d m = transform_m.matrix();
    m.block<3, 1>(0, 3) *= file_units_per_m;
    return std::vector<double>(m.data(), m.data() + 16);
}

Vec3 fbx_degrees(const EulerAngles& zyx_rad) {
    return Vec3(rad_to_deg(zyx_rad[2]), rad_to_deg(zyx_rad[1]), rad_to_deg(zyx_rad[0]));
}

FbxScene::FbxScene(std::string take_name, double fps, std::int64_t stop_time,
                   double unit_scale_factor)
    : take_name_(std::move(take_name)),
      fps_(fps),
      stop_time_(stop_time),
      unit_scale_factor_(unit_scale_factor),
      next_id_(kFirstId),
      document_id_(new_id()) {}

void FbxScene::connect(std::int64_t child, std::int64_t parent, std::string property) {
    connections_.push_back({child, parent, std::move(property)});
}

FbxNode& FbxScene::add_object(const std::string& type, std::vector<FbxProperty> properties) {
    auto count = std::find_if(counts_.begin(), counts_.end(),
                              [&](const auto& c) { return c.first == type; });
    if (count == counts_.end())
        counts_.emplace_back(type, 1);
    else
        ++count->second;
    return objects_.add(type, std::move(properties));
}

std::vector<FbxNode> FbxScene::finish() {
    std::vector<FbxNode> doc;
    add_header(doc);
    add_global_settings(doc, unit_scale_factor_, fps_, stop_time_);

    FbxNode& docs = doc.emplace_back(FbxNode{"Documents", {}, {}});
    docs.add("Count", {std::int32_t{1}});
    FbxNode& d = docs.add("Document", {document_id_, std::string("Scene"), std::string("Scene")});
    FbxNode& p70 = d.add("Properties70");
    fbx_prop(p70, "SourceObject", "object", "", "");
    fbx_prop_string(p70, "ActiveAnimStackName", take_name_);
    d.add("RootNode", {std::int64_t{0}});
    doc.push_back(FbxNode{"References", {}, {}});

    FbxNode& defs = doc.emplace_back(FbxNode{"Definitions", {}, {}});
    defs.add("Version", {std::int32_t{100}});
    std::int32_t total = 0;
    for (const auto& [type, count] : counts_) total += count;
    defs.add("Count", {total + 1});
    defs.add("ObjectType", {std::string("GlobalSettings")}).add("Count", {std::int32_t{1}});
    for (const auto& [type, count] : counts_) defs.add("ObjectType", {type}).add("Count", {count});

    doc.push_back(std::move(objects_));
    FbxNode& connections = doc.emplace_back(FbxNode{"Connections", {}, {}});
    for (const Connection& c : connections_) {
        if (c.property.empty())
            connections.add("C", {std::string("OO"), c.child, c.parent});
        else
            connections.add("C", {std::string("OP"), c.child, c.parent, c.property});
    }
    FbxNode& takes = doc.emplace_back(FbxNode{"Takes", {}, {}});
    takes.add("Current", {std::string()});
    FbxNode& take = takes.add("Take", {take_name_});
    take.add("FileName", {take_name_ + ".tak"});
    take.add("LocalTime", {std::int64_t{0}, stop_time_});
    take.add("ReferenceTime", {std::int64_t{0}, stop_time_});

    objects_ = FbxNode{"Objects", {}, {}};
    connections_.clear();
    counts_.clear();
    return doc;
}

}  // namespace reachdb
