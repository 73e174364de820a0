#include "cli/motion_output.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

#include "cli/json_text.hpp"
#include "db/motion_columns.hpp"

namespace reachdb::cli {

namespace {

// One value: not set, an integer column (ids, counts, seeds: printed exactly,
// also above 2^53), or a real (NaN also means not set).
using Cell = std::variant<std::monostate, int64_t, double>;

// Every column of a summary, in output order. The metrics follow the
// parameters, from db/motion_columns.hpp.
struct Column {
    std::string_view name;
    std::function<Cell(const db::MotionSummary&)> get;
    int precision;  // digits after the point in the table (reals)
};

Cell opt(const std::optional<int64_t>& v) { return v ? Cell(*v) : Cell(); }

const std::vector<Column>& columns() {
    static const std::vector<Column> c = [] {
        std::vector<Column> out = {
            {"height_m", [](const db::MotionSummary& r) { return r.height_m; }, 3},
            {"velocity_mps", [](const db::MotionSummary& r) { return r.velocity_mps; }, 3},
            {"goal_x", [](const db::MotionSummary& r) { return r.goal_ws.x(); }, 3},
            {"goal_y", [](const db::MotionSummary& r) { return r.goal_ws.y(); }, 3},
            {"goal_z", [](const db::MotionSummary& r) { return r.goal_ws.z(); }, 3},
            {"goal_qw", [](const db::MotionSummary& r) { return r.goal_rot.w(); }, 3},
            {"goal_qx", [](const db::MotionSummary& r) { return r.goal_rot.x(); }, 3},
            {"goal_qy", [](const db::MotionSummary& r) { return r.goal_rot.y(); }, 3},
            {"goal_qz", [](const db::MotionSummary& r) { return r.goal_rot.z(); }, 3},
            {"duration_s", [](const db::MotionSummary& r) { return r.duration_s; }, 3},
            {"fps", [](const db::MotionSummary& r) { return r.fps; }, 1},
            {"frames", [](const db::MotionSummary& r) { return Cell(r.frame_count); }, 0},
            {"model_id", [](const db::MotionSummary& r) { return opt(r.model_id); }, 0},
            {"sweep_id", [](const db::MotionSummary& r) { return opt(r.sweep_id); }, 0},
            {"seed", [](const db::MotionSummary& r) { return opt(r.seed); }, 0},
        };
        for (const db::MetricColumn& m : db::kMetricColumns)
            out.push_back(
                {m.output_name,
                 [field = m.field](const db::MotionSummary& r) { return r.metrics.*field; },
                 m.output_digits});
        return out;
    }();
    return c;
}

const Column kDistance = {"distance_m",
                          [](const db::MotionSummary& r) { return r.goal_distance_m; }, 4};

// The table shows the columns a reader scans for; CSV and JSON show all.
constexpr const char* kTableColumns[] = {"height_m",    "velocity_mps", "goal_x", "goal_y",
                                         "goal_z",      "duration_s",   "frames", "goal_error_m",
                                         "clearance_m", "jerk_mps3"};

bool is_set(const Cell& c) {
    const double* real = std::get_if<double>(&c);
    return !std::holds_alternative<std::monostate>(c) && !(real && std::isnan(*real));
}

// Integers as they are, reals round-tripping; "" when not set.
std::string exact(const Cell& c) {
    if (!is_set(c)) return "";
    if (const int64_t* i = std::get_if<int64_t>(&c)) return std::to_string(*i);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", std::get<double>(c));
    return buf;
}

std::string fixed(const Cell& c, int precision) {
    if (!is_set(c)) return "-";
    if (const int64_t* i = std::get_if<int64_t>(&c)) return std::to_string(*i);
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", precision, std::get<double>(c));
    return buf;
}

}  // namespace

void write_motions(std::ostream& out, std::span<const db::MotionSummary> rows, MotionOutput format,
                   bool with_distance) {
    std::vector<Column> cols = columns();
    if (with_distance) cols.push_back(kDistance);
    switch (format) {
        case MotionOutput::kIds:
            for (const auto& r : rows) out << r.id << '\n';
            return;
        case MotionOutput::kCsv:
            out << "id,source,hand,skeleton_id,created_at";
            for (const auto& c : cols) out << ',' << c.name;
            out << '\n';
            for (const auto& r : rows) {
                out << r.id << ',' << source_name(r.source) << ',' << hand_name(r.hand) << ','
                    << r.skeleton_id << ',' << r.created_at;
                for (const auto& c : cols) out << ',' << exact(c.get(r));
                out << '\n';
            }
            return;
        case MotionOutput::kJson: {
            nlohmann::ordered_json array = nlohmann::ordered_json::array();
            for (const auto& r : rows) {
                nlohmann::ordered_json o;
                o["id"] = r.id;
                o["source"] = std::string(source_name(r.source));
                o["hand"] = std::string(hand_name(r.hand));
                o["skeleton_id"] = r.skeleton_id;
                o["created_at"] = r.created_at;
                for (const auto& c : cols) {
                    const Cell v = c.get(r);
                    auto& field = o[std::string(c.name)];
                    if (!is_set(v))
                        field = nullptr;
                    else if (const int64_t* i = std::get_if<int64_t>(&v))
                        field = *i;
                    else
                        field = std::get<double>(v);
                }
                array.push_back(std::move(o));
            }
            out << json_text(array) << '\n';
            return;
        }
        case MotionOutput::kTable: {
            std::vector<Column> shown;
            for (const char* name : kTableColumns)
                for (const auto& c : cols)
                    if (std::string(c.name) == name) shown.push_back(c);
            if (with_distance) shown.push_back(kDistance);
            std::vector<std::vector<std::string>> cells;
            std::vector<std::string> header = {"id", "source"};
            for (const auto& c : shown) header.emplace_back(c.name);
            cells.push_back(header);
            for (const auto& r : rows) {
                std::vector<std::string> line = {std::to_string(r.id),
                                                 std::string(source_name(r.source))};
                for (const auto& c : shown) line.push_back(fixed(c.get(r), c.precision));
                cells.push_back(std::move(line));
            }
            std::vector<size_t> width(header.size(), 0);
            for (const auto& line : cells)
                for (size_t i = 0; i < line.size(); ++i)
                    width[i] = std::max(width[i], line[i].size());
            for (const auto& line : cells) {
                for (size_t i = 0; i < line.size(); ++i) {
                    const std::string pad(width[i] - line[i].size(), ' ');
                    // Text left-aligned, numbers right-aligned.
                    if (i == 1)
                        out << line[i] << pad;
                    else
                        out << pad << line[i];
                    out << (i + 1 < line.size() ? "  " : "\n");
                }
            }
            out << rows.size() << " motion" << (rows.size() == 1 ? "" : "s") << '\n';
            return;
        }
    }
}

}  // namespace reachdb::cli
