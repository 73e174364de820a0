#include "db/training_data.hpp"

#include <algorithm>
#include <cmath>

#include "core/text.hpp"
#include "db/frame_blob.hpp"

namespace reachdb::db {

namespace {

// One pass over motions joined with their keyframe BLOBs. The keyframes
// column comes before the dense frames in motion_frames rows, so SQLite reads
// the keyframes and stops: the frames' overflow pages are never touched.
constexpr std::string_view kScanSql =
    "SELECT m.id, m.height_m, m.velocity_mps, m.goal_x, m.goal_y, m.goal_z, m.goal_qw, m.goal_qx, "
    "m.goal_qy, m.goal_qz, m.is_validation, m.duration_s, m.fps, m.hand_position_error_m, "
    "m.hand_rotation_error_rad, m.min_clearance_m, m.max_foot_slide_m, m.limit_violation_rad, "
    "m.head_goal_angle_rad, m.end_hand_speed_mps, f.keyframes FROM motions m JOIN motion_frames f "
    "ON f.motion_id = m.id "
    "WHERE m.source = 'ground-truth'";

// Libraries of schema 5 on record the reaching hand; the chain is trained on
// right-hand reaches (a left-hand motion is the mirror image of one, stored
// with its real goal: core/motion.hpp), so left-hand motions are left out.
Result<bool> has_hand_column(Library& library) {
    auto stmt = library.connection().prepare(
        "SELECT count(*) FROM pragma_table_info('motions') WHERE name = 'hand'");
    if (!stmt.ok()) return stmt.error();
    auto row = stmt->step();
    REACHDB_TRY(row);
    return *row && stmt->column_int(0) > 0;
}

Result<std::vector<int64_t>> selected_ids(Library& library, Query query) {
    if (query.source && *query.source != MotionSource::kGroundTruth)
        return Error{cat("training data are ground-truth motions: source '",
                         source_name(*query.source), "' is not valid here")};
    query.source = MotionSource::kGroundTruth;
    if (!query.order_by && !query.goal_near) query.order_by = QueryField::kId;
    auto rows = run_query(library, query);
    REACHDB_TRY(rows);
    std::vector<int64_t> ids;
    ids.reserve(rows->size());
    for (const MotionSummary& m : *rows) ids.push_back(m.id);
    std::sort(ids.begin(), ids.end());
    return ids;
}

}  // namespace

Result<TrainingData> load_training_data(Library& library, const std::optional<Query>& filter) {
    std::optional<std::vector<int64_t>> wanted;
    if (filter) {
        auto ids = selected_ids(library, *filter);
        REACHDB_TRY(ids);
        wanted = std::move(*ids);
    }
    auto hand = has_hand_column(library);
    REACHDB_TRY(hand);
    auto stmt = library.connection().prepare(
        cat(kScanSql, *hand ? " AND m.hand = 'right'" : "", " ORDER BY m.id"));
    if (!stmt.ok()) return stmt.error();  // REACHDB_TRY would copy the statement
    TrainingData data;
    if (wanted) {
        data.ids.reserve(wanted->size());
        data.motions.reserve(wanted->size());
        data.validation.reserve(wanted->size());
    }
    for (;;) {
        auto row = stmt->step();
        REACHDB_TRY(row);
        if (!*row) break;
        const int64_t id = stmt->column_int(0);
        if (wanted && !std::binary_search(wanted->begin(), wanted->end(), id)) continue;
        Motion m;
        m.source = MotionSource::kGroundTruth;
        m.params.height_m = stmt->column_double(1);
        m.params.velocity_mps = stmt->column_double(2);
        m.params.goal_ws =
            Vec3(stmt->column_double(3), stmt->column_double(4), stmt->column_double(5));
        m.params.goal_rot = Quat(stmt->column_double(6), stmt->column_double(7),
                                 stmt->column_double(8), stmt->column_double(9));
        const int8_t flag = stmt->is_null(10) ? int8_t(-1) : int8_t(stmt->column_int(10) != 0);
        m.duration_s = stmt->column_double(11);
        m.fps = stmt->column_double(12);
        m.metrics.hand_position_error_m = stmt->column_double(13);
        m.metrics.hand_rotation_error_rad = stmt->column_double(14);
        m.metrics.min_clearance_m = stmt->column_double(15);
        m.metrics.max_foot_slide_m = stmt->column_double(16);
        m.metrics.limit_violation_rad = stmt->column_double(17);
        // NULL in motions measured before the naturalness columns (schema 7).
        const auto optional = [&](int col) {
            return stmt->is_null(col) ? NAN : stmt->column_double(col);
        };
        m.metrics.head_goal_angle_rad = optional(18);
        m.metrics.end_hand_speed_mps = optional(19);
        auto keyframes = decode_pose_frames(stmt->column_blob(20));
        if (!keyframes) return Error{cat("motion ", id, " keyframes: ", keyframes.error().message)};
        m.keyframes = std::move(*keyframes);
        data.ids.push_back(id);
        data.motions.push_back(std::move(m));
        data.validation.push_back(flag);
    }
    return data;
}

Result<nn::DataSplit> library_split(const TrainingData& data) {
    std::vector<long> held_out;
    for (std::size_t r = 0; r < data.validation.size(); ++r) {
        if (data.validation[r] < 0)
            return Error{cat("motion ", data.ids[r],
                             " has no validation flag (is_validation is NULL): the library's "
                             "split is unknown")};
        if (data.validation[r] == 1) held_out.push_back(long(r));
    }
    auto split = nn::explicit_split(long(data.motions.size()), std::move(held_out));
    if (!split) return Error{cat("the library's split: ", split.error().message)};
    return split;
}

}  // namespace reachdb::db
