#include "cli/blend_space.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/text.hpp"

namespace reachdb::cli {

namespace {
constexpr BlendAxis kAllAxes[] = {BlendAxis::kHeight, BlendAxis::kVelocity, BlendAxis::kGoalX,
                                  BlendAxis::kGoalY,  BlendAxis::kGoalZ,    BlendAxis::kDuration};
constexpr size_t kMaxBlendAxes = 3;

// The index of value among the sorted distinct values (within the tolerance).
size_t grid_index(const std::vector<double>& values, double v) {
    auto it = std::lower_bound(values.begin(), values.end(), v - kGridValueTolerance);
    return static_cast<size_t>(it - values.begin());
}
}  // namespace

std::string_view axis_name(BlendAxis axis) {
    switch (axis) {
        case BlendAxis::kHeight:
            return "height";
        case BlendAxis::kVelocity:
            return "velocity";
        case BlendAxis::kGoalX:
            return "goal.x";
        case BlendAxis::kGoalY:
            return "goal.y";
        case BlendAxis::kGoalZ:
            return "goal.z";
        case BlendAxis::kDuration:
            return "duration";
    }
    return "";
}

std::string_view axis_unit(BlendAxis axis) {
    switch (axis) {
        case BlendAxis::kVelocity:
            return "m/s";
        case BlendAxis::kDuration:
            return "s";
        default:
            return "m";
    }
}

double axis_value(BlendAxis axis, const db::MotionSummary& m) {
    switch (axis) {
        case BlendAxis::kHeight:
            return m.height_m;
        case BlendAxis::kVelocity:
            return m.velocity_mps;
        case BlendAxis::kGoalX:
            return m.goal_ws.x();
        case BlendAxis::kGoalY:
            return m.goal_ws.y();
        case BlendAxis::kGoalZ:
            return m.goal_ws.z();
        case BlendAxis::kDuration:
            return m.duration_s;
    }
    return NAN;
}

Result<std::vector<BlendAxis>> parse_blend_axes(std::string_view list) {
    std::vector<BlendAxis> axes;
    size_t start = 0;
    while (start <= list.size()) {
        const size_t comma = std::min(list.find(',', start), list.size());
        const std::string_view name = list.substr(start, comma - start);
        const auto* found = std::find_if(std::begin(kAllAxes), std::end(kAllAxes),
                                         [&](BlendAxis a) { return axis_name(a) == name; });
        if (found == std::end(kAllAxes))
            return Error{cat("--blend-space: unknown axis '", name,
                             "': valid are height, velocity, goal.x, goal.y, goal.z, duration")};
        if (std::find(axes.begin(), axes.end(), *found) != axes.end())
            return Error{cat("--blend-space: axis '", name, "' given twice")};
        axes.push_back(*found);
        start = comma + 1;
    }
    if (axes.size() > kMaxBlendAxes)
        return Error{
            cat("--blend-space '", list, "' has ", axes.size(), " axes: valid are 1 to 3")};
    return axes;
}

BlendSpaceLayout blend_space_layout(std::span<const BlendAxis> axes,
                                    std::span<const std::vector<double>> coordinates) {
    BlendSpaceLayout layout;
    for (size_t a = 0; a < axes.size(); ++a) {
        std::vector<double> v;
        for (const auto& c : coordinates) v.push_back(c[a]);
        std::sort(v.begin(), v.end());
        BlendAxisLayout axis{.axis = axes[a],
                             .min = v.empty() ? 0 : v.front(),
                             .max = v.empty() ? 0 : v.back(),
                             .values = {}};
        for (double x : v)
            if (axis.values.empty() || x - axis.values.back() > kGridValueTolerance)
                axis.values.push_back(x);
        layout.axes.push_back(std::move(axis));
    }
    // A grid: as many clips as combinations, and no combination twice.
    size_t combinations = 1;
    for (const auto& a : layout.axes) combinations *= a.values.size();
    std::set<std::vector<size_t>> seen;
    for (const auto& c : coordinates) {
        std::vector<size_t> cell;
        for (size_t a = 0; a < layout.axes.size(); ++a)
            cell.push_back(grid_index(layout.axes[a].values, c[a]));
        seen.insert(cell);
    }
    // Evenly spaced, as engine grids are (Unreal's Grid Divisions split the range equally).
    bool even = true;
    for (const auto& a : layout.axes)
        for (size_t i = 1; i + 1 < a.values.size(); ++i)
            if (std::abs((a.values[i + 1] - a.values[i]) - (a.values[1] - a.values[0])) >
                kGridValueTolerance)
                even = false;
    layout.on_grid = even && !coordinates.empty() && combinations == coordinates.size() &&
                     seen.size() == combinations;
    return layout;
}

nlohmann::ordered_json blend_space_json(const BlendSpaceLayout& layout) {
    using json = nlohmann::ordered_json;
    json axes = json::array();
    std::string names;
    for (const auto& a : layout.axes) {
        json o;
        o["name"] = axis_name(a.axis);
        o["unit"] = axis_unit(a.axis);
        o["min"] = a.min;
        o["max"] = a.max;
        o["distinct_values"] = a.values.size();
        // Divisions are segments between grid values (Unreal's "Grid Divisions").
        if (layout.on_grid) {
            o["grid_divisions"] = a.values.size() > 1 ? a.values.size() - 1 : 1;
            o["values"] = a.values;
        } else {
            o["grid_divisions"] = nullptr;
            o["values"] = nullptr;
        }
        axes.push_back(std::move(o));
        names += cat(names.empty() ? "" : ", ", axis_name(a.axis));
    }
    const size_t n = layout.axes.size();
    json engines;
    if (n == 1) {
        engines["unity"] =
            cat("Animator: Create Blend Tree, Blend Type 1D, Parameter '", names,
                "'; uncheck Automate Thresholds; add one Motion per clip with Threshold = "
                "its blend_coordinates[0]");
        engines["unreal"] =
            cat("Create a Blend Space 1D on the clips' Skeleton; Horizontal Axis '", names,
                "', Minimum/Maximum Axis Value = axes[0].min/max, Grid Divisions = "
                "axes[0].grid_divisions (if on_grid); drop each clip at its blend_coordinates");
        engines["godot"] =
            cat("AnimationTree root AnimationNodeBlendSpace1D: min_space/max_space = "
                "axes[0].min/max, snap = (max-min)/grid_divisions; add_blend_point(animation "
                "node of each clip, blend_coordinates[0])");
    } else {
        engines["unity"] = cat(
            "Animator: Create Blend Tree, Blend Type 2D Freeform Cartesian, Parameters '", names,
            "' (x, y); add one Motion per clip with Pos X/Pos Y = its "
            "blend_coordinates; Freeform Cartesian suits parameters that are not directions",
            n == 3 ? "; for the third axis, nest one 2D tree per axes[2].values in a 1D tree" : "");
        engines["unreal"] =
            cat("Create a Blend Space on the clips' Skeleton; Horizontal Axis = axes[0], "
                "Vertical Axis = axes[1] with Minimum/Maximum Axis Value = min/max and Grid "
                "Divisions = grid_divisions (if on_grid); place each clip at its blend_coordinates",
                n == 3 ? "; a third axis needs one Blend Space per axes[2].values, blended in the "
                         "Anim Graph"
                       : "");
        engines["godot"] =
            cat("AnimationTree root AnimationNodeBlendSpace2D: min_space/max_space = (axes[0].min, "
                "axes[1].min)/(axes[0].max, axes[1].max), snap = (max-min)/grid_divisions; "
                "add_blend_point(animation node of each clip, Vector2(blend_coordinates))",
                n == 3 ? "; a third axis needs one BlendSpace2D per axes[2].values inside an "
                         "AnimationNodeBlendSpace1D"
                       : "");
    }
    json out;
    out["axes"] = std::move(axes);
    out["on_grid"] = layout.on_grid;
    out["engines"] = std::move(engines);
    return out;
}

}  // namespace reachdb::cli
