#include "exporters/fbx_binary.hpp"

#include <bit>
#include <cstring>
#include <limits>
#include <type_traits>

#include "core/text.hpp"

namespace reachdb {

namespace {

// "Kaydara FBX Binary  " NUL, then 0x1A 0x00 (encode_bin.py _HEAD_MAGIC).
constexpr char kHeadMagic[] = "Kaydara FBX Binary  \0\x1a";  // + the implicit NUL = 23 bytes
constexpr std::size_t kHeadMagicSize = 23;
// A node record of zeros closes a nested list: 3 uint32 + the uint8 name length.
constexpr std::size_t kNullRecordSize = 13;
// Footer bytes as every FBX SDK and Blender file carries them (encode_bin.py).
constexpr unsigned char kFooterId[16] = {0xfa, 0xbc, 0xab, 0x09, 0xd0, 0xc8, 0xd4, 0x66,
                                         0xb1, 0x76, 0xfb, 0x83, 0x1c, 0xf7, 0x26, 0x7e};
constexpr unsigned char kFooterMagic[16] = {0xf8, 0x5a, 0x8c, 0x6a, 0xde, 0xf5, 0xd9, 0x7e,
                                            0xec, 0xe9, 0x0c, 0xe3, 0x75, 0x8f, 0x29, 0x0b};
constexpr std::size_t kFooterZeros = 120;
constexpr std::uint64_t kMaxOffset = std::numeric_limits<std::uint32_t>::max();

// Little-endian appends (x86 and ARM hosts are little-endian; checked below).
static_assert(std::endian::native == std::endian::little,
              "the FBX encoder assumes a little-endian host");

template <class T>
void put(std::string& out, T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

template <class T>
void put_array(std::string& out, const std::vector<T>& values) {
    put<std::uint32_t>(out, static_cast<std::uint32_t>(values.size()));
    put<std::uint32_t>(out, 0);  // encoding: 0 = raw, 1 = zlib
    if constexpr (std::is_same_v<T, bool>) {
        put<std::uint32_t>(out, static_cast<std::uint32_t>(values.size()));
        for (bool v : values) out.push_back(v ? 1 : 0);
    } else {
        put<std::uint32_t>(out, static_cast<std::uint32_t>(values.size() * sizeof(T)));
        for (const T& v : values) put<T>(out, v);
    }
}

void put_property(std::string& out, const FbxProperty& property) {
    out.push_back(fbx_type_code(property));
    std::visit(
        [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, bool>) {
                out.push_back(v ? 1 : 0);  // 'C' is one byte, 1 for true (parse_fbx reads '?')
            } else if constexpr (std::is_same_v<T, std::string>) {
                put<std::uint32_t>(out, static_cast<std::uint32_t>(v.size()));
                out.append(v);
            } else if constexpr (std::is_same_v<T, FbxBytes>) {
                put<std::uint32_t>(out, static_cast<std::uint32_t>(v.bytes.size()));
                out.append(v.bytes);
            } else if constexpr (std::is_arithmetic_v<T>) {
                put<T>(out, v);
            } else {
                put_array(out, v);
            }
        },
        property);
}

std::size_t payload_size(const FbxProperty& property) {
    return std::visit(
        [](const auto& v) -> std::size_t {
            using T = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<T, bool>)
                return 1;
            else if constexpr (std::is_same_v<T, std::string>)
                return 4 + v.size();
            else if constexpr (std::is_same_v<T, FbxBytes>)
                return 4 + v.bytes.size();
            else if constexpr (std::is_arithmetic_v<T>)
                return sizeof(T);
            else if constexpr (std::is_same_v<T, std::vector<bool>>)
                return 12 + v.size();
            else
                return 12 + v.size() * sizeof(typename T::value_type);
        },
        property);
}

// Blender's encode_bin.py writes a null record after a node's children, and
// also after a childless node with no properties (or an AnimationStack /
// AnimationLayer) unless it is the last of its siblings; the FBX SDK expects it.
bool needs_null_record(const FbxNode& node, bool is_last) {
    if (!node.children.empty()) return true;
    const bool always = node.name == "AnimationStack" || node.name == "AnimationLayer";
    return (node.properties.empty() || always) && !is_last;
}

Status check_sizes(const FbxNode& node, std::uint64_t& total) {
    if (node.name.size() > 255)
        return Error{cat("FBX node name of ", node.name.size(), " bytes '", node.name.substr(0, 40),
                         "...': valid is at most 255 bytes")};
    if (node.name.empty()) return Error{"FBX node with an empty name: valid is 1 to 255 bytes"};
    total += 13 + node.name.size() + kNullRecordSize;
    for (const FbxProperty& p : node.properties) total += 1 + payload_size(p);
    for (const FbxNode& c : node.children) REACHDB_TRY(check_sizes(c, total));
    if (total > kMaxOffset)
        return Error{cat("FBX file would exceed ", kMaxOffset,
                         " bytes: valid is what FBX 7.4's "
                         "32-bit offsets address")};
    return Status::success();
}

void put_node(std::string& out, const FbxNode& node, bool is_last) {
    const std::size_t start = out.size();
    put<std::uint32_t>(out, 0);  // end offset, patched below
    put<std::uint32_t>(out, static_cast<std::uint32_t>(node.properties.size()));
    put<std::uint32_t>(out, 0);  // property list length, patched below
    out.push_back(static_cast<char>(node.name.size()));
    out.append(node.name);
    const std::size_t props_start = out.size();
    for (const FbxProperty& p : node.properties) put_property(out, p);
    const auto props_length = static_cast<std::uint32_t>(out.size() - props_start);
    for (std::size_t i = 0; i < node.children.size(); ++i)
        put_node(out, node.children[i], i + 1 == node.children.size());
    if (needs_null_record(node, is_last)) out.append(kNullRecordSize, '\0');
    const auto end = static_cast<std::uint32_t>(out.size());
    std::memcpy(out.data() + start, &end, 4);
    std::memcpy(out.data() + start + 8, &props_length, 4);
}

}  // namespace

FbxNode& FbxNode::add(std::string child_name, std::vector<FbxProperty> child_properties) {
    children.push_back(FbxNode{std::move(child_name), std::move(child_properties), {}});
    return children.back();
}

char fbx_type_code(const FbxProperty& property) {
    static constexpr char kCodes[] = {'C', 'Y', 'I', 'L', 'F', 'D', 'S',
                                      'R', 'b', 'i', 'l', 'f', 'd'};
    static_assert(sizeof(kCodes) == std::variant_size_v<FbxProperty>);
    return kCodes[property.index()];
}

Result<std::string> encode_fbx_binary(const std::vector<FbxNode>& top_level,
                                      std::uint32_t version) {
    if (version < 7000 || version >= 7500)
        return Error{cat("FBX version ", version, ": valid is 7000 to 7499 (32-bit offsets)")};
    std::uint64_t total =
        kHeadMagicSize + 4 + kNullRecordSize + 16 + 4 + 16 + 4 + kFooterZeros + 16;
    for (const FbxNode& node : top_level) REACHDB_TRY(check_sizes(node, total));

    std::string out;
    out.reserve(static_cast<std::size_t>(total));
    out.append(kHeadMagic, kHeadMagicSize);
    put<std::uint32_t>(out, version);
    for (std::size_t i = 0; i < top_level.size(); ++i)
        put_node(out, top_level[i], i + 1 == top_level.size());
    out.append(kNullRecordSize, '\0');  // closes the top-level list

    out.append(reinterpret_cast<const char*>(kFooterId), sizeof(kFooterId));
    out.append(4, '\0');
    // Pad to a multiple of 16; a full 16 when already aligned (encode_bin.py).
    std::size_t pad = ((out.size() + 15) & ~std::size_t{15}) - out.size();
    if (pad == 0) pad = 16;
    out.append(pad, '\0');
    put<std::uint32_t>(out, version);
    out.append(kFooterZeros, '\0');
    out.append(reinterpret_cast<const char*>(kFooterMagic), sizeof(kFooterMagic));
    return out;
}

}  // namespace reachdb
