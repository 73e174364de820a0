#include "exporters/npy_file.hpp"

#include <bit>
#include <cassert>
#include <cstring>
#include <functional>
#include <numeric>

namespace reachdb {

static_assert(std::endian::native == std::endian::little,
              ".npy files are written as '<' (little-endian): a big-endian build needs swaps");

namespace {
constexpr char kMagic[] = "\x93NUMPY";
constexpr std::size_t kMagicBytes = 6, kPreambleBytes = kMagicBytes + 2 + 2;
constexpr std::size_t kAlignment = 64;  // numpy pads the header so the data is aligned

std::string encode(const char* descr, const void* data, std::size_t value_bytes, std::size_t count,
                   const std::vector<long>& shape) {
    assert(std::accumulate(shape.begin(), shape.end(), 1L, std::multiplies<>()) == long(count));
    std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (";
    for (std::size_t i = 0; i < shape.size(); ++i)
        dict += (i > 0 ? ", " : "") + std::to_string(shape[i]);
    dict += shape.size() == 1 ? ",), }" : "), }";  // a Python tuple: (N,) or (N, M)
    const std::size_t padded =
        (kPreambleBytes + dict.size() + 1 + kAlignment - 1) / kAlignment * kAlignment;
    dict.append(padded - kPreambleBytes - dict.size() - 1, ' ');
    dict += '\n';
    std::string out(kMagic, kMagicBytes);
    out += char(1);  // major version
    out += char(0);
    const auto header_bytes = std::uint16_t(dict.size());
    out += char(header_bytes & 0xff);
    out += char(header_bytes >> 8);
    out += dict;
    out.append(static_cast<const char*>(data), count * value_bytes);
    return out;
}
}  // namespace

std::string encode_npy(std::span<const float> values, const std::vector<long>& shape) {
    return encode("<f4", values.data(), sizeof(float), values.size(), shape);
}

std::string encode_npy(std::span<const std::int64_t> values, const std::vector<long>& shape) {
    return encode("<i8", values.data(), sizeof(std::int64_t), values.size(), shape);
}

}  // namespace reachdb
