#pragma once
// The metadata a motion row refers to: skeletons, models, sweeps and tags.
// Every add_* is get-or-create and runs inside the caller's transaction (or
// in autocommit when there is none).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/math.hpp"
#include "core/result.hpp"
#include "db/library.hpp"

namespace reachdb::db {

// A skeleton row: the reachdb humanoid of a height, or an imported hierarchy.
struct SkeletonRecord {
    std::string kind = "humanoid";         // "humanoid" or "bvh"
    std::optional<double> height_m;        // body height; unknown for imported clips
    std::vector<std::string> joint_names;  // depth-first
    std::vector<int> joint_parents;        // -1 for a root
    std::vector<Vec3> offsets_m;           // from the parent, parent frame, metres
};

// The humanoid of make_skeleton(height_m), one row per distinct height.
Result<int64_t> humanoid_skeleton_id(Library& library, double height_m);
// A joint offset no skeleton has, as a problem ("offset 1e+306 0 0 m is
// ..."), or nullopt: judged on the stored float32 metres (a double that
// overflows the conversion becomes inf), refused by add_skeleton and
// reported by `reachdb check` with the same words.
inline constexpr double kMaxJointOffsetM = 100.0;  // longer is a unit mistake, not a bone
std::optional<std::string> joint_offset_problem(const Vec3& stored_offset_m);

// A new row for an imported hierarchy (never shared: clips may differ subtly).
Result<int64_t> add_skeleton(Library& library, const SkeletonRecord& skeleton);
Result<SkeletonRecord> read_skeleton(Library& library, int64_t skeleton_id);

struct ModelRecord {
    std::string name;
    std::string file_sha256;                  // hex SHA-256 of the weights file
    std::string training_config_json = "{}";  // e.g. epochs, learning rate, data set
    std::string validation_metrics_json = "{}";

    Status validate() const;
};
// The id of the model with this name and checksum, adding it when new.
Result<int64_t> add_model(Library& library, const ModelRecord& model);

struct SweepRecord {
    std::string name;
    std::string description;
    std::string config_json = "{}";  // the grid or distribution and its seed

    Status validate() const;
};
// The id of the sweep with this name; an existing sweep of the same name
// must have the same config.
Result<int64_t> add_sweep(Library& library, const SweepRecord& sweep);
// Every sweep, by id.
Result<std::vector<SweepRecord>> list_sweeps(Library& library);
// The name of a sweep of this configuration other than `name`, if any: a
// configuration's job is shared, so a second name would store nothing.
Result<std::optional<std::string>> other_sweep_of_config(Library& library,
                                                         const std::string& config_json,
                                                         const std::string& name);

// Motions that a generate run of the same seed and options but another
// --count (`config_json` with its "count" removed) stored for indices
// [first, end): index i is the same motion whatever the count.
struct GeneratedIndices {
    std::string description;  // that run's sweep description
    int64_t motions = 0, first = 0, last = 0;
};
Result<std::optional<GeneratedIndices>> generated_by_another_count(Library& library,
                                                                   const std::string& config_json,
                                                                   int64_t first, int64_t end);

Result<int64_t> tag_id(Library& library, const std::string& name);
Status tag_motion(Library& library, int64_t motion_id, const std::string& tag);
Result<std::vector<std::string>> motion_tags(Library& library, int64_t motion_id);

// A model or sweep named by id ("12") or by name; nullopt when there is none.
Result<std::optional<int64_t>> find_model(Library& library, const std::string& id_or_name);
// Sweeps by name (a name may be "1": never read as an id), or by id.
Result<std::optional<int64_t>> find_sweep(Library& library, const std::string& name);
Result<std::optional<int64_t>> find_sweep_id(Library& library, int64_t id);

}  // namespace reachdb::db
