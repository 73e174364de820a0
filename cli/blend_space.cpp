#include "cli/blend_space.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>

#include "core/text.hpp"

namespace reachdb::cli {

namespace {
constexpr BlendAxis kAllAxes[] = {BlendAxis::kHeight, BlendAxis::kVelocity, BlendAxis::kGoalX,
                                  BlendAxis::kGoalY,  BlendAxis::kGoalZ,    BlendAxis::kDuration};
constexpr size_t kMaxBlendAxes = 3;
// The reach parameters a blend space can be split by (duration follows from them).
// cat() writes doubles with 6 significant digits, as names and messages show them.
constexpr BlendAxis kSplitAxes[] = {BlendAxis::kHeight, BlendAxis::kVelocity, BlendAxis::kGoalX,
                                    BlendAxis::kGoalY, BlendAxis::kGoalZ};

// The index of value among the sorted distinct values (within the tolerance).
size_t grid_index(const std::vector<double>& values, double v) {
    auto it = std::lower_bound(values.begin(), values.end(), v - kGridValueTolerance);
    return static_cast<size_t>(it - values.begin());
}

// The distinct values (within the tolerance) of v, ascending.
std::vector<double> distinct(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    std::vector<double> out;
    for (double x : v)
        if (out.empty() || x - out.back() > kGridValueTolerance) out.push_back(x);
    return out;
}

// Each motion's cell among the distinct values of the given parameters.
std::vector<std::vector<size_t>> cells(std::span<const BlendAxis> params,
                                       std::span<const db::MotionSummary> motions) {
    std::vector<std::vector<size_t>> out(motions.size());
    for (BlendAxis p : params) {
        std::vector<double> v;
        for (const auto& m : motions) v.push_back(axis_value(p, m));
        const std::vector<double> values = distinct(v);
        for (size_t i = 0; i < motions.size(); ++i) out[i].push_back(grid_index(values, v[i]));
    }
    return out;
}

std::string point_text(std::span<const BlendAxis> axes, const db::MotionSummary& m) {
    std::string out;
    for (BlendAxis a : axes)
        out += cat(out.empty() ? "" : ", ", axis_name(a), " ", axis_value(a, m));
    return out;
}

// Two triangles per cell of a 2-D grid, one for a cell missing one corner
// (a grid with holes, e.g. goals a sweep's workspace rejected), in clips'
// indices, counter-clockwise in the axes' plane.
std::vector<std::array<size_t, 3>> grid_triangles(const BlendSpaceLayout& layout,
                                                  std::span<const std::vector<double>> coords) {
    constexpr size_t kHole = SIZE_MAX;
    const size_t n0 = layout.axes[0].values.size(), n1 = layout.axes[1].values.size();
    std::vector<size_t> at(n0 * n1, kHole);
    for (size_t c = 0; c < coords.size(); ++c)
        at[grid_index(layout.axes[0].values, coords[c][0]) * n1 +
           grid_index(layout.axes[1].values, coords[c][1])] = c;
    std::vector<std::array<size_t, 3>> out;
    for (size_t i = 0; i + 1 < n0; ++i)
        for (size_t j = 0; j + 1 < n1; ++j) {
            const size_t corners[] = {at[i * n1 + j], at[(i + 1) * n1 + j],
                                      at[(i + 1) * n1 + j + 1], at[i * n1 + j + 1]};
            std::vector<size_t> present;
            for (size_t c : corners)
                if (c != kHole) present.push_back(c);
            if (present.size() == 4) {
                out.push_back({present[0], present[1], present[2]});
                out.push_back({present[0], present[2], present[3]});
            } else if (present.size() == 3) {
                out.push_back({present[0], present[1], present[2]});
            }
        }
    return out;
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
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        layout.axes.push_back({.axis = axes[a],
                               .min = v.empty() ? 0 : *lo,
                               .max = v.empty() ? 0 : *hi,
                               .values = distinct(std::move(v))});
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
    layout.evenly_spaced = even;
    layout.on_grid = even && !coordinates.empty() && combinations == coordinates.size() &&
                     seen.size() == combinations;
    return layout;
}

Result<std::vector<BlendSpace>> split_blend_spaces(std::span<const BlendAxis> axes,
                                                   std::span<const db::MotionSummary> motions) {
    const std::vector<std::vector<size_t>> point = cells(axes, motions);
    const bool shared = std::set(point.begin(), point.end()).size() < point.size();
    std::vector<BlendAxis> others;
    if (shared)
        for (BlendAxis p : kSplitAxes)
            if (std::find(axes.begin(), axes.end(), p) == axes.end()) others.push_back(p);
    // A space per combination of the others' values, in ascending order of them.
    const std::vector<std::vector<size_t>> group = cells(others, motions);
    std::map<std::vector<size_t>, std::vector<size_t>> members;
    for (size_t i = 0; i < motions.size(); ++i) members[group[i]].push_back(i);
    // Name a space by the other parameters that differ between spaces.
    std::vector<BlendAxis> named;
    for (size_t o = 0; o < others.size(); ++o)
        if (std::any_of(group.begin(), group.end(), [&](const auto& g) { return g[o] != 0; }))
            named.push_back(others[o]);

    std::vector<BlendSpace> spaces;
    for (const auto& [key, clips] : members) {
        BlendSpace space;
        space.clips = clips;
        const db::MotionSummary& first = motions[clips.front()];
        for (BlendAxis p : named) space.fixed.emplace_back(p, axis_value(p, first));
        space.name = named.empty() ? "all" : "";
        for (const auto& [p, v] : space.fixed)
            space.name += cat(space.name.empty() ? "" : " ", axis_name(p), "=", v);
        std::map<std::vector<size_t>, size_t> seen;
        for (size_t c : clips) {
            const auto [it, fresh] = seen.emplace(point[c], c);
            if (!fresh)
                return Error{
                    cat("--blend-space: motions ", motions[it->second].id, " and ", motions[c].id,
                        " sit on the same point (", point_text(axes, motions[c]),
                        ") with the same other parameters: an engine blend space takes one "
                        "clip per point; select one of them (--ids, filters)")};
        }
        std::vector<std::vector<double>>& coords = space.coordinates;
        for (size_t c : clips) {
            coords.emplace_back();
            for (BlendAxis a : axes) coords.back().push_back(axis_value(a, motions[c]));
            space.mean_duration_s += motions[c].duration_s / static_cast<double>(clips.size());
        }
        space.layout = blend_space_layout(axes, coords);
        for (const BlendAxisLayout& a : space.layout.axes)
            if (a.values.size() < 2)
                return Error{cat("--blend-space: axis '", axis_name(a.axis),
                                 "' has the single value ", a.min, " ", axis_unit(a.axis),
                                 " in blend space '", space.name, "' (", clips.size(),
                                 clips.size() == 1 ? " clip" : " clips",
                                 "): an engine axis needs two values or more; drop the axis or "
                                 "select more motions")};
        if (axes.size() == 2 && space.layout.evenly_spaced)
            space.triangles = grid_triangles(space.layout, coords);
        spaces.push_back(std::move(space));
    }
    return spaces;
}

}  // namespace reachdb::cli
