#include "db/library_check.hpp"

#include <cmath>
#include <iterator>
#include <map>
#include <string_view>
#include <vector>

#include "core/motion.hpp"
#include "core/skeleton.hpp"
#include "core/text.hpp"
#include "db/catalog.hpp"
#include "db/frame_blob.hpp"
#include "db/motion_columns.hpp"
#include "db/sha256.hpp"

namespace reachdb::db {

namespace {

// Quaternion norms within this of 1 pass, as unpack_pose and
// ReachParams::validate accept them (core/pose.cpp).
constexpr double kUnitQuatTolerance = 1e-2;
// Problems of one kind listed before the rest are only counted.
constexpr int kMaxListedPerKind = 10;

class Problems {
  public:
    explicit Problems(CheckReport& report) : report_(report) {}
    void add(const std::string& kind, const std::string& line) {
        if (++counts_[kind] <= kMaxListedPerKind) report_.problems.push_back(line);
    }
    void finish() {
        for (const auto& [kind, n] : counts_)
            if (n > kMaxListedPerKind)
                report_.problems.push_back(cat("... and ", n - kMaxListedPerKind, " more: ", kind));
    }

  private:
    CheckReport& report_;
    std::map<std::string, int64_t> counts_;
};

// Rows of a query whose first column is a motion id, each reported as a problem.
Status report_rows(Library& lib, Problems& problems, const std::string& kind,
                   std::string_view sql) {
    REACHDB_ASSIGN_OR_RETURN(Statement stmt, lib.connection().prepare(sql));
    return stmt.each_row(
        [&](Statement& s) { problems.add(kind, cat("motion ", s.column_int(0), ": ", kind)); });
}

}  // namespace

std::optional<FrameProblem> pose_frames_problem(std::span<const PoseVector> frames,
                                                std::string_view what) {
    for (size_t f = 0; f < frames.size(); ++f) {
        const PoseVector& p = frames[f];
        for (float v : p)
            if (!std::isfinite(v))
                return FrameProblem{cat(what, " value not finite"),
                                    cat(what, " ", f, " holds a non-finite value")};
        for (int j = 0; j < kJointCount; ++j) {
            const int q = joint_quat_index(j);
            const double n = std::sqrt(double{p[q]} * p[q] + double{p[q + 1]} * p[q + 1] +
                                       double{p[q + 2]} * p[q + 2] + double{p[q + 3]} * p[q + 3]);
            if (std::abs(n - 1.0) > kUnitQuatTolerance)
                return FrameProblem{
                    cat(what, " quaternion not unit"),
                    cat(what, " ", f, " joint ", kJointNames[j], " quaternion has norm ", n,
                        ": valid is 1 +- ", kUnitQuatTolerance)};
        }
    }
    return std::nullopt;
}

Result<CheckReport> check_library(Library& lib) {
    CheckReport report;
    Problems problems(report);
    Connection& c = lib.connection();

    {
        REACHDB_ASSIGN_OR_RETURN(Statement stmt, c.prepare("PRAGMA integrity_check(100)"));
        REACHDB_TRY(stmt.each_row([&](Statement& s) {
            const std::string line = s.column_text(0);
            if (line != "ok") problems.add("integrity", cat("integrity_check: ", line));
        }));
    }
    if (!report.problems.empty()) {
        // The b-trees are damaged: domain checks on top would only add noise.
        problems.finish();
        return report;
    }
    {
        REACHDB_ASSIGN_OR_RETURN(Statement stmt, c.prepare("PRAGMA foreign_key_check"));
        REACHDB_TRY(stmt.each_row([&](Statement& s) {
            problems.add("foreign key", cat("table ", s.column_text(0), " row ", s.column_int(1),
                                            " refers to a missing row of ", s.column_text(2)));
        }));
    }
    {
        REACHDB_ASSIGN_OR_RETURN(Statement stmt, c.prepare("SELECT rtreecheck('motion_goals')"));
        REACHDB_ASSIGN_OR_RETURN(const bool row, stmt.step());
        if (row && stmt.column_text(0) != "ok")
            problems.add("rtree", cat("goal R*Tree: ", stmt.column_text(0)));
    }

    for (const MotionColumn& c : motion_columns()) {
        if (c.type != ColumnType::kReal) continue;
        const std::string_view col = c.name;
        REACHDB_TRY(report_rows(
            lib, problems, cat(col, " is not a finite number"),
            cat("SELECT id FROM motions WHERE ", col, " IS NOT NULL AND (typeof(", col,
                ") NOT IN ('real', 'integer') OR abs(", col, ") > 1.7976931348623157e308)")));
    }
    REACHDB_TRY(report_rows(lib, problems, "goal rotation is not a unit quaternion",
                            cat("SELECT id FROM motions WHERE goal_qw IS NOT NULL AND "
                                "abs(sqrt(goal_qw*goal_qw + goal_qx*goal_qx + goal_qy*goal_qy + "
                                "goal_qz*goal_qz) - 1) > ",
                                kUnitQuatTolerance)));
    REACHDB_TRY(report_rows(
        lib, problems, cat("body height outside ", kMinHeightM, " to ", kMaxHeightM, " m"),
        cat("SELECT id FROM motions WHERE source <> 'imported' AND NOT (height_m BETWEEN ",
            kMinHeightM, " AND ", kMaxHeightM, ")")));
    REACHDB_TRY(report_rows(
        lib, problems, cat("reach velocity outside ", kMinSpeedMps, " to ", kMaxSpeedMps, " m/s"),
        cat("SELECT id FROM motions WHERE source <> 'imported' AND NOT (velocity_mps BETWEEN ",
            kMinSpeedMps, " AND ", kMaxSpeedMps, ")")));
    REACHDB_TRY(
        report_rows(lib, problems, "hand is neither 'right' nor 'left'",
                    "SELECT id FROM motions WHERE hand IS NULL OR hand NOT IN ('right', 'left')"));
    REACHDB_TRY(
        report_rows(lib, problems, "negative uncorrected residual",
                    "SELECT id FROM motions WHERE uncorrected_hand_position_error_m < 0 OR "
                    "uncorrected_hand_rotation_error_rad < 0 OR uncorrected_foot_slide_m < 0"));
    REACHDB_TRY(report_rows(lib, problems, "duration or fps not positive",
                            "SELECT id FROM motions WHERE NOT ((duration_s > 0 OR (source = "
                            "'imported' AND duration_s = 0)) AND fps > 0)"));
    REACHDB_TRY(report_rows(lib, problems, "goal missing from the R*Tree",
                            "SELECT id FROM motions m WHERE goal_x IS NOT NULL AND "
                            "NOT EXISTS (SELECT 1 FROM motion_goals g WHERE g.id = m.id)"));
    REACHDB_TRY(
        report_rows(lib, problems, "R*Tree entry without a motion goal",
                    "SELECT id FROM motion_goals g WHERE NOT EXISTS "
                    "(SELECT 1 FROM motions m WHERE m.id = g.id AND m.goal_x IS NOT NULL)"));
    REACHDB_TRY(report_rows(lib, problems, "R*Tree goal differs from the motion's goal",
                            "SELECT m.id FROM motions m JOIN motion_goals g ON g.id = m.id "
                            "WHERE g.x <> m.goal_x OR g.y <> m.goal_y OR g.z <> m.goal_z"));
    REACHDB_TRY(report_rows(lib, problems, "no frames row",
                            "SELECT id FROM motions m WHERE NOT EXISTS "
                            "(SELECT 1 FROM motion_frames f WHERE f.motion_id = m.id)"));
    REACHDB_TRY(report_rows(lib, problems, "imported motion without its original file",
                            "SELECT id FROM motions m WHERE source = 'imported' AND NOT EXISTS "
                            "(SELECT 1 FROM imported_files i WHERE i.motion_id = m.id)"));
    {
        REACHDB_ASSIGN_OR_RETURN(
            Statement stmt,
            c.prepare(
                "SELECT j.key, i.item_index, j.item_count FROM job_items i JOIN jobs j ON j.id = "
                "i.job_id "
                "WHERE i.item_index < 0 OR i.item_index >= j.item_count"));
        REACHDB_TRY(stmt.each_row([&](Statement& s) {
            problems.add("job item", cat("job '", s.column_text(0), "' item ", s.column_int(1),
                                         " is outside 0 to ", s.column_int(2) - 1));
        }));
    }

    {
        // Skeleton offsets as stored, judged as the store judges them on the way in.
        REACHDB_ASSIGN_OR_RETURN(Statement ids, c.prepare("SELECT id FROM skeletons ORDER BY id"));
        std::vector<int64_t> skeletons;
        REACHDB_TRY(ids.each_row([&](Statement& s) { skeletons.push_back(s.column_int(0)); }));
        for (int64_t id : skeletons) {
            auto sk = read_skeleton(lib, id);
            if (!sk) {
                problems.add("skeleton unreadable", cat("skeleton ", id, ": ", sk.error().message));
                continue;
            }
            for (size_t j = 0; j < sk->offsets_m.size(); ++j)
                if (auto problem = joint_offset_problem(sk->offsets_m[j]))
                    problems.add("skeleton offset", cat("skeleton ", id, " joint ",
                                                        quote(sk->joint_names[j]), ": ", *problem));
        }
    }
    {
        // Imported files must still be the bytes that were imported.
        REACHDB_ASSIGN_OR_RETURN(Statement files,
                                 c.prepare("SELECT motion_id, file_name, sha256, bytes FROM "
                                           "imported_files ORDER BY motion_id"));
        REACHDB_TRY(files.each_row([&](Statement& s) {
            const auto blob = s.column_blob(3);
            if (sha256_hex(std::span<const unsigned char>(blob.data(), blob.size())) !=
                s.column_text(2))
                problems.add("imported file checksum",
                             cat("motion ", s.column_int(0), ": imported file '", s.column_text(1),
                                 "' does not match its SHA-256"));
        }));
    }

    // Frames: headers, sizes, counts against the row, finite unit-quaternion poses.
    REACHDB_ASSIGN_OR_RETURN(
        Statement stmt,
        c.prepare("SELECT m.id, m.source, m.keyframe_count, m.frame_count, f.keyframes, f.frames "
                  "FROM motions m JOIN motion_frames f ON f.motion_id = m.id ORDER BY m.id"));
    for (;;) {
        REACHDB_ASSIGN_OR_RETURN(const bool row, stmt.step());
        if (!row) break;
        ++report.motions_checked;
        const int64_t id = stmt.column_int(0);
        auto source = parse_source(stmt.column_text(1));
        if (!source) {
            problems.add("unknown source", cat("motion ", id, ": ", source.error().message));
            continue;
        }
        const bool imported = *source == MotionSource::kImported;
        const int64_t want[2] = {stmt.column_int(2), stmt.column_int(3)};
        const char* names[2] = {"keyframe", "frame"};
        for (int b = 0; b < 2; ++b) {
            const auto blob = stmt.column_blob(4 + b);
            auto h = read_frame_blob_header(blob);
            if (!h) {
                problems.add(cat(names[b], " BLOB malformed"),
                             cat("motion ", id, ": ", names[b], "s: ", h.error().message));
                continue;
            }
            if (h->frame_count != want[b])
                problems.add(cat(names[b], " count mismatch"),
                             cat("motion ", id, ": row says ", want[b], " ", names[b],
                                 "s, BLOB holds ", h->frame_count));
            if (imported) continue;
            if (h->dims != kPoseDims) {
                problems.add(cat(names[b], " dims"),
                             cat("motion ", id, ": ", names[b], " BLOB has ", h->dims,
                                 " dims, a pose has ", kPoseDims));
                continue;
            }
            auto poses = decode_pose_frames(blob);
            if (!poses) continue;  // reported by the header check above
            report.frames_checked += static_cast<int64_t>(poses->size());
            if (auto p = pose_frames_problem(*poses, names[b]))
                problems.add(p->kind, cat("motion ", id, ": ", p->line));
        }
        if (!imported && want[0] != kKeyframeCount)
            problems.add("keyframe count", cat("motion ", id, ": ", want[0],
                                               " keyframes, valid is ", kKeyframeCount));
    }
    problems.finish();
    return report;
}

}  // namespace reachdb::db
