#pragma once
// The progress of a long command on stderr (generate, sweep, eval, export):
// done/total, percent, rate and ETA. On a terminal one line redrawn at most
// every kTerminalPeriodS; otherwise (a log, a pipe, a batch job) a plain
// line every kPlainPeriodS, so logs show the run advancing without
// flooding; nothing with --quiet. The caller's detail (rejections, skips)
// follows the ETA.
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace reachdb::cli {

class ProgressLine {
  public:
    static constexpr double kTerminalPeriodS = 0.5;
    static constexpr double kPlainPeriodS = 10;

    // total: items of the whole job; done_before: of them done by earlier
    // runs (the rate counts this run's only); unit: "items", "motions".
    ProgressLine(int64_t total, int64_t done_before, std::string unit, bool quiet);
    // done_now items of this run are done; drawn when due, or when final.
    void update(int64_t done_now, std::string_view detail = {}, bool final = false);
    // Ends a redrawn line with its newline (call once, after the last update).
    void finish();

  private:
    std::string text(int64_t done_now, std::string_view detail) const;

    int64_t total_, done_before_;
    std::string unit_;
    bool quiet_, tty_;
    bool drawn_ = false;
    std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace reachdb::cli
