#pragma once
// Write a file so that it either appears whole or not at all: write to a
// temporary in the same folder, fsync, rename over the target.
#include <filesystem>
#include <string_view>

#include "core/result.hpp"

namespace reachdb {

Status write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

}  // namespace reachdb
