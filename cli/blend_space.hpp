#pragma once
// Blend-space layout of an export (`reachdb export --blend-space`): one to
// three motion parameters as axes, their ranges, whether the clips sit on a
// full grid of them (and its divisions), and each clip's coordinates; plus
// a note per engine on building the blend space from the manifest.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "db/query.hpp"

namespace reachdb::cli {

enum class BlendAxis { kHeight, kVelocity, kGoalX, kGoalY, kGoalZ, kDuration };
std::string_view axis_name(BlendAxis axis);  // as on the command line: "goal.y"
std::string_view axis_unit(BlendAxis axis);  // "m", "m/s", "s"
// The parameter of a motion the axis stands for (NaN when unknown, e.g. imported clips).
double axis_value(BlendAxis axis, const db::MotionSummary& motion);

// "height,goal.y": one to three distinct names among height, velocity,
// goal.x, goal.y, goal.z, duration; errors name the bad one.
Result<std::vector<BlendAxis>> parse_blend_axes(std::string_view list);

// Values closer than this count as one grid value: sweep grids store
// parameters as REALs computed from start + i * step, exact to far better.
inline constexpr double kGridValueTolerance = 1e-6;

struct BlendAxisLayout {
    BlendAxis axis = BlendAxis::kHeight;
    double min = 0, max = 0;
    std::vector<double> values;  // distinct values, ascending
};

struct BlendSpaceLayout {
    std::vector<BlendAxisLayout> axes;
    // Every combination of the axes' distinct values is exactly one clip,
    // and each axis's values are evenly spaced.
    bool on_grid = false;
};

// coordinates: #clips by #axes, finite.
BlendSpaceLayout blend_space_layout(std::span<const BlendAxis> axes,
                                    std::span<const std::vector<double>> coordinates);

// The manifest's "blend_space" object (docs/export.md, schemas/export-manifest.schema.json).
nlohmann::ordered_json blend_space_json(const BlendSpaceLayout& layout);

}  // namespace reachdb::cli
