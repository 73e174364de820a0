#include "cli/sweep_spec.hpp"

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <random>

#include "cli/commands.hpp"
#include "cli/fps_option.hpp"
#include "core/text.hpp"
#include "db/sha256.hpp"

namespace reachdb::cli {

namespace {

using json = nlohmann::ordered_json;

// Grid values are a + k * step rounded to this (1e-9 m, m/s): 1.5:2.0:0.1
// gives 1.7, not 1.7000000000000002, so stored values equal the typed ones.
constexpr double kGridRounding = 1e9;
// (b - a) / step within this of a whole number counts as one: 2.0 is on 1.5:2.0:0.1.
constexpr double kStepSlack = 1e-9;
// One axis of more values is a typo in its step, and would not fit the item limit anyway.
constexpr std::uint64_t kMaxAxisValues = 1'000'000;
// Goals are metres from the character at the origin: nothing reaches beyond this.
constexpr double kMaxGoalM = 3.0;
// A quaternion this far from unit length is a typo, not rounding (printed with 4 decimals: 1e-4).
constexpr double kUnitQuatTolerance = 1e-3;
constexpr std::uint64_t kSweepStream = 11;  // motion_seed stream of the random draws
// Seeds are stored in an SQLite INTEGER (signed 64 bits): any int64 >= 0 works.

double parse_value(const std::string& option, const std::string& whole, const std::string& text) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double v = text.empty() ? 0 : std::strtod(begin, &end);
    if (text.empty() || end != begin + text.size())
        fail(Error{cat(option, " '", whole, "': '", text, "' is not a number")});
    if (!std::isfinite(v))
        fail(Error{cat(option, " '", whole, "': '", text, "' is not a finite number")});
    return v;
}

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> out;
    size_t begin = 0;
    for (;;) {
        const size_t at = text.find(sep, begin);
        out.push_back(text.substr(begin, at == std::string::npos ? std::string::npos : at - begin));
        if (at == std::string::npos) return out;
        begin = at + 1;
    }
}

double round_grid(double v) { return std::round(v * kGridRounding) / kGridRounding; }

SweepAxis parse_axis(const std::string& option, const std::string& text, bool random) {
    SweepAxis a;
    a.option = option;
    const auto colon = split(text, ':');
    if (colon.size() > 3)
        fail(Error{
            cat(option, " '", text, "' is invalid: valid is MIN:MAX:STEP, A,B,C or one value")});
    if (colon.size() >= 2) {
        const double lo = parse_value(option, text, colon[0]),
                     hi = parse_value(option, text, colon[1]);
        if (hi < lo)
            fail(Error{cat(option, " '", text, "' is invalid: MAX ", hi, " is below MIN ", lo)});
        if (colon.size() == 2) {
            if (!random)
                fail(Error{cat(
                    option, " '", text,
                    "' is a range: a grid needs MIN:MAX:STEP (MIN:MAX is for --random draws)")});
            a.min = lo, a.max = hi;
            return a;
        }
        const double step = parse_value(option, text, colon[2]);
        if (!(step > 0))
            fail(Error{cat(option, " '", text, "' is invalid: STEP ", step, " must be above 0")});
        const double steps = std::floor((hi - lo) / step + kStepSlack);
        if (steps + 1 > static_cast<double>(kMaxAxisValues))
            fail(Error{cat(option, " '", text, "' has ", steps + 1, " values: valid is at most ",
                           kMaxAxisValues, " per parameter")});
        for (std::uint64_t k = 0; k <= static_cast<std::uint64_t>(steps); ++k)
            a.values.push_back(round_grid(lo + static_cast<double>(k) * step));
        return a;
    }
    for (const std::string& part : split(text, ','))
        a.values.push_back(parse_value(option, text, part));
    return a;
}

// Every value (or the range's ends) within [lo, hi]; `what` names the valid range.
void check_axis(const SweepAxis& a, double lo, double hi, bool open_lo, const char* what) {
    auto bad = [&](double v) { return !(open_lo ? v > lo : v >= lo) || v > hi; };
    std::vector<double> ends = a.is_range() ? std::vector<double>{a.min, a.max} : a.values;
    for (double v : ends)
        if (bad(v)) fail(Error{cat(a.option, " value ", v, " is out of range: valid is ", what)});
}

double draw(const SweepAxis& a, std::mt19937_64& rng) {
    if (a.is_range())
        return a.min + (a.max - a.min) * std::uniform_real_distribution<double>(0, 1)(rng);
    return a.values[std::uniform_int_distribution<std::size_t>(0, a.values.size() - 1)(rng)];
}

json axis_json(const SweepAxis& a) {
    if (a.is_range()) return {{"min", a.min}, {"max", a.max}};
    return a.values;
}

std::uint64_t checked_product(std::initializer_list<std::size_t> sizes) {
    std::uint64_t n = 1;
    for (std::size_t s : sizes) {
        if (n > kMaxSweepItems) break;  // keeps the product far from overflow
        n *= s;
    }
    return n;
}

}  // namespace

const ReachWorkspace& WorkspaceCache::at(double height_m) {
    for (const auto& [h, ws] : entries_)
        if (h == height_m) return ws;
    constexpr std::size_t kMaxEntries = 64;  // random heights never repeat: keep the recent ones
    if (entries_.size() >= kMaxEntries) entries_.erase(entries_.begin());
    auto ws = unwrap(make_reach_workspace(height_m));
    entries_.emplace_back(height_m, std::move(ws));
    return entries_.back().second;
}

Vec3 parse_point(const std::string& option, const std::string& text) {
    const auto parts = split(text, ',');
    if (parts.size() != 3)
        fail(Error{cat(option, " '", text, "' is invalid: valid is X,Y,Z in metres")});
    Vec3 p;
    for (int i = 0; i < 3; ++i) p[i] = parse_value(option, text, parts[std::size_t(i)]);
    return p;
}

Quat parse_quaternion(const std::string& option, const std::string& text) {
    const auto parts = split(text, ',');
    if (parts.size() != 4)
        fail(Error{cat(option, " '", text, "' is invalid: valid is W,X,Y,Z, a unit quaternion")});
    double c[4];
    for (int i = 0; i < 4; ++i) c[i] = parse_value(option, text, parts[std::size_t(i)]);
    Quat q(c[0], c[1], c[2], c[3]);
    if (std::abs(q.norm() - 1) > kUnitQuatTolerance)
        fail(Error{cat(option, " '", text, "' has length ", q.norm(),
                       ": valid is a unit quaternion W,X,Y,Z")});
    return canonical(q.normalized());
}

std::uint64_t SweepSpec::item_count() const {
    if (random > 0) return random;
    return checked_product({heights.values.size(), velocities.values.size(), goal_x.values.size(),
                            goal_y.values.size(), goal_z.values.size(),
                            rotation == Rotation::kList ? rotations.size() : 1});
}

ReachParams SweepSpec::request(std::uint64_t item, WorkspaceCache& cache) const {
    ReachParams p;
    const std::size_t nr = rotation == Rotation::kList ? rotations.size() : 1;
    if (random == 0) {
        std::uint64_t k = item;
        auto take = [&k](std::size_t n) {
            const std::size_t v = static_cast<std::size_t>(k % n);
            k /= n;
            return v;
        };
        // Innermost first: rotation, z, y, x, velocity, height.
        const std::size_t r = take(nr);
        p.goal_ws.z() = goal_z.values[take(goal_z.values.size())];
        p.goal_ws.y() = goal_y.values[take(goal_y.values.size())];
        p.goal_ws.x() = goal_x.values[take(goal_x.values.size())];
        p.velocity_mps = velocities.values[take(velocities.values.size())];
        p.height_m = heights.values[take(heights.values.size())];
        p.goal_rot = rotation == Rotation::kList ? rotations[r]
                                                 : cache.at(p.height_m).natural_rotation(p.goal_ws);
        return p;
    }
    std::mt19937_64 rng(motion_seed(seed, item, kSweepStream));
    p.height_m = draw(heights, rng);
    p.velocity_mps = draw(velocities, rng);
    if (workspace_goals) {
        // The sampler's goal (and hand rotation) for this body, as generate draws them.
        SamplingOptions o = workspace;
        o.min_height_m = o.max_height_m = p.height_m;
        o.height_step_m = 0;
        const ReachParams s = sample_reach(seed, item, o);
        p.goal_ws = s.goal_ws;
        if (rotation == Rotation::kSampled) p.goal_rot = s.goal_rot;
    } else {
        p.goal_ws = Vec3(draw(goal_x, rng), draw(goal_y, rng), draw(goal_z, rng));
    }
    if (rotation == Rotation::kNatural)
        p.goal_rot = cache.at(p.height_m).natural_rotation(p.goal_ws);
    if (rotation == Rotation::kList)
        p.goal_rot = rotations[std::uniform_int_distribution<std::size_t>(0, nr - 1)(rng)];
    return p;
}

std::string SweepSpec::config_json() const {
    json j;
    j["command"] = "sweep";
    j["model_sha256"] = model_sha256;
    // Only when not the chain: a network sweep's configuration (and its job) stays as it was.
    if (method != "network") j["method"] = method;
    if (example_count > 0)
        j["examples"] = {{"count", example_count}, {"ids_sha256", examples_sha256}};
    j["mode"] = random > 0 ? "random" : "grid";
    if (random > 0) j["random"] = {{"count", random}, {"seed", seed}};
    j["heights_m"] = axis_json(heights);
    j["velocities_mps"] = axis_json(velocities);
    if (workspace_goals) {
        j["goals"] = "workspace";
    } else {
        j["goal_x_m"] = axis_json(goal_x);
        j["goal_y_m"] = axis_json(goal_y);
        j["goal_z_m"] = axis_json(goal_z);
    }
    if (rotation == Rotation::kList) {
        json list = json::array();
        for (const Quat& q : rotations) list.push_back({q.w(), q.x(), q.y(), q.z()});
        j["goal_rot_wxyz"] = list;
    } else {
        j["goal_rot_wxyz"] = rotation == Rotation::kNatural ? "natural" : "sampled";
    }
    const SamplingOptions& w = workspace;
    j["workspace"] = {{"min_goal_y_h", w.min_goal_y_h},   {"max_goal_y_h", w.max_goal_y_h},
                      {"max_left_x_h", w.max_left_x_h},   {"min_front_z_h", w.min_front_z_h},
                      {"arm_extension", w.arm_extension}, {"max_lean_deg", w.max_lean_deg},
                      {"body_gap_m", w.body_gap_m},       {"min_travel_m", w.min_travel_m}};
    j["fps"] = fps;
    j["ik"] = ik;
    return j.dump();
}

std::string SweepSpec::default_name() const {
    return cat("sweep-", db::sha256_hex(config_json()).substr(0, 12));
}

std::string SweepSpec::job_key() const {
    return shard.count == 1 ? config_json() : cat(config_json(), " shard ", shard.text());
}

SweepSpec make_sweep_spec(const SweepOptions& o) {
    SweepSpec spec;
    if (o.random < 0)
        fail(Error{cat("--random ", o.random, " is invalid: valid is at least 1 draw")});
    if (o.seed < 0) fail(Error{cat("--seed ", o.seed, " is invalid: valid is 0 or more")});
    const bool random = o.random > 0;
    spec.random = static_cast<std::uint64_t>(o.random);
    spec.seed = static_cast<std::uint64_t>(o.seed);
    spec.shard = parse_shard(o.shard);
    check_fps_option(o.fps);
    spec.fps = o.fps;
    spec.ik = o.ik;

    auto axis = [&](const char* option, const std::string& text) {
        if (text.empty()) fail(Error{cat(option, " is required")});
        return parse_axis(option, text, random);
    };
    spec.heights = axis(o.names.heights.c_str(), o.heights);
    spec.velocities = axis(o.names.velocities.c_str(), o.velocities);
    check_axis(spec.heights, kMinHeightM, kMaxHeightM, false,
               cat(kMinHeightM, " to ", kMaxHeightM, " m").c_str());
    check_axis(spec.velocities, 0, kMaxSpeedMps, true,
               cat("above 0 to ", kMaxSpeedMps, " m/s").c_str());
    for (double v : spec.velocities.is_range() ? std::vector<double>{spec.velocities.min}
                                               : spec.velocities.values)
        if (v < kMinSpeedMps)
            fail(Error{cat(spec.velocities.option, " value ", v, " is out of range: valid is ",
                           kMinSpeedMps, " to ", kMaxSpeedMps, " m/s")});
    const bool any_goal = !o.goal_x.empty() || !o.goal_y.empty() || !o.goal_z.empty();
    spec.workspace_goals = random && !any_goal;
    if (!spec.workspace_goals) {
        spec.goal_x = axis(o.names.goal_x.c_str(), o.goal_x);
        spec.goal_y = axis(o.names.goal_y.c_str(), o.goal_y);
        spec.goal_z = axis(o.names.goal_z.c_str(), o.goal_z);
        const std::string goal_range = cat(-kMaxGoalM, " to ", kMaxGoalM, " m");
        for (const SweepAxis* a : {&spec.goal_x, &spec.goal_y, &spec.goal_z})
            check_axis(*a, -kMaxGoalM, kMaxGoalM, false, goal_range.c_str());
    }
    if (o.goal_rot == "natural") {
        spec.rotation = SweepSpec::Rotation::kNatural;
    } else if (o.goal_rot == "sampled") {
        if (!spec.workspace_goals)
            fail(
                Error{"--goal-rot sampled needs --random draws with goals from the workspace "
                      "(no --goal-x/y/z): valid otherwise are natural or W,X,Y,Z;..."});
        spec.rotation = SweepSpec::Rotation::kSampled;
    } else {
        spec.rotation = SweepSpec::Rotation::kList;
        for (const std::string& q : split(o.goal_rot, ';'))
            spec.rotations.push_back(parse_quaternion(o.names.goal_rot, q));
    }

    const std::uint64_t n = spec.item_count();
    if (n > kMaxSweepItems)
        fail(Error{cat("the sweep has ", n > kMaxSweepItems ? cat("over ", kMaxSweepItems) : cat(n),
                       " motions: valid is at most ", kMaxSweepItems)});
    if (n > kMaxSweepWithoutYes && !o.yes)
        fail(Error{cat("the sweep has ", n, " motions, more than ", kMaxSweepWithoutYes,
                       ": check the steps, or pass --yes")});
    return spec;
}

}  // namespace reachdb::cli
