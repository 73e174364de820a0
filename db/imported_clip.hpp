#pragma once
// Clips imported from files (BVH mocap of any skeleton) kept next to the
// generated motions: a motion row of source 'imported' with the file's own
// hierarchy as its skeleton, its channel values as frames, and the file's
// bytes exactly as read, so an export writes it back unchanged. The format
// parsing lives with the caller (cli/import_command.cpp uses exporters/bvh).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "db/catalog.hpp"
#include "db/library.hpp"

namespace reachdb::db {

struct ImportedFile {
    std::string file_name;  // as given on import, for messages and export
    std::string format = "bvh";
    std::string bytes;  // the file exactly
};

struct ImportedClip {
    SkeletonRecord skeleton;            // kind "bvh": the file's hierarchy, offsets in metres
    int channel_count = 0;              // values per frame
    std::vector<float> channel_values;  // frames x channel_count, file units and degrees
    double fps = 30;
    double duration_s = 0;  // (frames - 1) / fps
    std::vector<std::string> tags;
    ImportedFile file;
};

// Import clips in one transaction (all or none); returns their motion ids.
Result<std::vector<int64_t>> import_clips(Library& library, std::span<const ImportedClip> clips);

// The motion id of an earlier import of the same bytes (by SHA-256), if any.
Result<std::optional<int64_t>> find_imported(Library& library, const std::string& bytes);

// The original file of an imported motion.
Result<ImportedFile> read_imported_file(Library& library, int64_t motion_id);

}  // namespace reachdb::db
