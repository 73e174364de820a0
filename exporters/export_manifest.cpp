#include "exporters/export_manifest.hpp"

#include <cmath>

namespace reachdb {

namespace {

using json = nlohmann::ordered_json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json text_or_null(const std::string& s) { return s.empty() ? json(nullptr) : json(s); }

json metrics_json(const MotionMetrics& mm) {
    return {{"hand_position_error_m", number(mm.hand_position_error_m)},
            {"hand_rotation_error_rad", number(mm.hand_rotation_error_rad)},
            {"min_clearance_m", number(mm.min_clearance_m)},
            {"max_foot_slide_m", number(mm.max_foot_slide_m)},
            {"limit_violation_rad", number(mm.limit_violation_rad)},
            {"com_margin_m", number(mm.com_margin_m)},
            {"jerk_mps3", number(mm.jerk_mps3)},
            {"path_straightness", number(mm.path_straightness)}};
}

json clip_json(const ManifestClip& m) {
    json c;
    c["file"] = m.file;
    c["motion_id"] = m.motion_id;
    c["source"] = m.source;
    c["model"] = m.model ? json{{"id", m.model->id}, {"name", m.model->name}} : json(nullptr);
    c["sweep_id"] = m.sweep_id ? json(*m.sweep_id) : json(nullptr);
    c["seed"] = m.seed ? json(*m.seed) : json(nullptr);
    c["height_m"] = number(m.height_m);
    c["velocity_mps"] = number(m.velocity_mps);
    c["goal"] = {
        {"position_m", {number(m.goal_ws.x()), number(m.goal_ws.y()), number(m.goal_ws.z())}},
        {"rotation_wxyz",
         {number(m.goal_rot.w()), number(m.goal_rot.x()), number(m.goal_rot.y()),
          number(m.goal_rot.z())}}};
    c["duration_s"] = number(m.duration_s);
    c["fps"] = m.fps;
    c["frame_count"] = m.frame_count;
    c["units"] = m.units;
    c["axes"] = m.axes_unknown ? json(nullptr) : world_axes_json();
    c["skeleton"] = {{"joint_count", m.skeleton.joint_count},
                     {"joint_names", m.skeleton.joint_names}};
    c["metrics"] = metrics_json(m.metrics);
    c["import_settings"] = text_or_null(m.import_settings);
    if (!m.blend_coordinates.empty()) {
        c["blend_space"] = m.blend_space;
        c["blend_coordinates"] = m.blend_coordinates;
    }
    return c;
}

}  // namespace

json world_axes_json() {
    return {{"up", "+Y"}, {"forward", "+Z"}, {"left", "+X"}, {"handedness", "right"}};
}

json character_json(const ManifestCharacter& c) {
    json joints = json::object();
    for (const auto& [joint, bone] : c.joints) joints[joint] = text_or_null(bone);
    return {{"file", c.file},
            {"sha256", c.sha256},
            {"mapping_file", text_or_null(c.mapping_file)},
            {"convention", c.convention},
            {"reach_point", c.reach_point},
            {"height_m", c.height_m},
            {"joints", std::move(joints)}};
}

json manifest_json(const ExportManifest& m) {
    json out;
    out["format"] = "reachdb-export";
    out["version"] = kManifestVersion;
    out["created_at"] = m.created_at;
    out["library"] = m.library;
    out["clip_format"] = m.clip_format;
    out["preset"] = text_or_null(m.preset);
    out["preset_note"] = text_or_null(m.preset_note);
    out["units"] = m.units;
    out["axes"] = world_axes_json();
    out["fps"] = m.fps ? json(*m.fps) : json(nullptr);
    json clips = json::array();
    for (const ManifestClip& c : m.clips) clips.push_back(clip_json(c));
    out["clips"] = std::move(clips);
    json skipped = json::array();
    for (const ManifestSkipped& s : m.skipped)
        skipped.push_back({{"motion_id", s.motion_id}, {"source", s.source}, {"reason", s.reason}});
    out["skipped"] = std::move(skipped);
    json sweeps = json::array();
    for (const ManifestSweep& s : m.sweeps) {
        json config = json::parse(s.config_json, nullptr, false);
        if (config.is_discarded()) config = s.config_json;
        sweeps.push_back(
            {{"id", s.id}, {"name", s.name}, {"description", s.description}, {"config", config}});
    }
    out["sweeps"] = std::move(sweeps);
    if (!m.blend_space.is_null()) out["blend_space"] = m.blend_space;
    if (m.character) out["character"] = character_json(*m.character);
    return out;
}

}  // namespace reachdb
