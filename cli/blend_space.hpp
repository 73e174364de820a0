#pragma once
// Blend spaces of an export (`reachdb export --blend-space`): one to three
// motion parameters as axes; the clips split into one blend space per
// combination of the other parameters when they would otherwise share
// points (an engine blend space takes one clip per point); each space's
// ranges, whether its clips sit on a full grid (and its divisions), and the
// triangulation of a 2-D grid (docs/export.md, "Blend spaces").
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <utility>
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
    bool evenly_spaced = false;  // each axis's values, whether or not every combination is a clip
};

// coordinates: #clips by #axes, finite.
BlendSpaceLayout blend_space_layout(std::span<const BlendAxis> axes,
                                    std::span<const std::vector<double>> coordinates);

struct BlendSpace {
    std::string name;  // "all", or the other parameters it holds: "goal.x=-0.5 goal.y=0.9"
    std::vector<std::pair<BlendAxis, double>> fixed;  // those parameters and their values
    BlendSpaceLayout layout;
    std::vector<size_t> clips;                     // indices into the motions given, one per point
    std::vector<std::vector<double>> coordinates;  // of each clip, in the order of the axes
    // Two evenly spaced axes: two triangles per grid cell (one where a corner
    // is missing), indices into clips; engines' own triangulation of a grid
    // makes zero-area triangles.
    std::vector<std::array<size_t, 3>> triangles;
    double mean_duration_s = 0;  // of its clips: the time-normalised duration
};

// The blend spaces of motions whose axis values are all finite: one space
// of all of them when no two share a point, else one per combination of
// the parameters that are not axes (height, velocity, goal.x, goal.y,
// goal.z). Refused (kInvalidInput, one line) when two motions still share a
// point, or an axis of a space has a single value (engines need min < max).
Result<std::vector<BlendSpace>> split_blend_spaces(std::span<const BlendAxis> axes,
                                                   std::span<const db::MotionSummary> motions);

}  // namespace reachdb::cli
