#include "db/motion_store.hpp"

#include <algorithm>
#include <cmath>

#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/frame_blob.hpp"
#include "db/goal_rtree.hpp"
#include "db/motion_columns.hpp"
#include "db/query.hpp"

namespace reachdb::db {

namespace {

bool all_finite(std::span<const float> values) {
    return std::all_of(values.begin(), values.end(), [](float v) { return std::isfinite(v); });
}

std::span<const float> pose_floats(const std::vector<PoseVector>& frames) {
    return {frames.empty() ? nullptr : frames.front().data(), frames.size() * kPoseDims};
}

// The frames of a motion follow its columns in read_motion's SELECT.
const std::string& select_sql() {
    static const std::string sql =
        cat("SELECT ", motion_select_list("m"),
            ", f.keyframes, f.frames FROM motions m LEFT JOIN motion_frames f ON f.motion_id = "
            "m.id WHERE m.id = ?1");
    return sql;
}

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
    if (!valid_fps(m.fps))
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

// The motions row of a record (db/motion_columns.hpp); imported clips have
// no parameters or goal (NULL columns).
MotionSummary summary_of(const MotionRecord& record, int64_t skeleton_id,
                         const std::string& created_at) {
    const Motion& m = record.motion;
    const bool imported = m.source == MotionSource::kImported;
    MotionSummary row;
    row.source = m.source;
    row.hand = m.hand;
    row.skeleton_id = skeleton_id;
    row.model_id = record.model_id;
    row.sweep_id = record.sweep_id;
    row.seed = record.seed;
    if (!imported) {
        row.height_m = m.params.height_m;
        row.velocity_mps = m.params.velocity_mps;
        row.goal_ws = m.params.goal_ws;
        row.goal_rot = m.params.goal_rot;
    }
    row.duration_s = m.duration_s;
    row.fps = m.fps;
    row.keyframe_count = static_cast<int64_t>(m.keyframes.size());
    row.frame_count = static_cast<int64_t>(imported ? record.raw_frames.size() /
                                                          static_cast<size_t>(record.frame_dims)
                                                    : m.frames.size());
    row.created_at = created_at;
    row.gen_index = record.gen_index;
    row.validation = record.validation;
    row.metrics = m.metrics;
    return row;
}

// The record of a motions row, without frames and tags.
StoredMotion stored_of(const MotionSummary& row) {
    StoredMotion out;
    out.id = row.id;
    out.created_at = row.created_at;
    MotionRecord& r = out.record;
    Motion& m = r.motion;
    m.source = row.source;
    m.hand = row.hand;
    r.skeleton_id = row.skeleton_id;
    r.model_id = row.model_id;
    r.sweep_id = row.sweep_id;
    r.seed = row.seed;
    r.gen_index = row.gen_index;
    r.validation = row.validation;
    if (m.source != MotionSource::kImported) {
        m.params.height_m = row.height_m;
        m.params.velocity_mps = row.velocity_mps;
        m.params.goal_ws = row.goal_ws;
        m.params.goal_rot = row.goal_rot;
    }
    m.duration_s = row.duration_s;
    m.fps = row.fps;
    m.metrics = row.metrics;
    return out;
}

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

    const MotionSummary row = summary_of(record, skeleton_id, created_at);
    REACHDB_ASSIGN_OR_RETURN(Statement * insert, library.cached(motion_insert_sql()));
    bind_motion_columns(*insert, row);
    if (const Status inserted = insert->run(); !inserted) {
        // The unique (sweep_id, gen_index): the index is stored already.
        if (insert->last_error_code() == SQLITE_CONSTRAINT_UNIQUE && record.gen_index)
            return busy_error(cat("generator index ", *record.gen_index, " of sweep ",
                                  record.sweep_id.value_or(0),
                                  " is stored already: another run of this job is writing"));
        return inserted.error();
    }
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
    // Items first: a run of the same job that already wrote one is busy
    // (mark_items_done), not a UNIQUE constraint on the motion rows.
    REACHDB_TRY(mark_items_done(library, job_items));
    const std::string created_at = utc_timestamp();
    std::vector<int64_t> ids;
    ids.reserve(records.size());
    std::vector<GoalEntry> goals;
    const bool batch_goals = library.bulk_goal_insert();
    if (batch_goals) goals.reserve(records.size());
    for (size_t i = 0; i < records.size(); ++i) {
        auto id = insert_validated(library, records[i], created_at, batch_goals ? &goals : nullptr);
        if (!id) return Error{cat(batch_motion(records, i), ": ", id.error().message)};
        ids.push_back(*id);
    }
    REACHDB_TRY(insert_goals(library, goals));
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
    REACHDB_ASSIGN_OR_RETURN(Statement * stmt, library.cached(select_sql()));
    Statement& s = *stmt;
    s.bind(1, id);
    REACHDB_ASSIGN_OR_RETURN(const bool found, s.step());
    if (!found) return Error{cat("no motion with id ", id)};
    MotionSummary row;
    row.id = id;
    auto fail = [&](std::string_view what, const Error& e) -> Error {
        s.reset();
        return corrupt_error(cat("motion ", id, " ", what, ": ", e.message));
    };
    if (auto read = read_motion_columns(s, 0, row); !read) {
        s.reset();
        return read.error();  // names the motion, a corrupt row
    }
    const int keyframes_col = static_cast<int>(motion_columns().size()),
              frames_col = keyframes_col + 1;
    StoredMotion out = stored_of(row);
    MotionRecord& r = out.record;
    Motion& m = r.motion;
    const bool imported = m.source == MotionSource::kImported;
    if (s.is_null(keyframes_col)) {
        s.reset();
        return corrupt_error(cat("motion ", id, " has no frames row"));
    }
    if (imported) {
        auto h = read_frame_blob_header(s.column_blob(frames_col));
        if (!h) return fail("frames", h.error());
        auto values = decode_frame_blob(s.column_blob(frames_col));
        if (!values) return fail("frames", values.error());
        r.frame_dims = h->dims;
        r.raw_frames = std::move(*values);
    } else {
        auto keys = decode_pose_frames(s.column_blob(keyframes_col));
        if (!keys) return fail("keyframes", keys.error());
        auto frames = decode_pose_frames(s.column_blob(frames_col));
        if (!frames) return fail("frames", frames.error());
        m.keyframes = std::move(*keys);
        m.frames = std::move(*frames);
    }
    s.reset();
    const int64_t got_keys = static_cast<int64_t>(m.keyframes.size());
    const int64_t got_frames = imported ? static_cast<int64_t>(r.raw_frames.size() / r.frame_dims)
                                        : static_cast<int64_t>(m.frames.size());
    if (got_keys != row.keyframe_count || got_frames != row.frame_count)
        return corrupt_error(cat("motion ", id, " row says ", row.keyframe_count, " keyframes and ",
                                 row.frame_count, " frames but its BLOBs hold ", got_keys, " and ",
                                 got_frames));
    REACHDB_ASSIGN_OR_RETURN(r.tags, motion_tags(library, id));
    return out;
}

Result<int64_t> motion_count(Library& library) {
    return library.connection().query_int("SELECT count(*) FROM motions");
}

Result<int64_t> sweep_motion_count(Library& library, int64_t sweep_id) {
    REACHDB_ASSIGN_OR_RETURN(Statement * stmt,
                             library.cached("SELECT count(*) FROM motions WHERE sweep_id = ?1"));
    stmt->bind(1, sweep_id);
    REACHDB_ASSIGN_OR_RETURN(const std::optional<int64_t> n, stmt->first_int());
    return n.value_or(0);
}

Result<std::vector<MotionOrigin>> motion_origins(Library& library) {
    REACHDB_ASSIGN_OR_RETURN(
        Statement stmt,
        library.connection().prepare("SELECT m.id, m.gen_index, s.name FROM motions m "
                                     "LEFT JOIN sweeps s ON s.id = m.sweep_id ORDER BY m.id"));
    std::vector<MotionOrigin> out;
    REACHDB_TRY(stmt.each_row([&](Statement& s) {
        MotionOrigin& o = out.emplace_back();
        o.id = s.column_int(0);
        o.gen_index = s.column_optional_int(1);
        if (!s.is_null(2)) o.sweep = s.column_text(2);
    }));
    return out;
}

}  // namespace reachdb::db
