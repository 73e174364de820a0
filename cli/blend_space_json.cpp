#include "cli/blend_space_json.hpp"

#include "core/text.hpp"

namespace reachdb::cli {

namespace {

using json = nlohmann::ordered_json;

json axes_json(const BlendSpaceLayout& layout) {
    json axes = json::array();
    for (const auto& a : layout.axes) {
        json o;
        o["name"] = axis_name(a.axis);
        o["unit"] = axis_unit(a.axis);
        o["min"] = a.min;
        o["max"] = a.max;
        o["distinct_values"] = a.values.size();
        // Divisions are segments between grid values (Unreal's "Grid Divisions").
        o["grid_divisions"] = layout.on_grid ? json(a.values.size() - 1) : json(nullptr);
        o["values"] = layout.on_grid ? json(a.values) : json(nullptr);
        axes.push_back(std::move(o));
    }
    return axes;
}

// How to build one blend space in each engine, and how each engine keeps
// clips of different lengths in phase (sources: docs/export.md).
json engine_notes(size_t axis_count) {
    json engines;
    if (axis_count == 1) {
        engines["unity"] =
            "Animator: a Blend Tree per blend space, Blend Type 1D; uncheck Automate Thresholds; "
            "one Motion per clip with Threshold = its coordinate. Children play on normalised "
            "time, so clips of different lengths stay in phase";
        engines["unreal"] =
            "A Blend Space 1D per blend space on the clips' Skeleton: Minimum/Maximum Axis Value = "
            "axes[0].min/max, Grid Divisions = grid_divisions (on a grid); each clip at its "
            "coordinate. Samples play in sync (normalised by length); Sync Groups sync it with "
            "other nodes";
        engines["godot"] =
            "AnimationTree: an AnimationNodeBlendSpace1D per blend space, set max_space before "
            "min_space (= axes[0].max, min), snap = (max-min)/grid_divisions; add_blend_point(an "
            "AnimationNodeAnimation per clip, its coordinate); scripts/godot builds it. Godot 3 "
            "plays every clip at the same absolute time: export with --normalize-time";
        return engines;
    }
    const bool three = axis_count == 3;
    engines["unity"] = cat(
        "Animator: a Blend Tree per blend space, Blend Type 2D Freeform Cartesian (parameters "
        "that are not directions), axes[0] as X and axes[1] as Y; one Motion per clip at Pos X/Pos "
        "Y = its coordinates",
        three ? "; for axes[2], a 1D tree over its values holding one 2D tree each" : "",
        ". Children play on normalised time, so clips of different lengths stay in phase");
    engines["unreal"] =
        cat("A Blend Space per blend space on the clips' Skeleton: Horizontal Axis = axes[0], "
            "Vertical Axis = axes[1], Minimum/Maximum Axis Value = min/max, Grid Divisions = "
            "grid_divisions (on a grid); each clip at its coordinates",
            three ? "; for axes[2], one Blend Space per its values, blended in the Anim Graph" : "",
            ". Samples play in sync (normalised by length); Sync Groups sync it with other nodes");
    engines["godot"] =
        cat("AnimationTree: an AnimationNodeBlendSpace2D per blend space with auto_triangles off, "
            "max_space set before min_space (= (axes[0].max, axes[1].max), then the mins), snap = "
            "(max-min)/grid_divisions; add_blend_point(an AnimationNodeAnimation per clip, "
            "Vector2(its coordinates)), then add_triangle for each of triangles",
            three ? "; for axes[2], one BlendSpace2D per its values inside an "
                    "AnimationNodeBlendSpace1D"
                  : "",
            "; scripts/godot builds it. Godot 3 plays every clip at the same absolute time: export "
            "with --normalize-time");
    return engines;
}

}  // namespace

json blend_space_json(std::span<const BlendAxis> axes, std::span<const BlendSpace> spaces,
                      std::span<const std::string> clip_files, bool time_normalized) {
    json names = json::array(), split_by = json::array();
    for (BlendAxis a : axes) names.push_back(axis_name(a));
    if (!spaces.empty())
        for (const auto& [p, v] : spaces.front().fixed) split_by.push_back(axis_name(p));
    json list = json::array();
    for (const BlendSpace& s : spaces) {
        json o;
        o["name"] = s.name;
        json fixed = json::object();
        for (const auto& [p, v] : s.fixed) fixed[std::string(axis_name(p))] = v;
        o["fixed"] = std::move(fixed);
        o["axes"] = axes_json(s.layout);
        o["on_grid"] = s.layout.on_grid;
        json clips = json::array();
        for (size_t c : s.clips) clips.push_back(clip_files[c]);
        o["clips"] = std::move(clips);
        o["coordinates"] = s.coordinates;
        o["triangles"] = s.triangles.empty() ? json(nullptr) : json(s.triangles);
        o["duration_s"] = time_normalized ? json(s.mean_duration_s) : json(nullptr);
        list.push_back(std::move(o));
    }
    json out;
    out["axes"] = std::move(names);
    out["split_by"] = std::move(split_by);
    out["time_normalized"] = time_normalized;
    out["engines"] = engine_notes(axes.size());
    out["spaces"] = std::move(list);
    return out;
}

}  // namespace reachdb::cli
