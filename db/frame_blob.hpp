#pragma once
// Frames as a BLOB: a 12-byte header, then frame_count x dims little-endian
// float32 values, frame-major. Reading back gives bit-identical floats (NaN
// payloads included: the bytes are copied, never converted).
//
//   offset 0  u32  magic 'RFRM' (0x4d524652 read little-endian)
//   offset 4  u16  layout version (kFrameBlobVersion)
//   offset 6  u16  dims per frame (91 for the humanoid pose vector)
//   offset 8  u32  frame count
//   offset 12 f32  values
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "core/pose.hpp"
#include "core/result.hpp"

namespace reachdb::db {

inline constexpr uint32_t kFrameBlobMagic = 0x4d524652;  // "RFRM"
inline constexpr uint16_t kFrameBlobVersion = 1;
inline constexpr size_t kFrameBlobHeaderBytes = 12;

struct FrameBlobHeader {
    uint16_t version = kFrameBlobVersion;
    uint16_t dims = 0;
    uint32_t frame_count = 0;
};

// A double as the float32 that stores it, beyond the float range +-inf as
// IEEE 754 rounding gives: a plain static_cast is undefined there (GCC
// assumed it in range and a 1e308 offset passed a finite check as 1e306).
inline float to_float32(double v) {
    constexpr double kMax = std::numeric_limits<float>::max();
    if (v > kMax) return std::numeric_limits<float>::infinity();
    if (v < -kMax) return -std::numeric_limits<float>::infinity();
    return static_cast<float>(v);
}

// Encode frame_count x dims floats (values.size() must equal their product).
std::vector<uint8_t> encode_frame_blob(std::span<const float> values, int dims);
void encode_frame_blob_into(std::span<const float> values, int dims, std::vector<uint8_t>& out);
std::vector<uint8_t> encode_pose_frames(std::span<const PoseVector> frames);

// The header alone, checked against the BLOB's size: a wrong magic, an
// unknown version or a size that is not header + 4 x dims x frames fails.
Result<FrameBlobHeader> read_frame_blob_header(std::span<const uint8_t> blob);

// All values, checked as above.
Result<std::vector<float>> decode_frame_blob(std::span<const uint8_t> blob);
// Pose frames: the BLOB must have dims = kPoseDims.
Result<std::vector<PoseVector>> decode_pose_frames(std::span<const uint8_t> blob);

}  // namespace reachdb::db
