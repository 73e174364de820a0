#include "db/motion_store.hpp"

#include <algorithm>
#include <cmath>

#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/frame_blob.hpp"
#include "db/goal_rtree.hpp"
#include "db/metric_columns.hpp"

namespace reachdb::db {

namespace {

// Highest frame rate a motion may claim; above it a value is a unit mistake.
constexpr double kMaxFps = 1000.0;

bool all_finite(std::span<const float> values) {
    return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

std::span<const float> pose_floats(const std::vector<PoseVector>& frames) {
    return {frames.empty() ? nullptr : frames.front().data(), frames.size() * kPoseDims};
}

constexpr std::string_view kInsertSql =
    "INSERT INTO motions (source, skeleton_id, model_id, sweep_id, seed, height_m, speed_mps, "
    "goal_x, goal_y, goal_z, goal_qw, goal_qx, goal_qy, goal_qz, duration_s, fps, keyframe_count, "
    "frame_count, created_at, hand_position_error_m, hand_rotation_error_rad, min_clearance_m, "
    "max_foot_slide_m, limit_violation_rad, com_margin_m, jerk_mps3, path_straightness, "
    "uncorrected_hand_position_error_m, uncorrected_hand_rotation_error_rad, "
    "uncorrected_foot_slide_m, "
    "gen_index, is_validation, hand) VALUES "
    "(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, "
    "?21, ?22, ?23, ?24, ?25, ?26, ?27, ?28, ?29, ?30, ?31, ?32, ?33)";

constexpr std::string_view kSelectSql =
    "SELECT m.source, m.skeleton_id, m.model_id, m.sweep_id, m.seed, m.height_m, m.velocity_mps, "
    "m.goal_x, m.goal_y, m.goal_z, m.goal_qw, m.goal_qx, m.goal_qy, m.goal_qz, m.duration_s, "
    "m.fps, "
    "m.keyframe_count, m.frame_count, m.created_at, m.hand_position_error_m, "
    "m.hand_rotation_error_rad, m.min_clearance_m, m.max_foot_slide_m, m.limit_violation_rad, "
    "m.com_margin_m, m.jerk_mps3, m.path_straightness, m.uncorrected_hand_position_error_m, "
    "m.uncorrected_hand_rotation_error_rad, m.uncorrected_foot_slide_m, f.keyframes, f.frames, "
    "m.gen_index, "
    "m.is_validation, m.hand "
    "FROM motions m LEFT JOIN motion_frames f ON f.motion_id = m.id WHERE m.id = ?1";

}  // namespace

Status MotionRecord::validate() const {
    const Motion& m = motion;
    const bool imported = m.source == MotionSource::kImported;
    if (!imported) {
        REACHDB_TRY(m.params.validate());
        if (static_cast<int>(m.keyframes.size()) != kKeyframeCount)
            return Error{
                cat("motion has ", m.keyframes.size(), " keyframes: valid is ", kKeyframeCount)};
        if (frame_dims != kPoseDims || !raw_frames.empty())
            return Error{"only imported motions carry raw frames"};
    } else {
        if (!m.keyframes.empty() || !m.frames.empty())
            return Error{"an imported motion carries its frames as raw_frames, not pose vectors"};
        if (frame_dims <= 0 || frame_dims > 0xffff ||
            raw_frames.size() % static_cast<size_t>(frame_dims) != 0)
            return Error{cat("imported motion has ", raw_frames.size(),
                             " values, not a multiple of ", frame_dims, " channels per frame")};
        if (!all_finite(raw_frames)) return Error{"imported motion has a non-finite channel value"};
    }
    if (m.source == MotionSource::kNetwork && !model_id)
        return Error{"a network motion needs the model that produced it (model_id)"};
    // A one-frame imported clip lasts 0 s; a generated motion always moves.
    if (!std::isfinite(m.duration_s) || m.duration_s < 0 || (!imported && m.duration_s == 0))
        return Error{cat("motion duration ", m.duration_s, " s is not positive and finite")};
    if (!std::isfinite(m.fps) || m.fps <= 0 || m.fps > kMaxFps)
        return Error{cat("motion fps ", m.fps, " is out of range: valid is above 0 to ", kMaxFps)};
    if (!all_finite(pose_floats(m.keyframes)))
        return Error{"motion has a non-finite keyframe value"};
    if (!all_finite(pose_floats(m.frames))) return Error{"motion has a non-finite frame value"};
    for (const MetricColumn& c : kMetricColumns) {
        const double v = m.metrics.*c.field;
        if (std::isinf(v))
            return Error{cat("motion metric ", c.column, " is ", v, ": valid is finite or NaN")};
    }
    // The residuals before post-processing are distances and angles.
    for (const double MotionMetrics::*f : {&MotionMetrics::uncorrected_hand_position_error_m,
                                           &MotionMetrics::uncorrected_hand_rotation_error_rad,
                                           &MotionMetrics::uncorrected_foot_slide_m})
        if (m.metrics.*f < 0)
            return Error{cat("motion residual before post-processing is ", m.metrics.*f,
                             ": valid is 0 or more, or NaN (not measured)")};
    return {};
}

namespace {

// Goals go to `batch_goals` when given (insert_goals writes them all at the
// end of the batch), otherwise into the R*Tree right away.
Result<int64_t> insert_validated(Library& library, const MotionRecord& record,
                                 const std::string& created_at,
                                 std::vector<GoalEntry>* batch_goals = nullptr) {
    const Motion& m = record.motion;
    const bool imported = m.source == MotionSource::kImported;
    int64_t skeleton_id = 0;
    if (record.skeleton_id) {
        skeleton_id = *record.skeleton_id;
    } else {
        if (imported) return Error{"an imported motion needs its skeleton (skeleton_id)"};
        auto id = humanoid_skeleton_id(library, m.params.height_m);
        if (!id) return id.error();
        skeleton_id = *id;
    }

    auto stmt = library.cached(kInsertSql);
    if (!stmt) return stmt.error();
    Statement& s = **stmt;
    s.bind(1, source_name(m.source));
    s.bind(2, skeleton_id);
    s.bind(3, record.model_id);
    s.bind(4, record.sweep_id);
    s.bind(5, record.seed);
    if (!imported) {
        const ReachParams& p = m.params;
        s.bind(6, p.height_m);
        s.bind(7, p.velocity_mps);
        for (int a = 0; a < 3; ++a) s.bind(8 + a, p.goal_ws[a]);
        s.bind(11, p.goal_rot.w());
        s.bind(12, p.goal_rot.x());
        s.bind(13, p.goal_rot.y());
        s.bind(14, p.goal_rot.z());
    }
    s.bind(15, m.duration_s);
    s.bind(16, m.fps);
    s.bind(17, static_cast<int64_t>(m.keyframes.size()));
    const size_t frame_count =
        imported ? record.raw_frames.size() / static_cast<size_t>(record.frame_dims)
                 : m.frames.size();
    s.bind(18, static_cast<int64_t>(frame_count));
    s.bind(19, created_at);
    for (int i = 0; i < kMetricCount; ++i) s.bind(20 + i, m.metrics.*kMetricColumns[i].field);
    s.bind(31, record.gen_index);
    if (record.validation)
        s.bind(32, static_cast<int64_t>(*record.validation));
    else
        s.bind_null(32);
    s.bind(33, hand_name(m.hand));
    REACHDB_TRY(s.run());
    const int64_t id = library.connection().last_insert_rowid();
    if (!imported && batch_goals) {
        batch_goals->push_back({id, m.params.goal_ws});
    } else if (!imported) {
        // The goal R*Tree: its box, then the exact goal (auxiliary columns).
        auto g = library.cached(
            "INSERT INTO motion_goals VALUES (?1, ?2, ?2, ?3, ?3, ?4, ?4, ?2, ?3, ?4)");
        if (!g) return g.error();
        (*g)->bind(1, id);
        for (int a = 0; a < 3; ++a) (*g)->bind(2 + a, m.params.goal_ws[a]);
        REACHDB_TRY((*g)->run());
    }

    // Pose BLOBs have dims 91; imported clips have no keyframes (dims 1, 0 frames).
    // Reused between motions: a batch would otherwise allocate two BLOBs each.
    thread_local std::vector<uint8_t> keyframes_blob, frames_blob;
    if (imported) {
        encode_frame_blob_into({}, 1, keyframes_blob);
        encode_frame_blob_into(record.raw_frames, record.frame_dims, frames_blob);
    } else {
        encode_frame_blob_into(pose_floats(m.keyframes), kPoseDims, keyframes_blob);
        encode_frame_blob_into(pose_floats(m.frames), kPoseDims, frames_blob);
    }
    auto fstmt = library.cached(
        "INSERT INTO motion_frames (motion_id, keyframes, frames) VALUES (?1, ?2, ?3)");
    if (!fstmt) return fstmt.error();
    (*fstmt)->bind(1, id);
    (*fstmt)->bind_blob_static(2, keyframes_blob);
    (*fstmt)->bind_blob_static(3, frames_blob);
    REACHDB_TRY((*fstmt)->run());

    for (const std::string& tag : record.tags) REACHDB_TRY(tag_motion(library, id, tag));
    return id;
}

}  // namespace

Result<int64_t> insert_motion(Library& library, const MotionRecord& record,
                              const std::string& created_at) {
    REACHDB_TRY(record.validate());
    if (!library.connection().in_transaction())
        return Error{"insert_motion needs an open WriteTransaction"};
    return insert_validated(library, record, created_at);
}

namespace {
// Names a motion of a batch in an error: its generator index where it has one
// (what `reachdb generate` reports and resumes by), else its position.
std::string batch_motion(std::span<const MotionRecord> records, size_t i) {
    const MotionRecord& r = records[i];
    return r.gen_index ? cat("motion of generator index ", *r.gen_index)
                       : cat("motion ", i, " of the batch");
}

Status validate_batch(std::span<const MotionRecord> records) {
    for (size_t i = 0; i < records.size(); ++i)
        if (auto s = records[i].validate(); !s)
            return Error{cat(batch_motion(records, i), ": ", s.error().message)};
    return {};
}

Result<std::vector<int64_t>> insert_validated_batch(Library& library,
                                                    std::span<const MotionRecord> records,
                                                    const JobItems& job_items) {
    const std::string created_at = utc_timestamp();
    std::vector<int64_t> ids;
    ids.reserve(records.size());
    std::vector<GoalEntry> goals;
    const bool batch_goals = goal_rtree_batch_supported();
    if (batch_goals) goals.reserve(records.size());
    for (size_t i = 0; i < records.size(); ++i) {
        auto id = insert_validated(library, records[i], created_at, batch_goals ? &goals : nullptr);
        if (!id) return Error{cat(batch_motion(records, i), ": ", id.error().message)};
        ids.push_back(*id);
    }
    REACHDB_TRY(insert_goals(library, goals));
    REACHDB_TRY(mark_items_done(library, job_items));
    return ids;
}
}  // namespace

Result<std::vector<int64_t>> insert_motions(Library& library, std::span<const MotionRecord> records,
                                            const JobItems& job_items) {
    // A bad batch is refused before the write lock is taken.
    REACHDB_TRY(validate_batch(records));
    auto txn = WriteTransaction::begin(library);
    if (!txn) return txn.error();
    auto ids = insert_validated_batch(library, records, job_items);
    REACHDB_TRY(ids);
    REACHDB_TRY(txn->commit());
    return ids;
}

Result<std::vector<int64_t>> insert_motions_in_transaction(Library& library,
                                                           std::span<const MotionRecord> records,
                                                           const JobItems& job_items) {
    if (!library.connection().in_transaction())
        return Error{"insert_motions_in_transaction needs an open WriteTransaction"};
    REACHDB_TRY(validate_batch(records));
    return insert_validated_batch(library, records, job_items);
}

Result<StoredMotion> read_motion(Library& library, int64_t id) {
    auto stmt = library.cached(kSelectSql);
    if (!stmt) return stmt.error();
    Statement& s = **stmt;
    s.bind(1, id);
    auto row = s.step();
    if (!row) return row.error();
    if (!*row) return Error{cat("no motion with id ", id)};
    StoredMotion out;
    out.id = id;
    MotionRecord& r = out.record;
    Motion& m = r.motion;
    const std::string source = s.column_text(0);
    if (source == "ground-truth")
        m.source = MotionSource::kGroundTruth;
    else if (source == "network")
        m.source = MotionSource::kNetwork;
    else
        m.source = MotionSource::kImported;
    r.skeleton_id = s.column_int(1);
    r.model_id = s.column_optional_int(2);
    r.sweep_id = s.column_optional_int(3);
    r.seed = s.column_optional_int(4);
    const bool imported = m.source == MotionSource::kImported;
    if (!imported) {
        m.params.height_m = s.column_double(5);
        m.params.velocity_mps = s.column_double(6);
        m.params.goal_ws = Vec3(s.column_double(7), s.column_double(8), s.column_double(9));
        m.params.goal_rot = Quat(s.column_double(10), s.column_double(11), s.column_double(12),
                                 s.column_double(13));
    }
    m.duration_s = s.column_double(14);
    m.fps = s.column_double(15);
    const int64_t keyframe_count = s.column_int(16);
    const int64_t frame_count = s.column_int(17);
    out.created_at = s.column_text(18);
    for (int i = 0; i < kMetricCount; ++i)
        m.metrics.*kMetricColumns[i].field = s.column_double(19 + i);
    constexpr int kKeyframesCol = 19 + kMetricCount, kFramesCol = kKeyframesCol + 1;
    r.gen_index = s.column_optional_int(kFramesCol + 1);
    if (auto v = s.column_optional_int(kFramesCol + 2)) r.validation = *v != 0;
    m.hand = s.column_text(kFramesCol + 3) == "left" ? Hand::kLeft : Hand::kRight;
    if (s.is_null(kKeyframesCol)) {
        s.reset();
        return Error{cat("motion ", id, " has no frames row")};
    }
    auto fail = [&](std::string_view what, const Error& e) -> Error {
        s.reset();
        return Error{cat("motion ", id, " ", what, ": ", e.message)};
    };
    if (imported) {
        auto h = read_frame_blob_header(s.column_blob(kFramesCol));
        if (!h) return fail("frames", h.error());
        auto values = decode_frame_blob(s.column_blob(kFramesCol));
        if (!values) return fail("frames", values.error());
        r.frame_dims = h->dims;
        r.raw_frames = std::move(*values);
    } else {
        auto keys = decode_pose_frames(s.column_blob(kKeyframesCol));
        if (!keys) return fail("keyframes", keys.error());
        auto frames = decode_pose_frames(s.column_blob(kFramesCol));
        if (!frames) return fail("frames", frames.error());
        m.keyframes = std::move(*keys);
        m.frames = std::move(*frames);
    }
    s.reset();
    const int64_t got_keys = static_cast<int64_t>(m.keyframes.size());
    const int64_t got_frames = imported ? static_cast<int64_t>(r.raw_frames.size() / r.frame_dims)
                                        : static_cast<int64_t>(m.frames.size());
    if (got_keys != keyframe_count || got_frames != frame_count)
        return Error{cat("motion ", id, " row says ", keyframe_count, " keyframes and ",
                         frame_count, " frames but its BLOBs hold ", got_keys, " and ",
                         got_frames)};
    auto tags = motion_tags(library, id);
    if (!tags) return tags.error();
    r.tags = std::move(*tags);
    return out;
}

Result<int64_t> motion_count(Library& library) {
    return library.connection().query_int("SELECT count(*) FROM motions");
}

}  // namespace reachdb::db
