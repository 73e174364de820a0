#include "db/frame_blob.hpp"

#include <bit>
#include <cassert>
#include <cstring>

#include "core/text.hpp"

namespace reachdb::db {

namespace {

void put_u16(uint8_t* p, uint16_t v) {
    p[0] = static_cast<uint8_t>(v);
    p[1] = static_cast<uint8_t>(v >> 8);
}
void put_u32(uint8_t* p, uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint16_t get_u16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t get_u32(const uint8_t* p) {
    return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
           (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

// Copy floats to little-endian bytes: a plain copy on little-endian hosts.
void floats_to_le(const float* src, size_t n, uint8_t* dst) {
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(dst, src, n * sizeof(float));
    } else {
        for (size_t i = 0; i < n; ++i) put_u32(dst + 4 * i, std::bit_cast<uint32_t>(src[i]));
    }
}
void le_to_floats(const uint8_t* src, size_t n, float* dst) {
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(dst, src, n * sizeof(float));
    } else {
        for (size_t i = 0; i < n; ++i) dst[i] = std::bit_cast<float>(get_u32(src + 4 * i));
    }
}

}  // namespace

void encode_frame_blob_into(std::span<const float> values, int dims, std::vector<uint8_t>& out) {
    assert(dims > 0 && dims <= 0xffff && values.size() % static_cast<size_t>(dims) == 0);
    const auto count = static_cast<uint32_t>(values.size() / static_cast<size_t>(dims));
    out.resize(kFrameBlobHeaderBytes + values.size() * sizeof(float));
    put_u32(out.data(), kFrameBlobMagic);
    put_u16(out.data() + 4, kFrameBlobVersion);
    put_u16(out.data() + 6, static_cast<uint16_t>(dims));
    put_u32(out.data() + 8, count);
    floats_to_le(values.data(), values.size(), out.data() + kFrameBlobHeaderBytes);
}

std::vector<uint8_t> encode_frame_blob(std::span<const float> values, int dims) {
    std::vector<uint8_t> out;
    encode_frame_blob_into(values, dims, out);
    return out;
}

std::vector<uint8_t> encode_pose_frames(std::span<const PoseVector> frames) {
    // PoseVector is a std::array of floats: the frames are contiguous.
    static_assert(sizeof(PoseVector) == kPoseDims * sizeof(float));
    const std::span<const float> values(frames.empty() ? nullptr : frames.front().data(),
                                        frames.size() * kPoseDims);
    return encode_frame_blob(values, kPoseDims);
}

Result<FrameBlobHeader> read_frame_blob_header(std::span<const uint8_t> blob) {
    if (blob.size() < kFrameBlobHeaderBytes)
        return Error{cat("frame BLOB of ", blob.size(), " bytes is shorter than its ",
                         kFrameBlobHeaderBytes, "-byte header")};
    if (get_u32(blob.data()) != kFrameBlobMagic)
        return Error{"frame BLOB does not start with the 'RFRM' magic"};
    FrameBlobHeader h;
    h.version = get_u16(blob.data() + 4);
    h.dims = get_u16(blob.data() + 6);
    h.frame_count = get_u32(blob.data() + 8);
    if (h.version != kFrameBlobVersion)
        return Error{cat("frame BLOB layout version ", h.version, " is unknown: valid is ",
                         kFrameBlobVersion)};
    if (h.dims == 0) return Error{"frame BLOB has 0 dims per frame: valid is 1 or more"};
    const uint64_t expected = kFrameBlobHeaderBytes + uint64_t{4} * h.dims * h.frame_count;
    if (blob.size() != expected)
        return Error{cat("frame BLOB of ", blob.size(), " bytes does not match its header (",
                         h.frame_count, " frames x ", h.dims, " floats = ", expected, " bytes)")};
    return h;
}

Result<std::vector<float>> decode_frame_blob(std::span<const uint8_t> blob) {
    auto h = read_frame_blob_header(blob);
    if (!h) return h.error();
    std::vector<float> values(size_t{h->dims} * h->frame_count);
    le_to_floats(blob.data() + kFrameBlobHeaderBytes, values.size(), values.data());
    return values;
}

Result<std::vector<PoseVector>> decode_pose_frames(std::span<const uint8_t> blob) {
    auto h = read_frame_blob_header(blob);
    if (!h) return h.error();
    if (h->dims != kPoseDims)
        return Error{cat("frame BLOB has ", h->dims, " dims per frame: a pose needs ", kPoseDims)};
    std::vector<PoseVector> frames(h->frame_count);
    if (!frames.empty())
        le_to_floats(blob.data() + kFrameBlobHeaderBytes, frames.size() * kPoseDims,
                     frames.front().data());
    return frames;
}

}  // namespace reachdb::db
