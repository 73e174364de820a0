#pragma once
// What `reachdb sweep` synthesizes (docs/sweep.md): each reach parameter as
// a grid MIN:MAX:STEP, a list A,B,C or one value, their Cartesian product;
// or N random draws (--random N --seed S), each parameter uniform within
// MIN:MAX or over its listed values. Checked with one-line errors naming the
// bad value, and its canonical JSON: the sweep record and, with the model's
// checksum, the resumable job's key.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cli/shard_option.hpp"
#include "core/generate/reach_sampler.hpp"
#include "core/pose.hpp"

namespace reachdb::cli {

// One parameter: the values of a grid, list or single value, or (random
// draws only) a continuous range.
struct SweepAxis {
    std::string option;          // "--heights", for messages
    std::vector<double> values;  // grid / list / single value; empty for a range
    double min = 0, max = 0;     // a range MIN:MAX (random draws)
    bool is_range() const { return values.empty(); }
};

// Text of every option as given; empty = not given.
struct SweepOptions {
    std::string heights, velocities, goal_x, goal_y, goal_z;
    std::string goal_rot = "natural";  // natural | sampled | w,x,y,z[;w,x,y,z...]
    std::int64_t random = 0;           // 0: grid mode
    std::int64_t seed = 1;
    std::string shard = "0/1";  // --shard K/N: a slice of the items (cli/shard_option.hpp)
    double fps = 30;
    bool ik = true;
    bool yes = false;  // allow more than kMaxSweepWithoutYes motions
    // The option each value came from, as messages name it: synth passes its own.
    struct Names {
        std::string heights = "--heights", velocities = "--velocities", goal_x = "--goal-x",
                    goal_y = "--goal-y", goal_z = "--goal-z", goal_rot = "--goal-rot";
    } names;
};

// Without --yes a sweep is at most this many motions: larger is more often a
// typo in a step than a plan (at ~1,000 motions/s, 100,000 take minutes).
inline constexpr std::uint64_t kMaxSweepWithoutYes = 100'000;
// Hard limit: job items are rows in the library.
inline constexpr std::uint64_t kMaxSweepItems = 100'000'000;

// Workspaces by body height for request() and the workspace test: a grid
// has a few heights; random heights are all different, so it stays small.
class WorkspaceCache {
  public:
    const ReachWorkspace& at(double height_m);  // valid until the next call

  private:
    std::vector<std::pair<double, ReachWorkspace>> entries_;
};

struct SweepSpec {
    SweepAxis heights, velocities, goal_x, goal_y, goal_z;
    bool workspace_goals =
        false;  // random draws without goal axes: goals from the sampler's workspace
    enum class Rotation { kNatural, kSampled, kList } rotation = Rotation::kNatural;
    std::vector<Quat> rotations;  // kList
    std::uint64_t random = 0;     // 0: grid
    std::uint64_t seed = 1;
    Shard shard;  // this run's slice of the items; not in the config
    double fps = 30;
    bool ik = true;
    SamplingOptions workspace;       // the sampler's workspace, its defaults
    std::string model_sha256;        // of the model file: another model makes other rows
    std::string method = "network";  // or "generator", "knn", "rbf", "barycentric"
    int64_t example_count = 0;       // blending: the examples,
    std::string examples_sha256;     // and the checksum of their ids

    std::uint64_t item_count() const;
    // This shard's items [shard_first(), shard_end()) of 0..item_count()-1.
    std::uint64_t shard_first() const { return shard.first(item_count()); }
    std::uint64_t shard_end() const { return shard.end(item_count()); }
    // The parameters of item i (grid: heights outermost, then velocities, x,
    // y, z, rotations); the goal may lie outside the workspace.
    ReachParams request(std::uint64_t item, WorkspaceCache& cache) const;
    // Everything that decides the rows, the model's checksum included; not threads or batch size.
    std::string config_json() const;
    std::string default_name() const;  // "sweep-" + 12 hex digits of the config's SHA-256
    // The resumable job's key: the config, and " shard K/N" after it for a
    // shard (unsharded, the key stays as it was before shards).
    std::string job_key() const;
};

// Throws CommandFailed (cli/command_failed.hpp) with a one-line message naming the bad option and
// value.
SweepSpec make_sweep_spec(const SweepOptions& options);

// "0.35,1.1,0.45" -> a point; "w,x,y,z" -> a unit quaternion (w >= 0). Throws CommandFailed.
Vec3 parse_point(const std::string& option, const std::string& text);
Quat parse_quaternion(const std::string& option, const std::string& text);

}  // namespace reachdb::cli
