#pragma once
// One clip's request and its clip, shared by `reachdb synth` (the chain) and
// `reachdb blend` (blended example motions): the options --height,
// --velocity, --goal, --goal-rot, --fps, --no-ik, -o; the request checked
// by the rules of one sweep item; the clip written in the format of its
// extension; the residuals printed before and after the IK post-processing.
#include <CLI/CLI.hpp>
#include <string>

#include "cli/export_preset.hpp"
#include "cli/result_output.hpp"
#include "core/nn/measured_synthesis.hpp"

namespace reachdb::cli {

struct ClipRequestCli {
    double height_m = 1.75;
    double velocity_mps = 1.2;
    std::string goal, goal_rot, out;
    double fps = 30;
    bool no_ik = false;
    bool json = false;
};

// The options on a subcommand; `what` names the maker in --no-ik's help.
void add_clip_request_options(CLI::App* cmd, ClipRequestCli& o, const std::string& what);

struct ClipRequest {
    ReachParams params;
    ExportFormat format;
    nn::SynthesisParams synthesis;  // fps, IK post-processing on unless --no-ik
};

// The checked request (fails with one line before any file is touched); a
// goal outside the workspace of the training data is warned about.
ClipRequest clip_request(const ClipRequestCli& cli);

// Writes the motion's clip and reports its frames and residuals.
void write_and_report(const ClipRequestCli& cli, const ClipRequest& request,
                      const nn::MeasuredMotion& m, ResultOutput& out);
// The clip alone (for synth, which commits a library around it).
void write_clip_of(const ClipRequestCli& cli, const ClipRequest& request, const Motion& motion);
void report_clip(const ClipRequestCli& cli, const nn::MeasuredMotion& m, ResultOutput& out);

}  // namespace reachdb::cli
