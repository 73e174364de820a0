#pragma once
// --fps of the commands that make motions (synth, sweep, eval), checked
// against the one bound every frame rate takes (core/motion.hpp).
#include "cli/command_failed.hpp"
#include "core/motion.hpp"
#include "core/text.hpp"

namespace reachdb::cli {

inline void check_fps_option(double fps) {
    if (!valid_fps(fps))
        fail(Error{
            cat("--fps ", fps, " is out of range: valid is above 0 to ", kMaxFps, " frames/s")});
}

}  // namespace reachdb::cli
