#pragma once
// Motions in and out of a library: validated records inserted in BEGIN
// IMMEDIATE batches (all or nothing), read back with bit-identical frames.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/motion.hpp"
#include "core/result.hpp"
#include "db/job.hpp"
#include "db/library.hpp"

namespace reachdb::db {

// A motion with what the library records about where it came from.
struct MotionRecord {
    Motion motion;
    std::optional<int64_t> skeleton_id;  // default: the humanoid of motion.params.height_m
    std::optional<int64_t> model_id;     // required for network motions (see add_model)
    std::optional<int64_t> sweep_id;     // the sweep that produced it (see add_sweep)
    std::optional<int64_t> seed;         // the generator seed of this motion
    std::optional<int64_t> gen_index;    // generated motions: index i, made from (seed, i) alone
    std::optional<bool> validation;      // generated motions: in the held-out validation split
    std::vector<std::string> tags;
    // Imported clips: frames are the file's channel values, frame_dims per
    // frame, instead of pose vectors (see import_bvh).
    int frame_dims = kPoseDims;
    std::vector<float> raw_frames;

    // Finite parameters in range, unit goal quaternion, 11 keyframes, finite
    // frames, metrics finite or NaN (not measured).
    Status validate() const;
};

struct StoredMotion {
    int64_t id = 0;
    MotionRecord record;
    std::string created_at;  // ISO 8601 UTC
};

// Insert one motion inside the caller's WriteTransaction; returns its id.
Result<int64_t> insert_motion(Library& library, const MotionRecord& record,
                              const std::string& created_at);

// Insert a batch in one BEGIN IMMEDIATE transaction: every record is
// validated first, and any failure rolls the whole batch back. When a job is
// given, its items are marked done in the same transaction, so a resumed run
// never repeats or skips one.
Result<std::vector<int64_t>> insert_motions(Library& library, std::span<const MotionRecord> records,
                                            const JobItems& job_items = {});
// The same inside the caller's open WriteTransaction, which may hold rows of
// its own (generate's rejection counts); the caller commits or rolls back.
Result<std::vector<int64_t>> insert_motions_in_transaction(Library& library,
                                                           std::span<const MotionRecord> records,
                                                           const JobItems& job_items = {});

// A motion with its frames; a frame BLOB of the wrong size is an error.
Result<StoredMotion> read_motion(Library& library, int64_t id);

Result<int64_t> motion_count(Library& library);
Result<int64_t> sweep_motion_count(Library& library, int64_t sweep_id);

// Where each motion came from, by id: its generator index and sweep name
// (unset for motions not made by reachdb generate or sweep).
struct MotionOrigin {
    int64_t id = 0;
    std::optional<int64_t> gen_index;
    std::optional<std::string> sweep;
};
Result<std::vector<MotionOrigin>> motion_origins(Library& library);

}  // namespace reachdb::db
