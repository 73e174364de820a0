#pragma once
// A picture of reach motions for docs and eyeballing (`reachdb preview`): each
// motion is a row of keyframes drawn as body capsules from the front-right
// three-quarter view (like the paper's Figure 2 image series) or from the
// right side, optionally with the palm path and its speed against minimum
// jerk, written as PNG through cairo.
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
    // The palm path over the whole motion in every cell, and a panel at the
    // row's end with the palm speed over time beside the minimum-jerk profile
    // of the same path length and peak speed (Flash & Hogan 1985).
    bool draw_plot = false;
    std::vector<std::string> row_titles;  // empty or one per motion: starts each row's label

    Status validate() const;
};

// The poses drawn are the dense frames nearest each keyframe's time (what an
// exported clip plays, after any post-processing), or the keyframes of a
// motion without frames. Fails on an empty list, a motion without keyframes
// or a bad pose vector, and on I/O errors (the file appears whole or not at all).
Status write_keyframe_strip_png(const std::filesystem::path& path, std::span<const Motion> motions,
                                const StripOptions& options = {});

}  // namespace reachdb
