#pragma once
// The binary FBX container: a tree of named nodes, each with a list of typed
// properties, encoded as FBX 7.4 (32-bit offsets). Layout as Blender's
// io_scene_fbx/encode_bin.py writes and parse_fbx.py reads it (docs/fbx-gltf.md).
// Arrays are stored uncompressed (encoding 0), which every reader accepts.
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "core/result.hpp"

namespace reachdb {

inline constexpr std::uint32_t kFbxVersion = 7400;

// Raw bytes (type 'R'), as opposed to a string (type 'S').
struct FbxBytes {
    std::string bytes;
};

// One property; the alternative picks the FBX type code:
// C bool, Y int16, I int32, L int64, F float, D double, S string, R bytes,
// and the arrays b (bool), i (int32), l (int64), f (float), d (double).
using FbxProperty =
    std::variant<bool, std::int16_t, std::int32_t, std::int64_t, float, double, std::string,
                 FbxBytes, std::vector<bool>, std::vector<std::int32_t>, std::vector<std::int64_t>,
                 std::vector<float>, std::vector<double>>;

struct FbxNode {
    std::string name;  // at most 255 bytes
    std::vector<FbxProperty> properties;
    std::vector<FbxNode> children;

    // Append a child and return it, for building trees in place.
    FbxNode& add(std::string child_name, std::vector<FbxProperty> child_properties = {});
};

// The FBX type code of a property ('C', 'I', 'd', ...).
char fbx_type_code(const FbxProperty& property);

// The whole file: header, the top-level nodes, the closing null record and
// the footer. Fails when a name is longer than 255 bytes or the file would
// exceed the 4 GiB that 7.4's 32-bit offsets can address.
Result<std::string> encode_fbx_binary(const std::vector<FbxNode>& top_level,
                                      std::uint32_t version = kFbxVersion);

}  // namespace reachdb
