#pragma once
// A picture of reach motions for docs and eyeballing: each motion is a row of
// keyframes drawn as body capsules from an oblique front-right view (like
// the paper's Figure 2 image series), written as PNG through cairo.
#include <filesystem>
#include <span>
#include <vector>

#include "core/motion.hpp"
#include "core/result.hpp"

namespace reachdb {

struct StripOptions {
    std::vector<int> keyframes = {0, 2, 4, 6, 8, 10};  // which of the 11 keyframes, left to right
    int cell_width_px = 170;
    int cell_height_px = 300;
    double view_yaw_deg =
        -50;  // camera around the vertical axis from the front; negative: from the right
    bool draw_goal = true;  // the reach goal as a red cross

    Status validate() const;
};

// Fails on an empty list, a motion without keyframes or a bad pose vector,
// and on I/O errors (the file appears whole or not at all).
Status write_keyframe_strip_png(const std::filesystem::path& path, std::span<const Motion> motions,
                                const StripOptions& options = {});

}  // namespace reachdb
