#pragma once
// A reach motion as every part of reachdb passes it around: the parameters
// that made it, its 11 keyframes, its dense frames and its quality metrics.
#include <cmath>
#include <string_view>
#include <vector>

#include "core/pose.hpp"
#include "core/result.hpp"
#include "core/text.hpp"

namespace reachdb {

// Keyframes: the start pose and the poses at t = 1/10 ... 10/10 of the
// duration (the paper's f0..f9 network outputs follow the start pose).
inline constexpr int kKeyframeCount = 11;
inline constexpr int kNetworkCount = kKeyframeCount - 1;

// How a motion was made: the ground-truth generator, the network chain, an
// imported file, or blended from example motions by a classic method
// (core/blend: k nearest neighbours, radial basis functions, barycentric).
enum class MotionSource { kGroundTruth, kNetwork, kImported, kKnn, kRbf, kBarycentric };
inline constexpr MotionSource kMotionSources[] = {
    MotionSource::kGroundTruth, MotionSource::kNetwork, MotionSource::kImported,
    MotionSource::kKnn,         MotionSource::kRbf,     MotionSource::kBarycentric};

inline std::string_view source_name(MotionSource s) {
    switch (s) {
        case MotionSource::kGroundTruth:
            return "ground-truth";
        case MotionSource::kNetwork:
            return "network";
        case MotionSource::kImported:
            return "imported";
        case MotionSource::kKnn:
            return "knn";
        case MotionSource::kRbf:
            return "rbf";
        case MotionSource::kBarycentric:
            return "barycentric";
    }
    return "";
}

// The source source_name gives this text; any other text is refused.
inline Result<MotionSource> parse_source(std::string_view text) {
    for (MotionSource s : kMotionSources)
        if (source_name(s) == text) return s;
    return Error{cat("motion source '", text,
                     "' is unknown: valid are ground-truth, network, imported, knn, rbf, "
                     "barycentric")};
}

// Quality of a motion; NaN where not measured.
struct MotionMetrics {
    double hand_position_error_m = NAN;  // palm centre to goal at the last frame
    double hand_rotation_error_rad = NAN;
    double min_clearance_m = NAN;      // smallest self-collision clearance over the frames
    double max_foot_slide_m = NAN;     // largest heel or toe displacement from the start
    double limit_violation_rad = NAN;  // largest joint-range excess over the frames
    double com_margin_m =
        NAN;                 // smallest distance of the COM projection inside the support polygon
    double jerk_mps3 = NAN;  // RMS jerk of the palm path, m/s^3
    double path_straightness = NAN;  // palm path length / straight distance, >= 1
    // The body around the hand (issue 13; core/generate/naturalness.hpp
    // measures more): the head's facing against the line from the eyes to
    // the goal at the last frame, the fastest and the last palm speed.
    double head_goal_angle_rad = NAN;
    double peak_hand_speed_mps = NAN;
    double end_hand_speed_mps = NAN;
    // Network motions: the residuals before the IK post-processing (the
    // fields above are after it); NaN when not post-processed.
    double uncorrected_hand_position_error_m = NAN;
    double uncorrected_hand_rotation_error_rad = NAN;
    double uncorrected_foot_slide_m = NAN;
};

// The reaching hand. Every solver and network works on right-hand reaches; a
// left-hand motion is the mirror image (core/mirror.hpp) of the right-hand
// reach toward the mirrored goal, stored with the real (left-hand) goal.
enum class Hand { kRight, kLeft };

inline std::string_view hand_name(Hand h) { return h == Hand::kLeft ? "left" : "right"; }

// The hand hand_name gives this text; any other text is refused.
inline Result<Hand> parse_hand(std::string_view text) {
    for (Hand h : {Hand::kRight, Hand::kLeft})
        if (hand_name(h) == text) return h;
    return Error{cat("hand '", text, "' is unknown: valid are right, left")};
}

// Frame rates a motion may have, frames/s: above 0 to kMaxFps. Above it a
// value is a unit mistake; the store, synthesis, the exporters and every
// command's --fps take this one bound.
inline constexpr double kMaxFps = 1000.0;
inline bool valid_fps(double fps) { return fps > 0 && fps <= kMaxFps; }  // false for NaN

struct Motion {
    MotionSource source = MotionSource::kGroundTruth;
    Hand hand = Hand::kRight;
    ReachParams params;  // goal of `hand`
    double duration_s = 0;
    double fps = 30;
    std::vector<PoseVector> keyframes;  // kKeyframeCount poses
    std::vector<PoseVector> frames;     // dense, at fps, first = start pose, last = end pose
    MotionMetrics metrics;
};

}  // namespace reachdb
