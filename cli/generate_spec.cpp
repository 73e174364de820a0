#include "cli/generate_spec.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "cli/commands.hpp"
#include "core/text.hpp"
#include "db/sha256.hpp"

namespace reachdb::cli {

namespace {

// Seeds are stored in an SQLite INTEGER (signed 64 bits).
constexpr std::uint64_t kMaxSeed =
    static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());

double parse_number(const std::string& option, const std::string& text) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size()) fail(Error{cat(option, " '", text, "' is not a number")});
    if (!std::isfinite(v)) fail(Error{cat(option, " '", text, "' is not a finite number")});
    return v;
}

std::vector<double> parse_range(const std::string& option, const std::string& text,
                                size_t min_parts, size_t max_parts, const char* form) {
    std::vector<double> out;
    size_t begin = 0;
    for (;;) {
        const size_t colon = text.find(':', begin);
        out.push_back(parse_number(option, text.substr(begin, colon - begin)));
        if (colon == std::string::npos) break;
        begin = colon + 1;
    }
    if (out.size() < min_parts || out.size() > max_parts)
        fail(Error{cat(option, " '", text, "' is not ", form)});
    return out;
}

}  // namespace

std::string GenerateSpec::config_json() const {
    const SamplingOptions& s = sampling;
    const GenerateOptions& g = generate;
    nlohmann::ordered_json j;
    j["command"] = "generate";
    j["count"] = count;
    j["seed"] = seed;
    j["sampling"] = {
        {"min_height_m", s.min_height_m},
        {"max_height_m", s.max_height_m},
        {"height_step_m", s.height_step_m},
        {"min_velocity_mps", s.min_velocity_mps},
        {"max_velocity_mps", s.max_velocity_mps},
        {"min_goal_y_h", s.min_goal_y_h},
        {"max_goal_y_h", s.max_goal_y_h},
        {"max_left_x_h", s.max_left_x_h},
        {"min_front_z_h", s.min_front_z_h},
        {"arm_extension", s.arm_extension},
        {"max_lean_deg", s.max_lean_deg},
        {"body_gap_m", s.body_gap_m},
        {"min_travel_m", s.min_travel_m},
        {"twist_range_deg", s.twist_range_deg},
        {"wrist_range_fraction", s.wrist_range_fraction},
        {"validation_fraction", s.validation_fraction},
        {"hand", hand_choice_name(s.hands)},
    };
    // IK, planner and pelvis options are this build's defaults (no options).
    j["generate"] = {
        {"fps", g.fps},
        {"clearance_margin_m", g.clearance_margin_m},
        {"position_tolerance_m", g.position_tolerance_m},
        {"rotation_tolerance_rad", g.rotation_tolerance_rad},
        {"trunk_onset", g.trunk_onset},
        {"trunk_full", g.trunk_full},
        {"max_speed_deviation", g.max_speed_deviation},
    };
    return j.dump();
}

std::string GenerateSpec::sweep_name() const {
    return cat("generate-", db::sha256_hex(config_json()).substr(0, 12));
}

GenerateSpec make_generate_spec(std::uint64_t count, std::uint64_t seed, const std::string& shard,
                                const std::string& heights, const std::string& velocity,
                                const std::string& goal_height_h, double rotation_tolerance_deg,
                                const SamplingOptions& sampling, const GenerateOptions& generate) {
    GenerateSpec spec;
    if (count == 0) fail(Error{"--count 0 is invalid: valid is at least 1 motion index"});
    if (count > kMaxGenerateCount)
        fail(Error{cat("--count ", count, " is too large: valid is 1 to ", kMaxGenerateCount)});
    if (seed > kMaxSeed)
        fail(Error{cat("--seed ", seed, " is too large: valid is 0 to ", kMaxSeed)});
    spec.count = count;
    spec.seed = seed;
    spec.shard = parse_shard(shard);

    spec.sampling = sampling;
    auto h = parse_range("--heights", heights, 2, 3, "MIN:MAX or MIN:MAX:STEP in metres");
    spec.sampling.min_height_m = h[0];
    spec.sampling.max_height_m = h[1];
    spec.sampling.height_step_m = h.size() == 3 ? h[2] : 0.0;
    auto v = parse_range("--velocity", velocity, 2, 2, "MIN:MAX in m/s");
    spec.sampling.min_velocity_mps = v[0];
    spec.sampling.max_velocity_mps = v[1];
    auto y =
        parse_range("--goal-height-h", goal_height_h, 2, 2, "MIN:MAX as fractions of body height");
    spec.sampling.min_goal_y_h = y[0];
    spec.sampling.max_goal_y_h = y[1];
    spec.generate = generate;
    spec.generate.rotation_tolerance_rad = deg_to_rad(rotation_tolerance_deg);

    const std::pair<const char*, double> scalars[] = {
        {"--max-left-h", sampling.max_left_x_h},
        {"--min-front-h", sampling.min_front_z_h},
        {"--arm-extension", sampling.arm_extension},
        {"--max-lean-deg", sampling.max_lean_deg},
        {"--body-gap-m", sampling.body_gap_m},
        {"--min-travel-m", sampling.min_travel_m},
        {"--twist-range-deg", sampling.twist_range_deg},
        {"--wrist-range-fraction", sampling.wrist_range_fraction},
        {"--validation-fraction", sampling.validation_fraction},
        {"--fps", generate.fps},
        {"--clearance-margin-m", generate.clearance_margin_m},
        {"--position-tolerance-m", generate.position_tolerance_m},
        {"--rotation-tolerance-deg", rotation_tolerance_deg},
        {"--trunk-onset", generate.trunk_onset},
        {"--trunk-full", generate.trunk_full},
        {"--max-speed-deviation", generate.max_speed_deviation},
    };
    for (const auto& [name, value] : scalars)
        if (!std::isfinite(value)) fail(Error{cat(name, " ", value, " is not a finite number")});
    check(spec.sampling.validate());
    check(spec.generate.validate());
    return spec;
}

}  // namespace reachdb::cli
