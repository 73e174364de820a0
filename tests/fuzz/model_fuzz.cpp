// libFuzzer entry point for the network model and checkpoint readers (built
// with REACHDB_FUZZ=ON and clang; replayed over seeds made by
// model_fuzz_seeds in every build). Each input is decoded as it is and again
// with its checksum recomputed, so mutations reach the payload parser
// instead of stopping at the checksum. Whatever the bytes: no crash, no
// allocation beyond the sanity bounds, a one-line error naming the file, and
// what decodes encodes back to the same bytes.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "exporters/model_file.hpp"

namespace {

constexpr std::string_view kName = "fuzz-input";

void fail(const char* what, const std::string& detail) {
    std::fprintf(stderr, "model_fuzz: %s: %s\n", what, detail.c_str());
    std::abort();
}

void check_error(const reachdb::Error& error) {
    const std::string& m = error.message;
    if (m.find(kName) == std::string::npos) fail("error without the file name", m);
    if (m.find('\n') != std::string::npos) fail("error of several lines", m);
}

// The file's trailing FNV-1a 64 of everything before it (docs/network.md).
void fix_checksum(std::string& bytes) {
    if (bytes.size() < 8) return;
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (std::size_t i = 0; i + 8 < bytes.size(); ++i)
        h = (h ^ static_cast<unsigned char>(bytes[i])) * 0x100000001b3ull;
    std::memcpy(bytes.data() + bytes.size() - 8, &h, 8);
}

void decode_both(std::string_view bytes) {
    if (auto model = reachdb::decode_model(bytes, kName); !model)
        check_error(model.error());
    else if (reachdb::encode_model(*model) != bytes)
        fail("decoded model does not encode to the same bytes", std::to_string(bytes.size()));
    if (auto state = reachdb::decode_checkpoint(bytes, kName); !state)
        check_error(state.error());
    else if (reachdb::encode_checkpoint(*state) != bytes)
        fail("decoded checkpoint does not encode to the same bytes", std::to_string(bytes.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string bytes(reinterpret_cast<const char*>(data), size);
    decode_both(bytes);
    fix_checksum(bytes);
    decode_both(bytes);
    return 0;
}
