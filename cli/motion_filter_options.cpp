#include "cli/motion_filter_options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <set>

#include "core/text.hpp"

namespace reachdb::cli {

namespace {

Result<double> parse_number(std::string_view option, std::string_view text) {
    const std::string s(text);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size())
        return Error{cat(option, " '", text, "' is not a number")};
    if (!std::isfinite(v)) return Error{cat(option, " '", text, "' is not a finite number")};
    return v;
}

Result<int64_t> parse_integer(std::string_view option, std::string_view text) {
    int64_t v = 0;
    auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (text.empty() || ec != std::errc() || p != text.data() + text.size())
        return Error{cat(option, " '", text, "' is not a whole number")};
    return v;
}

// "MIN:MAX" with optional ends.
Result<db::QueryRange> parse_range(std::string_view option, db::QueryField field,
                                   std::string_view text) {
    const auto colon = text.find(':');
    if (colon == std::string_view::npos)
        return Error{cat(option, " '", text, "' is not a range: valid is MIN:MAX, MIN: or :MAX")};
    db::QueryRange r{field, -INFINITY, INFINITY};
    const auto lo = text.substr(0, colon), hi = text.substr(colon + 1);
    if (!lo.empty()) {
        REACHDB_ASSIGN_OR_RETURN(auto v, parse_number(option, lo));
        r.min = v;
    }
    if (!hi.empty()) {
        REACHDB_ASSIGN_OR_RETURN(auto v, parse_number(option, hi));
        r.max = v;
    }
    if (r.min > r.max)
        return Error{cat(option, " '", text, "' is empty: the minimum is above the maximum")};
    return r;
}

Result<Vec3> parse_point(std::string_view option, std::string_view text) {
    Vec3 p;
    size_t start = 0;
    for (int a = 0; a < 3; ++a) {
        const auto comma = text.find(',', start);
        if ((a < 2) == (comma == std::string_view::npos))
            return Error{cat(option, " '", text, "' is not a point: valid is X,Y,Z in metres")};
        const auto part = text.substr(start, a < 2 ? comma - start : std::string_view::npos);
        REACHDB_ASSIGN_OR_RETURN(auto v, parse_number(option, part));
        p[a] = v;
        start = comma + 1;
    }
    return p;
}

}  // namespace

std::shared_ptr<MotionFilterOptions> add_motion_filter_options(CLI::App* cmd) {
    auto o = std::make_shared<MotionFilterOptions>();
    const std::string g = "Filters";
    cmd->add_option("--height", o->height,
                    "Body height range in metres, MIN:MAX (either end may be empty)")
        ->group(g);
    cmd->add_option("--velocity", o->velocity, "Reach velocity range in m/s, MIN:MAX")->group(g);
    cmd->add_option("--duration", o->duration, "Duration range in seconds, MIN:MAX")->group(g);
    cmd->add_option("--range", o->ranges, "FIELD=MIN:MAX for any field: " + db::query_field_names())
        ->group(g)
        ->allow_extra_args(false);
    cmd->add_option("--max-goal-error", o->max_goal_error, "Largest final hand position error, m")
        ->group(g);
    cmd->add_option("--max-rotation-error", o->max_rotation_error,
                    "Largest final hand rotation error, rad")
        ->group(g);
    cmd->add_option("--min-clearance", o->min_clearance, "Smallest self-collision clearance, m")
        ->group(g);
    cmd->add_option("--max-foot-slide", o->max_foot_slide, "Largest foot slide, m")->group(g);
    cmd->add_option("--max-limit-violation", o->max_limit_violation,
                    "Largest joint-limit violation, rad")
        ->group(g);
    cmd->add_option("--min-com-margin", o->min_com_margin,
                    "Smallest centre-of-mass support margin, m")
        ->group(g);
    cmd->add_option("--max-jerk", o->max_jerk, "Largest RMS palm jerk, m/s^3")->group(g);
    cmd->add_option("--max-straightness", o->max_straightness,
                    "Largest palm path length / straight distance")
        ->group(g);
    cmd->add_option("--goal-box", o->goal_box, "Goals inside the box X0,Y0,Z0:X1,Y1,Z1 (metres)")
        ->group(g);
    cmd->add_option("--goal-near", o->goal_near,
                    "Goals near the point X,Y,Z (metres); with --radius or --k")
        ->group(g);
    cmd->add_option("--radius", o->radius, "With --goal-near: goals within this distance, m")
        ->group(g);
    cmd->add_option("--k", o->k, "With --goal-near: the k nearest goals")->group(g);
    cmd->add_option("--source", o->source,
                    "ground-truth, network, imported, or a blending method: knn, rbf, barycentric")
        ->group(g);
    cmd->add_option("--hand", o->hand, "right or left: the reaching hand")->group(g);
    cmd->add_option("--model", o->model, "Motions of this model (id or name)")->group(g);
    cmd->add_option("--sweep", o->sweep, "Motions of the sweep of this name (any text, \"1\" too)")
        ->group(g);
    cmd->add_option("--sweep-id", o->sweep_id, "Motions of the sweep of this id (reachdb info)")
        ->group(g);
    cmd->add_option("--tag", o->tags, "Motions with this tag (repeat for all of several)")
        ->group(g)
        ->allow_extra_args(false);
    cmd->add_option("--order", o->order,
                    "Order by a field (default: distance with --goal-near, else id)")
        ->group(g);
    cmd->add_flag("--desc", o->descending, "Descending order")->group(g);
    cmd->add_option("--limit", o->limit, "At most this many motions")->group(g);
    return o;
}

Result<db::Query> to_query(const MotionFilterOptions& o) {
    using db::QueryField;
    db::Query q;
    const struct {
        const char* option;
        const std::string* text;
        QueryField field;
    } range_options[] = {
        {"--height", &o.height, QueryField::kHeight},
        {"--velocity", &o.velocity, QueryField::kVelocity},
        {"--duration", &o.duration, QueryField::kDuration},
    };
    for (const auto& r : range_options) {
        if (r.text->empty()) continue;
        REACHDB_ASSIGN_OR_RETURN(auto range, parse_range(r.option, r.field, *r.text));
        q.ranges.push_back(range);
    }
    for (const std::string& text : o.ranges) {
        const auto eq = text.find('=');
        if (eq == std::string::npos) return Error{cat("--range '", text, "' is not FIELD=MIN:MAX")};
        REACHDB_ASSIGN_OR_RETURN(auto field, db::parse_query_field(text.substr(0, eq)));
        REACHDB_ASSIGN_OR_RETURN(auto range, parse_range(cat("--range ", text.substr(0, eq)), field,
                                                         text.substr(eq + 1)));
        q.ranges.push_back(range);
    }
    const struct {
        const char* option;
        const std::string* text;
        QueryField field;
        bool upper;
    } bounds[] = {
        {"--max-goal-error", &o.max_goal_error, QueryField::kHandPositionError, true},
        {"--max-rotation-error", &o.max_rotation_error, QueryField::kHandRotationError, true},
        {"--min-clearance", &o.min_clearance, QueryField::kMinClearance, false},
        {"--max-foot-slide", &o.max_foot_slide, QueryField::kMaxFootSlide, true},
        {"--max-limit-violation", &o.max_limit_violation, QueryField::kLimitViolation, true},
        {"--min-com-margin", &o.min_com_margin, QueryField::kComMargin, false},
        {"--max-jerk", &o.max_jerk, QueryField::kJerk, true},
        {"--max-straightness", &o.max_straightness, QueryField::kPathStraightness, true},
    };
    for (const auto& b : bounds) {
        if (b.text->empty()) continue;
        REACHDB_ASSIGN_OR_RETURN(auto v, parse_number(b.option, *b.text));
        // Upper bounds are of errors, slides, excesses, jerk and straightness: never negative.
        if (b.upper && v < 0)
            return Error{cat(b.option, " ", *b.text, " is invalid: valid is 0 or more")};
        q.ranges.push_back(b.upper ? db::QueryRange{b.field, -INFINITY, v}
                                   : db::QueryRange{b.field, v, INFINITY});
    }
    if (!o.goal_box.empty()) {
        const auto colon = o.goal_box.find(':');
        if (colon == std::string::npos)
            return Error{cat("--goal-box '", o.goal_box, "' is not X0,Y0,Z0:X1,Y1,Z1")};
        REACHDB_ASSIGN_OR_RETURN(
            auto lo, parse_point("--goal-box", std::string_view(o.goal_box).substr(0, colon)));
        REACHDB_ASSIGN_OR_RETURN(
            auto hi, parse_point("--goal-box", std::string_view(o.goal_box).substr(colon + 1)));
        q.goal_box = db::GoalBox{lo, hi};
    }
    if (!o.goal_near.empty()) {
        REACHDB_ASSIGN_OR_RETURN(auto p, parse_point("--goal-near", o.goal_near));
        db::GoalNear near{p, std::nullopt, std::nullopt};
        if (!o.radius.empty()) {
            REACHDB_ASSIGN_OR_RETURN(auto r, parse_number("--radius", o.radius));
            near.radius_m = r;
        }
        if (!o.k.empty()) {
            REACHDB_ASSIGN_OR_RETURN(auto k, parse_integer("--k", o.k));
            near.k = k;
        }
        if (near.radius_m.has_value() == near.k.has_value())
            return Error{"--goal-near needs exactly one of --radius or --k"};
        q.goal_near = near;
    } else if (!o.radius.empty() || !o.k.empty()) {
        return Error{"--radius and --k need a point: --goal-near X,Y,Z"};
    }
    if (!o.source.empty()) {
        auto source = parse_source(o.source);
        if (!source) return Error{cat("--source: ", source.error().message)};
        q.source = *source;
    }
    if (!o.hand.empty()) {
        auto hand = parse_hand(o.hand);
        if (!hand) return Error{cat("--hand: ", hand.error().message)};
        q.hand = *hand;
    }
    if (!o.model.empty()) q.model = o.model;
    if (!o.sweep.empty()) q.sweep = o.sweep;
    if (!o.sweep_id.empty()) {
        REACHDB_ASSIGN_OR_RETURN(auto id, parse_integer("--sweep-id", o.sweep_id));
        q.sweep_id = id;
    }
    q.tags = o.tags;
    if (!o.order.empty()) {
        auto f = db::parse_query_field(o.order);
        if (!f) return Error{cat("--order: ", f.error().message), f.error().kind};
        q.order_by = *f;
    }
    q.descending = o.descending;
    if (!o.limit.empty()) {
        REACHDB_ASSIGN_OR_RETURN(auto n, parse_integer("--limit", o.limit));
        q.limit = n;
    }
    REACHDB_TRY(q.validate());
    return q;
}

Result<std::vector<int64_t>> parse_motion_ids(const std::vector<std::string>& args,
                                              std::istream& in) {
    std::vector<std::string> tokens;
    for (const std::string& a : args) {
        if (a == "-") {
            std::string t;
            while (in >> t) tokens.push_back(t);
            continue;
        }
        size_t start = 0;
        while (start <= a.size()) {
            const size_t comma = std::min(a.find(',', start), a.size());
            if (comma > start) tokens.push_back(a.substr(start, comma - start));
            start = comma + 1;
        }
    }
    std::vector<int64_t> ids;
    for (const std::string& t : tokens) {
        int64_t v = 0;
        auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || end != t.data() + t.size() || v < 1)
            return Error{
                cat("--ids: '", t,
                    "' is not a motion id: valid are positive integers, or - to read stdin")};
        ids.push_back(v);
    }
    if (ids.empty())
        return Error{"--ids: no motion ids given (valid: ids, or - to read them from stdin)"};
    return ids;
}

Result<std::vector<db::MotionSummary>> select_motions(db::Library& library,
                                                      const std::vector<std::string>& ids,
                                                      const MotionFilterOptions& filters,
                                                      std::string_view what, std::istream& in) {
    REACHDB_ASSIGN_OR_RETURN(const db::Query query, to_query(filters));
    if (ids.empty()) {
        REACHDB_ASSIGN_OR_RETURN(auto rows, db::run_query(library, query));
        if (rows.empty()) return Error{cat("no motions match the filters: nothing to ", what)};
        return rows;
    }
    // Each id through the same query, so ids and filters combine (both must hold).
    std::vector<db::MotionSummary> out;
    std::set<int64_t> seen;
    REACHDB_ASSIGN_OR_RETURN(const auto parsed, parse_motion_ids(ids, in));
    for (int64_t id : parsed) {
        if (!seen.insert(id).second) continue;
        db::Query q = query;
        q.ranges.push_back({db::QueryField::kId, static_cast<double>(id), static_cast<double>(id)});
        REACHDB_ASSIGN_OR_RETURN(auto rows, db::run_query(library, q));
        if (rows.empty())
            return Error{
                cat("--ids: motion ", id, " is not in the library or does not match the filters")};
        out.push_back(rows.front());
    }
    return out;
}

}  // namespace reachdb::cli
