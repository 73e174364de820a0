#pragma once
// `reachdb view`: one self-contained HTML page that plays reach motions in 3D
// (three.js, inlined with its orbit controls, so nothing is fetched when the
// page is opened), with a clip list filtered by height, velocity and goal,
// play / pause / scrub, and each clip's parameters and metrics.
//
// Each clip is stored as the world-space axis end points of the body
// capsules (core/body_capsules.hpp) per dense frame, in millimetres as
// little-endian int16 in base64: 18 capsules x 2 points x 3 values x 2 bytes
// is 216 bytes a frame, about 14 KB of page for a 1.5 s clip at 30 fps. All
// text (titles, notes from imported files) goes into the page as JSON with
// <, > and & escaped, and the page sets it as text, never as markup.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/motion.hpp"
#include "core/result.hpp"

namespace reachdb {

// Clips in one page: 500 generated reaches (1 to 3 s each) are about 8 MB
// with three.js (0.9 MB of it).
inline constexpr std::size_t kMaxViewerClips = 500;

struct ViewerClip {
    int64_t id = 0;     // the library's motion id
    std::string title;  // shown in the list
    std::string source, hand;
    // Figures shown beside the parameters: name (with its unit) and value.
    std::vector<std::pair<std::string, double>> figures;
    Motion motion;  // params, duration, fps and dense frames are drawn
};

struct ViewerPage {
    std::string title;               // the page and heading, e.g. the library's file name
    std::vector<ViewerClip> clips;   // 1 to kMaxViewerClips
    std::vector<std::string> notes;  // lines shown under the list (skipped motions)
};

// The page's bytes. Fails on no clips or too many, a motion without frames,
// a bad pose vector, or a capsule end point beyond the int16 mm range (32 m).
Result<std::string> viewer_html(const ViewerPage& page);

// viewer_html written whole or not at all (exporters/atomic_file.hpp).
Status write_viewer_html(const std::filesystem::path& path, const ViewerPage& page);

}  // namespace reachdb
