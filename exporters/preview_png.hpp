#pragma once
// A picture of reach motions for docs and eyeballing: each motion is a row of
// keyframes drawn as body capsules from the front-right three-quarter view
// (like the paper's Figure 2 image series) or from the right side, written as
// PNG through cairo.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/motion.hpp"
#include "core/result.hpp"

namespace reachdb {

// Camera yaw around the vertical axis from the front; negative: from the right.
inline constexpr double kThreeQuarterViewYawDeg = -50;
inline constexpr double kSideViewYawDeg = -90;  // the character faces screen right

struct StripOptions {
    std::vector<int> keyframes = {0, 2, 4, 6, 8, 10};  // which of the 11 keyframes, left to right
    int cell_width_px = 170;
    int cell_height_px = 300;
    double view_yaw_deg = kThreeQuarterViewYawDeg;
    bool draw_goal = true;  // the reach goal as a red cross
    // Where the head faces: a green line from the mid-eye point along the
    // head's forward axis, beside a thin grey line from the eyes to the goal.
    bool draw_gaze = false;
    std::vector<std::string> row_titles;  // empty or one per motion: starts each row's label

    Status validate() const;
};

// Fails on an empty list, a motion without keyframes or a bad pose vector,
// and on I/O errors (the file appears whole or not at all).
Status write_keyframe_strip_png(const std::filesystem::path& path, std::span<const Motion> motions,
                                const StripOptions& options = {});

}  // namespace reachdb
