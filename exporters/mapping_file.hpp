#pragma once
// The joint mapping file of `--mapping FILE` (docs/retarget.md): one JSON
// object from reachdb joint names to the character's bone names, null for an
// optional joint the character lacks:
//   {"RightForeArm": "elbow_r", "RightHand": "wrist_r", "Spine1": null}
// Entries override the mapping found by name (core/joint_mapping.hpp).
#include <filesystem>
#include <string_view>
#include <vector>

#include "core/joint_mapping.hpp"

namespace reachdb {

// Fails naming the file: kIo when it cannot be read, kCorrupt when it is not
// a JSON object, kInvalidInput for an unknown joint, a value that is not a
// string or null, or null for a required joint.
Result<std::vector<MappingOverride>> parse_mapping(std::string_view json_text,
                                                   std::string_view file_name);
Result<std::vector<MappingOverride>> read_mapping_file(const std::filesystem::path& path);

}  // namespace reachdb
