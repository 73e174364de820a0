// .npy files as numpy.lib.format version 1.0 lays them out (numpy itself
// reads them in tests/pytorch_cli).
#include "exporters/npy_file.hpp"

#include <catch2/catch.hpp>
#include <cstring>

using namespace reachdb;

namespace {
// The header's text between the preamble and the data.
std::string header_of(const std::string& file) {
    const std::size_t length = std::uint8_t(file[8]) | std::size_t(std::uint8_t(file[9])) << 8;
    return file.substr(10, length);
}
}  // namespace

TEST_CASE("npy files: preamble, header and C-order data", "[exporters][npy]") {
    const std::vector<float> values = {1, 2, 3, 4, 5, 6};
    const std::string f = encode_npy(values, std::vector<long>{2, 3});
    CHECK(f.substr(0, 8) == std::string("\x93NUMPY\x01\x00", 8));
    const std::string header = header_of(f);
    // numpy aligns the data to 64 bytes and ends the header with a newline.
    CHECK((10 + header.size()) % 64 == 0);
    CHECK(header.back() == '\n');
    CHECK(header.rfind("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 0) == 0);
    REQUIRE(f.size() == 10 + header.size() + values.size() * sizeof(float));
    std::vector<float> back(values.size());
    std::memcpy(back.data(), f.data() + 10 + header.size(), back.size() * sizeof(float));
    CHECK(back == values);

    const std::vector<std::int64_t> rows = {7, 8, 9, 10, 11};
    const std::string g = encode_npy(rows, std::vector<long>{5});
    // One axis is a one-element Python tuple.
    CHECK(header_of(g).rfind("{'descr': '<i8', 'fortran_order': False, 'shape': (5,), }", 0) == 0);
    CHECK(g.size() % 64 == (5 * 8) % 64);
}
