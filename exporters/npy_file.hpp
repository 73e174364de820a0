#pragma once
// NumPy's .npy file, format version 1.0 (numpy.lib.format), which
// numpy.load and torch read without reachdb: the magic "\x93NUMPY", version
// 1.0, a little-endian u16 header length, the ASCII header
// {'descr': '<f4', 'fortran_order': False, 'shape': (N, M), } padded with
// spaces and a '\n' to a multiple of 64 bytes, then the values in C order.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace reachdb {

// `shape` must multiply to values.size() (an assert: the callers' own arrays).
std::string encode_npy(std::span<const float> values, const std::vector<long>& shape);
std::string encode_npy(std::span<const std::int64_t> values, const std::vector<long>& shape);

}  // namespace reachdb
