#include "db/catalog.hpp"

#include <charconv>
#include <sstream>

#include "core/skeleton.hpp"
#include "core/text.hpp"
#include "db/frame_blob.hpp"

namespace reachdb::db {

namespace {

std::string join_lines(const std::vector<std::string>& names) {
    std::string out;
    for (size_t i = 0; i < names.size(); ++i) out += (i ? "\n" : "") + names[i];
    return out;
}

std::string join_ints(const std::vector<int>& values) {
    std::string out;
    for (size_t i = 0; i < values.size(); ++i) out += (i ? "," : "") + std::to_string(values[i]);
    return out;
}

std::optional<int64_t> parse_id(const std::string& s) {
    int64_t v = 0;
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || p != s.data() + s.size()) return std::nullopt;
    return v;
}

Result<std::optional<int64_t>> find_by_id_or_name(Library& library, std::string_view table,
                                                  const std::string& id_or_name) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement * s, library.cached(cat("SELECT id FROM ", table,
                                          " WHERE id = ?1 OR name = ?2 ORDER BY id LIMIT 1")));
    s->bind(1, parse_id(id_or_name).value_or(-1));
    s->bind(2, id_or_name);
    return s->first_int();
}

Status check_json_text(std::string_view what, const std::string& text) {
    // Not a JSON parser: enough to keep a stray word out of a JSON column.
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || (text[first] != '{' && text[first] != '['))
        return Error{cat(what, " '", text.substr(0, 40), "' is not a JSON object or array")};
    return {};
}

}  // namespace

std::optional<std::string> joint_offset_problem(const Vec3& o) {
    if (o.allFinite() && o.norm() <= kMaxJointOffsetM) return std::nullopt;
    return cat("offset ", o.x(), " ", o.y(), " ", o.z(),
               " m is invalid: valid is finite as a 32-bit float and at most ", kMaxJointOffsetM,
               " m long");
}

Result<int64_t> add_skeleton(Library& library, const SkeletonRecord& sk) {
    const size_t n = sk.joint_names.size();
    if (n == 0 || sk.joint_parents.size() != n || sk.offsets_m.size() != n)
        return Error{cat("skeleton has ", n, " joint names, ", sk.joint_parents.size(),
                         " parents and ", sk.offsets_m.size(),
                         " offsets: they must be equal and non-zero")};
    for (size_t i = 0; i < n; ++i) {
        if (sk.joint_parents[i] < -1 || sk.joint_parents[i] >= static_cast<int>(i))
            return Error{cat("skeleton joint ", i, " ", quote(sk.joint_names[i]), " has parent ",
                             sk.joint_parents[i], ": valid is -1 or an earlier joint")};
        if (sk.joint_names[i].find('\n') != std::string::npos)
            return Error{
                cat("skeleton joint name ", quote(sk.joint_names[i]), " holds a line break")};
    }
    std::vector<float> offsets;
    offsets.reserve(3 * n);
    for (size_t i = 0; i < n; ++i) {
        const Vec3& o = sk.offsets_m[i];
        const float stored[3] = {to_float32(o.x()), to_float32(o.y()), to_float32(o.z())};
        if (auto problem = joint_offset_problem(Vec3(stored[0], stored[1], stored[2])))
            return Error{cat("skeleton joint ", quote(sk.joint_names[i]), " ", *problem)};
        offsets.insert(offsets.end(), stored, stored + 3);
    }
    const auto blob = encode_frame_blob(offsets, 3);
    auto stmt = library.cached(
        "INSERT INTO skeletons (kind, height_m, joint_count, joint_names, joint_parents, offsets) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
    if (!stmt) return stmt.error();
    Statement& s = **stmt;
    s.bind(1, sk.kind);
    s.bind(2, sk.height_m);
    s.bind(3, static_cast<int64_t>(n));
    s.bind(4, join_lines(sk.joint_names));
    s.bind(5, join_ints(sk.joint_parents));
    s.bind_blob_static(6, blob);
    REACHDB_TRY(s.run());
    return library.connection().last_insert_rowid();
}

Result<int64_t> humanoid_skeleton_id(Library& library, double height_m) {
    auto& cache = library.skeleton_cache();
    if (auto it = cache.find(height_m); it != cache.end()) return it->second;
    REACHDB_ASSIGN_OR_RETURN(
        Statement * find,
        library.cached("SELECT id FROM skeletons WHERE kind = 'humanoid' AND height_m = ?1"));
    find->bind(1, height_m);
    REACHDB_ASSIGN_OR_RETURN(const std::optional<int64_t> found, find->first_int());
    if (found) {
        cache.emplace(height_m, *found);
        return *found;
    }
    REACHDB_ASSIGN_OR_RETURN(const Skeleton skeleton, make_skeleton(height_m));
    SkeletonRecord rec;
    rec.kind = "humanoid";
    rec.height_m = height_m;
    for (int j = 0; j < kJointCount; ++j) {
        rec.joint_names.emplace_back(kJointNames[j]);
        rec.joint_parents.push_back(kJointParents[j]);
        rec.offsets_m.push_back(skeleton.offset_ls[j]);
    }
    REACHDB_ASSIGN_OR_RETURN(const int64_t id, add_skeleton(library, rec));
    cache.emplace(height_m, id);
    return id;
}

Result<SkeletonRecord> read_skeleton(Library& library, int64_t skeleton_id) {
    auto stmt = library.cached(
        "SELECT kind, height_m, joint_count, joint_names, joint_parents, offsets FROM skeletons "
        "WHERE id = ?1");
    if (!stmt) return stmt.error();
    Statement& s = **stmt;
    s.bind(1, skeleton_id);
    auto row = s.step();
    if (!row) return row.error();
    if (!*row) return Error{cat("no skeleton with id ", skeleton_id)};
    SkeletonRecord sk;
    sk.kind = s.column_text(0);
    if (!s.is_null(1)) sk.height_m = s.column_double(1);
    const int64_t n = s.column_int(2);
    const std::string names_text = s.column_text(3);
    const std::string parents_text = s.column_text(4);
    auto offsets = decode_frame_blob(s.column_blob(5));
    s.reset();
    std::istringstream names(names_text);
    for (std::string line; std::getline(names, line);) sk.joint_names.push_back(line);
    std::istringstream parents(parents_text);
    for (std::string item; std::getline(parents, item, ',');) {
        const auto parent = parse_id(item);
        if (!parent)
            return Error{cat("skeleton ", skeleton_id, " has a bad parent index '", item, "'")};
        sk.joint_parents.push_back(static_cast<int>(*parent));
    }
    if (!offsets) return Error{cat("skeleton ", skeleton_id, ": ", offsets.error().message)};
    if (static_cast<int64_t>(sk.joint_names.size()) != n ||
        static_cast<int64_t>(sk.joint_parents.size()) != n ||
        static_cast<int64_t>(offsets->size()) != 3 * n)
        return Error{cat("skeleton ", skeleton_id, " is inconsistent: joint_count ", n, " but ",
                         sk.joint_names.size(), " names, ", sk.joint_parents.size(), " parents, ",
                         offsets->size() / 3, " offsets")};
    for (int64_t j = 0; j < n; ++j)
        sk.offsets_m.emplace_back((*offsets)[3 * j], (*offsets)[3 * j + 1], (*offsets)[3 * j + 2]);
    return sk;
}

Status ModelRecord::validate() const {
    if (name.empty()) return Error{"model name is empty"};
    if (file_sha256.size() != 64 ||
        file_sha256.find_first_not_of("0123456789abcdef") != std::string::npos)
        return Error{
            cat("model checksum '", file_sha256, "' is not 64 lowercase hex digits (SHA-256)")};
    REACHDB_TRY(check_json_text("model training configuration", training_config_json));
    REACHDB_TRY(check_json_text("model validation metrics", validation_metrics_json));
    return {};
}

Result<int64_t> add_model(Library& library, const ModelRecord& model) {
    REACHDB_TRY(model.validate());
    REACHDB_ASSIGN_OR_RETURN(
        Statement * find,
        library.cached("SELECT id FROM models WHERE name = ?1 AND file_sha256 = ?2"));
    find->bind(1, model.name);
    find->bind(2, model.file_sha256);
    REACHDB_ASSIGN_OR_RETURN(const std::optional<int64_t> found, find->first_int());
    if (found) return *found;
    auto ins = library.cached(
        "INSERT INTO models (name, file_sha256, training_config, validation_metrics, created_at) "
        "VALUES (?1, ?2, ?3, ?4, ?5)");
    if (!ins) return ins.error();
    Statement& s = **ins;
    s.bind(1, model.name);
    s.bind(2, model.file_sha256);
    s.bind(3, model.training_config_json);
    s.bind(4, model.validation_metrics_json);
    s.bind(5, utc_timestamp());
    REACHDB_TRY(s.run());
    return library.connection().last_insert_rowid();
}

Status SweepRecord::validate() const {
    if (name.empty()) return Error{"sweep name is empty"};
    return check_json_text("sweep configuration", config_json);
}

namespace {
// A value as the message shows it: strings and numbers whole up to 24
// characters, longer ones cut with an ellipsis.
std::string shown(std::string v) {
    constexpr std::size_t kShownChars = 24;
    return v.size() <= kShownChars ? v : v.substr(0, kShownChars) + "…";
}

// The error for a sweep name taken by another configuration, naming the
// first top-level setting that differs (SQLite's json_each on both).
Error sweep_conflict(Library& library, const SweepRecord& sweep, const std::string& stored) {
    std::string detail;
    auto diff = library.connection().prepare(
        "SELECT a.key, a.value, b.value FROM json_each(?1) a LEFT JOIN json_each(?2) b "
        "ON b.key = a.key WHERE b.value IS NOT a.value "
        "UNION ALL SELECT b.key, NULL, b.value FROM json_each(?2) b "
        "WHERE b.key NOT IN (SELECT key FROM json_each(?1)) LIMIT 1");
    if (diff) {
        diff->bind(1, stored);
        diff->bind(2, sweep.config_json);
        if (auto row = diff->step(); row && *row) {
            const auto text = [&](int c) {
                return diff->is_null(c) ? std::string("none") : shown(diff->column_text(c));
            };
            detail = cat(" (", diff->column_text(0), ": ", text(1), " there, ", text(2), " here)");
        }
    }
    return Error{cat("sweep '", sweep.name, "' already exists in '", library.path(),
                     "' with another configuration", detail,
                     ": give this run another sweep name (--name) or use another library")};
}
}  // namespace

Result<int64_t> add_sweep(Library& library, const SweepRecord& sweep) {
    REACHDB_TRY(sweep.validate());
    auto find = library.cached("SELECT id, config FROM sweeps WHERE name = ?1");
    if (!find) return find.error();
    (*find)->bind(1, sweep.name);
    auto row = (*find)->step();
    if (!row) return row.error();
    if (*row) {
        const int64_t id = (*find)->column_int(0);
        const std::string config = (*find)->column_text(1);
        (*find)->reset();
        if (config != sweep.config_json) return sweep_conflict(library, sweep, config);
        return id;
    }
    (*find)->reset();
    auto ins = library.cached(
        "INSERT INTO sweeps (name, description, config, created_at) VALUES (?1, ?2, ?3, ?4)");
    if (!ins) return ins.error();
    Statement& s = **ins;
    s.bind(1, sweep.name);
    s.bind(2, sweep.description);
    s.bind(3, sweep.config_json);
    s.bind(4, utc_timestamp());
    REACHDB_TRY(s.run());
    return library.connection().last_insert_rowid();
}

Result<int64_t> tag_id(Library& library, const std::string& name) {
    if (name.empty() || name.find_first_of(",\n") != std::string::npos)
        return Error{cat("tag '", name, "' is empty or holds a comma or line break")};
    auto& cache = library.tag_cache();
    if (auto it = cache.find(name); it != cache.end()) return it->second;
    auto ins = library.cached("INSERT INTO tags (name) VALUES (?1) ON CONFLICT (name) DO NOTHING");
    if (!ins) return ins.error();
    (*ins)->bind(1, name);
    REACHDB_TRY((*ins)->run());
    REACHDB_ASSIGN_OR_RETURN(Statement * find,
                             library.cached("SELECT id FROM tags WHERE name = ?1"));
    find->bind(1, name);
    REACHDB_ASSIGN_OR_RETURN(const std::optional<int64_t> id, find->first_int());
    if (!id) return Error{cat("tag '", name, "' vanished")};
    cache.emplace(name, *id);
    return *id;
}

Status tag_motion(Library& library, int64_t motion_id, const std::string& tag) {
    auto id = tag_id(library, tag);
    if (!id) return id.error();
    auto ins =
        library.cached("INSERT OR IGNORE INTO motion_tags (tag_id, motion_id) VALUES (?1, ?2)");
    if (!ins) return ins.error();
    (*ins)->bind(1, *id);
    (*ins)->bind(2, motion_id);
    return (*ins)->run();
}

Result<std::vector<std::string>> motion_tags(Library& library, int64_t motion_id) {
    auto stmt = library.cached(
        "SELECT t.name FROM motion_tags mt JOIN tags t ON t.id = mt.tag_id WHERE mt.motion_id = ?1 "
        "ORDER BY t.name");
    if (!stmt) return stmt.error();
    (*stmt)->bind(1, motion_id);
    std::vector<std::string> tags;
    REACHDB_TRY((*stmt)->each_row([&](Statement& s) { tags.push_back(s.column_text(0)); }));
    (*stmt)->reset();
    return tags;
}

Result<std::optional<int64_t>> find_model(Library& library, const std::string& id_or_name) {
    return find_by_id_or_name(library, "models", id_or_name);
}

Result<std::optional<int64_t>> find_sweep(Library& library, const std::string& name) {
    REACHDB_ASSIGN_OR_RETURN(Statement * s,
                             library.cached("SELECT id FROM sweeps WHERE name = ?1"));
    s->bind(1, name);
    return s->first_int();
}

Result<std::optional<int64_t>> find_sweep_id(Library& library, int64_t id) {
    REACHDB_ASSIGN_OR_RETURN(Statement * s, library.cached("SELECT id FROM sweeps WHERE id = ?1"));
    s->bind(1, id);
    return s->first_int();
}

Result<std::vector<SweepRecord>> list_sweeps(Library& library) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement stmt,
        library.connection().prepare("SELECT name, description, config FROM sweeps ORDER BY id"));
    std::vector<SweepRecord> out;
    REACHDB_TRY(stmt.each_row([&](Statement& s) {
        out.push_back({s.column_text(0), s.column_text(1), s.column_text(2)});
    }));
    return out;
}

Result<std::optional<std::string>> other_sweep_of_config(Library& library,
                                                         const std::string& config_json,
                                                         const std::string& name) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement s, library.connection().prepare(
                         "SELECT name FROM sweeps WHERE config = ?1 AND name <> ?2 LIMIT 1"));
    s.bind(1, config_json);
    s.bind(2, name);
    REACHDB_ASSIGN_OR_RETURN(const bool row, s.step());
    if (!row) return std::optional<std::string>{};
    return std::optional<std::string>{s.column_text(0)};
}

Result<std::optional<GeneratedIndices>> generated_by_another_count(Library& library,
                                                                   const std::string& config_json,
                                                                   int64_t first, int64_t end) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement s,
        library.connection().prepare(
            "SELECT s.description, count(*), min(m.gen_index), max(m.gen_index) "
            "FROM sweeps s JOIN motions m ON m.sweep_id = s.id "
            "WHERE json_valid(s.config) AND json_extract(s.config, '$.command') = 'generate' "
            "AND s.config <> ?1 AND json_remove(s.config, '$.count') = json_remove(?1, '$.count') "
            "AND m.gen_index >= ?2 AND m.gen_index < ?3 GROUP BY s.id LIMIT 1"));
    s.bind(1, config_json);
    s.bind(2, first);
    s.bind(3, end);
    REACHDB_ASSIGN_OR_RETURN(const bool row, s.step());
    if (!row) return std::optional<GeneratedIndices>{};
    return std::optional<GeneratedIndices>{
        GeneratedIndices{s.column_text(0), s.column_int(1), s.column_int(2), s.column_int(3)}};
}

}  // namespace reachdb::db
