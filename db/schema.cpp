#include "db/schema.hpp"

#include "core/text.hpp"

namespace reachdb::db {

namespace {

// Version 1: skeletons, models, sweeps, motions with their frames, tags and
// the R*Tree over goal positions (kept in step with motions by triggers).
constexpr std::string_view kSchemaV1 = R"sql(
CREATE TABLE skeletons (
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK (kind IN ('humanoid', 'bvh')),
  height_m REAL,                       -- body height; NULL when unknown (imported clips)
  joint_count INTEGER NOT NULL CHECK (joint_count > 0),
  joint_names TEXT NOT NULL,           -- one name per line, depth-first order
  joint_parents TEXT NOT NULL,         -- comma-separated parent indices, -1 for a root
  offsets BLOB NOT NULL                -- frame BLOB, joint_count x 3 floats, metres, parent frame
);
CREATE UNIQUE INDEX skeletons_humanoid_height ON skeletons(height_m) WHERE kind = 'humanoid';

CREATE TABLE models (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  file_sha256 TEXT NOT NULL,           -- hex SHA-256 of the weights file
  training_config TEXT NOT NULL DEFAULT '{}',     -- JSON
  validation_metrics TEXT NOT NULL DEFAULT '{}',  -- JSON
  created_at TEXT NOT NULL,
  UNIQUE (name, file_sha256)
);

CREATE TABLE sweeps (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  description TEXT NOT NULL DEFAULT '',
  config TEXT NOT NULL DEFAULT '{}',   -- JSON: the parameter grid or distribution and its seed
  created_at TEXT NOT NULL
);

CREATE TABLE motions (
  id INTEGER PRIMARY KEY,
  source TEXT NOT NULL CHECK (source IN ('ground-truth', 'network', 'imported')),
  skeleton_id INTEGER NOT NULL REFERENCES skeletons(id),
  model_id INTEGER REFERENCES models(id),
  sweep_id INTEGER REFERENCES sweeps(id),
  seed INTEGER,
  height_m REAL,
  speed_mps REAL,                      -- reach velocity: peak hand speed
  goal_x REAL, goal_y REAL, goal_z REAL,             -- palm centre at the end, start frame, metres
  goal_qw REAL, goal_qx REAL, goal_qy REAL, goal_qz REAL,  -- RightHand world rotation at the end
  duration_s REAL NOT NULL,
  fps REAL NOT NULL,
  keyframe_count INTEGER NOT NULL,
  frame_count INTEGER NOT NULL,        -- dense frames
  created_at TEXT NOT NULL,            -- ISO 8601 UTC
  hand_position_error_m REAL,
  hand_rotation_error_rad REAL,
  min_clearance_m REAL,
  max_foot_slide_m REAL,
  limit_violation_rad REAL,
  com_margin_m REAL,
  jerk_mps3 REAL,
  path_straightness REAL,
  CHECK (source <> 'network' OR model_id IS NOT NULL),
  CHECK (source = 'imported' OR (height_m IS NOT NULL AND speed_mps IS NOT NULL AND goal_x IS NOT NULL
         AND goal_y IS NOT NULL AND goal_z IS NOT NULL AND goal_qw IS NOT NULL))
);
CREATE INDEX motions_height ON motions(height_m);
CREATE INDEX motions_speed ON motions(speed_mps);
CREATE INDEX motions_sweep ON motions(sweep_id);
CREATE INDEX motions_model ON motions(model_id);

-- Frames apart from the motion rows so that scans of motions stay small.
CREATE TABLE motion_frames (
  motion_id INTEGER PRIMARY KEY REFERENCES motions(id) ON DELETE CASCADE,
  keyframes BLOB NOT NULL,             -- frame BLOB, keyframe_count x dims
  frames BLOB NOT NULL                 -- frame BLOB, frame_count x dims
);

CREATE TABLE tags (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE
);
CREATE TABLE motion_tags (
  tag_id INTEGER NOT NULL REFERENCES tags(id) ON DELETE CASCADE,
  motion_id INTEGER NOT NULL REFERENCES motions(id) ON DELETE CASCADE,
  PRIMARY KEY (tag_id, motion_id)
) WITHOUT ROWID;
CREATE INDEX motion_tags_motion ON motion_tags(motion_id);

-- Goal positions; the R*Tree stores float32 boxes rounded outwards, so
-- queries use it to find candidates and test the exact REAL columns.
CREATE VIRTUAL TABLE motion_goals USING rtree(id, min_x, max_x, min_y, max_y, min_z, max_z);
CREATE TRIGGER motions_goal_insert AFTER INSERT ON motions WHEN NEW.goal_x IS NOT NULL BEGIN
  INSERT INTO motion_goals VALUES (NEW.id, NEW.goal_x, NEW.goal_x, NEW.goal_y, NEW.goal_y, NEW.goal_z, NEW.goal_z);
END;
CREATE TRIGGER motions_goal_delete AFTER DELETE ON motions BEGIN
  DELETE FROM motion_goals WHERE id = OLD.id;
END;
CREATE TRIGGER motions_goal_update AFTER UPDATE OF goal_x, goal_y, goal_z ON motions BEGIN
  DELETE FROM motion_goals WHERE id = OLD.id;
  INSERT INTO motion_goals SELECT NEW.id, NEW.goal_x, NEW.goal_x, NEW.goal_y, NEW.goal_y, NEW.goal_z, NEW.goal_z
    WHERE NEW.goal_x IS NOT NULL;
END;
)sql";

// Version 2: resumable jobs, and the original bytes of imported files.
constexpr std::string_view kSchemaV2 = R"sql(
CREATE TABLE jobs (
  id INTEGER PRIMARY KEY,
  key TEXT NOT NULL UNIQUE,            -- the command's identity: its canonical options
  description TEXT NOT NULL DEFAULT '',
  item_count INTEGER NOT NULL CHECK (item_count >= 0),
  created_at TEXT NOT NULL
);
CREATE TABLE job_items (
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  item_index INTEGER NOT NULL,
  PRIMARY KEY (job_id, item_index)
) WITHOUT ROWID;

CREATE TABLE imported_files (
  motion_id INTEGER PRIMARY KEY REFERENCES motions(id) ON DELETE CASCADE,
  file_name TEXT NOT NULL,
  format TEXT NOT NULL CHECK (format IN ('bvh')),
  sha256 TEXT NOT NULL,
  bytes BLOB NOT NULL                  -- the file exactly as imported
);
)sql";

// Version 3: the goal R*Tree also carries the exact goals (auxiliary
// columns), so radius and nearest queries test distances without reading
// the motion rows of candidates they then reject.
constexpr std::string_view kSchemaV3 = R"sql(
DROP TRIGGER motions_goal_insert;
DROP TRIGGER motions_goal_delete;
DROP TRIGGER motions_goal_update;
DROP TABLE motion_goals;
CREATE VIRTUAL TABLE motion_goals USING rtree(id, min_x, max_x, min_y, max_y, min_z, max_z, +x, +y, +z);
INSERT INTO motion_goals SELECT id, goal_x, goal_x, goal_y, goal_y, goal_z, goal_z, goal_x, goal_y, goal_z
  FROM motions WHERE goal_x IS NOT NULL;
CREATE TRIGGER motions_goal_insert AFTER INSERT ON motions WHEN NEW.goal_x IS NOT NULL BEGIN
  INSERT INTO motion_goals VALUES (NEW.id, NEW.goal_x, NEW.goal_x, NEW.goal_y, NEW.goal_y, NEW.goal_z, NEW.goal_z,
                                   NEW.goal_x, NEW.goal_y, NEW.goal_z);
END;
CREATE TRIGGER motions_goal_delete AFTER DELETE ON motions BEGIN
  DELETE FROM motion_goals WHERE id = OLD.id;
END;
CREATE TRIGGER motions_goal_update AFTER UPDATE OF goal_x, goal_y, goal_z ON motions BEGIN
  DELETE FROM motion_goals WHERE id = OLD.id;
  INSERT INTO motion_goals SELECT NEW.id, NEW.goal_x, NEW.goal_x, NEW.goal_y, NEW.goal_y, NEW.goal_z, NEW.goal_z,
                                  NEW.goal_x, NEW.goal_y, NEW.goal_z WHERE NEW.goal_x IS NOT NULL;
END;
)sql";

// Version 4: generated motions record their index (motion i of a run is
// made from (seed, i) alone, so shards and resumed runs can be checked and
// merged in index order) and the validation split; generate jobs count
// their rejections by reason in the transactions that mark their items done.
constexpr std::string_view kSchemaV4 = R"sql(
ALTER TABLE motions ADD COLUMN gen_index INTEGER CHECK (gen_index >= 0);
ALTER TABLE motions ADD COLUMN is_validation INTEGER CHECK (is_validation IN (0, 1));
CREATE UNIQUE INDEX motions_sweep_index ON motions(sweep_id, gen_index) WHERE gen_index IS NOT NULL;
CREATE TABLE job_rejections (
  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,
  reason TEXT NOT NULL,                -- reject_reason_name, e.g. 'unreachable'
  count INTEGER NOT NULL CHECK (count >= 0),
  PRIMARY KEY (job_id, reason)
) WITHOUT ROWID;
)sql";

// Version 5: the reaching hand (left-hand motions are mirrored right-hand
// reaches, core/mirror.hpp), and the residuals of network motions before
// their IK post-processing (NULL = not post-processed). No index on hand:
// it has two values, about half the rows each, so an index would not narrow
// a scan and would cost every insert. The store (db/motion_store.cpp) now
// inserts each goal into motion_goals itself: through the trigger, every
// motion insert ran as a statement writing a virtual table, which cost a
// third of a keyframes-only insert (bench/db_bench, docs/database.md).
// Updates and deletes of goals stay with their triggers.
constexpr std::string_view kSchemaV5 = R"sql(
DROP TRIGGER motions_goal_insert;
ALTER TABLE motions ADD COLUMN hand TEXT NOT NULL DEFAULT 'right' CHECK (hand IN ('right', 'left'));
ALTER TABLE motions ADD COLUMN uncorrected_hand_position_error_m REAL;
ALTER TABLE motions ADD COLUMN uncorrected_hand_rotation_error_rad REAL;
ALTER TABLE motions ADD COLUMN uncorrected_foot_slide_m REAL;
)sql";

// Version 6: one name per quantity: the reach's peak palm speed is
// velocity_mps in the code, the command line (--velocity) and the export
// manifests, so the column follows (it was speed_mps). RENAME COLUMN also
// rewrites the CHECK that names it.
constexpr std::string_view kSchemaV6 = R"sql(
ALTER TABLE motions RENAME COLUMN speed_mps TO velocity_mps;
DROP INDEX motions_speed;
CREATE INDEX motions_velocity ON motions(velocity_mps);
)sql";

// Version 7: the gaze and the hand's speed, measured on every motion.
constexpr std::string_view kSchemaV7 = R"sql(
ALTER TABLE motions ADD COLUMN head_goal_angle_rad REAL;
ALTER TABLE motions ADD COLUMN peak_hand_speed_mps REAL;
ALTER TABLE motions ADD COLUMN end_hand_speed_mps REAL;
)sql";

// Version 8: motions blended from example motions by a classic method
// (source knn, rbf or barycentric: reachdb sweep --method). SQLite cannot
// change a CHECK in place, so the motions table is rebuilt by the procedure
// of https://www.sqlite.org/lang_altertable.html#otheralter: a new table,
// the rows copied, the old dropped, the new renamed, its indexes and
// triggers made again. It runs with foreign keys off (migrate() turns them
// off), else dropping the old table would delete the frames, tags and
// imported files of every motion.
constexpr std::string_view kSchemaV8 = R"sql(
CREATE TABLE motions_v8 (
  id INTEGER PRIMARY KEY,
  source TEXT NOT NULL CHECK (source IN ('ground-truth', 'network', 'imported', 'knn', 'rbf', 'barycentric')),
  skeleton_id INTEGER NOT NULL REFERENCES skeletons(id),
  model_id INTEGER REFERENCES models(id),
  sweep_id INTEGER REFERENCES sweeps(id),
  seed INTEGER,
  height_m REAL,
  velocity_mps REAL,                   -- reach velocity: peak hand speed
  goal_x REAL, goal_y REAL, goal_z REAL,             -- palm centre at the end, start frame, metres
  goal_qw REAL, goal_qx REAL, goal_qy REAL, goal_qz REAL,  -- RightHand world rotation at the end
  duration_s REAL NOT NULL,
  fps REAL NOT NULL,
  keyframe_count INTEGER NOT NULL,
  frame_count INTEGER NOT NULL,        -- dense frames
  created_at TEXT NOT NULL,            -- ISO 8601 UTC
  hand_position_error_m REAL,
  hand_rotation_error_rad REAL,
  min_clearance_m REAL,
  max_foot_slide_m REAL,
  limit_violation_rad REAL,
  com_margin_m REAL,
  jerk_mps3 REAL,
  path_straightness REAL,
  gen_index INTEGER CHECK (gen_index >= 0),
  is_validation INTEGER CHECK (is_validation IN (0, 1)),
  hand TEXT NOT NULL DEFAULT 'right' CHECK (hand IN ('right', 'left')),
  uncorrected_hand_position_error_m REAL,
  uncorrected_hand_rotation_error_rad REAL,
  uncorrected_foot_slide_m REAL,
  head_goal_angle_rad REAL,
  peak_hand_speed_mps REAL,
  end_hand_speed_mps REAL,
  CHECK (source <> 'network' OR model_id IS NOT NULL),
  CHECK (source = 'imported' OR (height_m IS NOT NULL AND velocity_mps IS NOT NULL AND goal_x IS NOT NULL
         AND goal_y IS NOT NULL AND goal_z IS NOT NULL AND goal_qw IS NOT NULL))
);
INSERT INTO motions_v8 SELECT id, source, skeleton_id, model_id, sweep_id, seed, height_m, velocity_mps,
  goal_x, goal_y, goal_z, goal_qw, goal_qx, goal_qy, goal_qz, duration_s, fps, keyframe_count, frame_count,
  created_at, hand_position_error_m, hand_rotation_error_rad, min_clearance_m, max_foot_slide_m,
  limit_violation_rad, com_margin_m, jerk_mps3, path_straightness, gen_index, is_validation, hand,
  uncorrected_hand_position_error_m, uncorrected_hand_rotation_error_rad, uncorrected_foot_slide_m,
  head_goal_angle_rad, peak_hand_speed_mps, end_hand_speed_mps FROM motions;
DROP TABLE motions;
ALTER TABLE motions_v8 RENAME TO motions;
CREATE INDEX motions_height ON motions(height_m);
CREATE INDEX motions_velocity ON motions(velocity_mps);
CREATE INDEX motions_sweep ON motions(sweep_id);
CREATE INDEX motions_model ON motions(model_id);
CREATE UNIQUE INDEX motions_sweep_index ON motions(sweep_id, gen_index) WHERE gen_index IS NOT NULL;
CREATE TRIGGER motions_goal_delete AFTER DELETE ON motions BEGIN
  DELETE FROM motion_goals WHERE id = OLD.id;
END;
CREATE TRIGGER motions_goal_update AFTER UPDATE OF goal_x, goal_y, goal_z ON motions BEGIN
  DELETE FROM motion_goals WHERE id = OLD.id;
  INSERT INTO motion_goals SELECT NEW.id, NEW.goal_x, NEW.goal_x, NEW.goal_y, NEW.goal_y, NEW.goal_z, NEW.goal_z,
                                  NEW.goal_x, NEW.goal_y, NEW.goal_z WHERE NEW.goal_x IS NOT NULL;
END;
)sql";

constexpr Migration kMigrations[] = {
    {1, kSchemaV1}, {2, kSchemaV2}, {3, kSchemaV3}, {4, kSchemaV4},
    {5, kSchemaV5}, {6, kSchemaV6}, {7, kSchemaV7}, {8, kSchemaV8},
};
static_assert(std::size(kMigrations) == kWrittenSchemaVersion);

}  // namespace

std::span<const Migration> schema_migrations() { return kMigrations; }

Status migrate(Connection& conn, std::span<const Migration> migrations, int target_version) {
    // Foreign keys off (a no-op inside a transaction, so before it): a
    // migration that rebuilds a table drops the old one, which with them on
    // would delete the rows that reference it. foreign_key_check proves the
    // result consistent before the commit.
    REACHDB_ASSIGN_OR_RETURN(const int64_t foreign_keys, conn.query_int("PRAGMA foreign_keys"));
    REACHDB_TRY(conn.exec("PRAGMA foreign_keys = OFF"));
    auto restore = [&] { (void)conn.exec(cat("PRAGMA foreign_keys = ", foreign_keys)); };
    if (auto s = conn.exec("BEGIN IMMEDIATE"); !s) {
        restore();
        return s;
    }
    auto fail = [&](Error e) -> Status {
        (void)conn.exec("ROLLBACK");
        restore();
        return e;
    };
    auto current = conn.query_int("PRAGMA user_version");
    if (!current) return fail(current.error());
    for (int version = static_cast<int>(*current) + 1; version <= target_version; ++version) {
        std::string sql;
        for (const Migration& m : migrations)
            if (m.to_version == version) sql += m.sql;
        if (version > kWrittenSchemaVersion) sql += added_metric_columns_sql(version);
        if (sql.empty()) continue;
        if (auto s = conn.exec(sql); !s)
            return fail(Error{cat("migration to schema version ", version,
                                  " failed, library unchanged: ", s.error().message),
                              s.error().kind});
        if (auto s = conn.exec(cat("PRAGMA user_version = ", version)); !s) return fail(s.error());
    }
    {
        auto check = conn.prepare("PRAGMA foreign_key_check");
        if (!check) return fail(check.error());
        auto row = check->step();
        if (!row) return fail(row.error());
        if (*row)
            return fail(corrupt_error(cat("migration to schema version ", target_version,
                                          " left table ", check->column_text(0),
                                          " referring to missing rows, library unchanged")));
    }
    if (auto s = conn.exec(cat("PRAGMA application_id = ", kApplicationId)); !s)
        return fail(s.error());
    if (auto s = conn.exec("COMMIT"); !s) return fail(s.error());
    restore();
    return {};
}

}  // namespace reachdb::db
