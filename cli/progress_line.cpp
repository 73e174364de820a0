#include "cli/progress_line.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>

#include "cli/duration_text.hpp"
#include "core/text.hpp"

namespace reachdb::cli {

ProgressLine::ProgressLine(int64_t total, int64_t done_before, std::string unit, bool quiet)
    : total_(total),
      done_before_(done_before),
      unit_(std::move(unit)),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

std::string ProgressLine::text(int64_t done_now, std::string_view detail) const {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = t > 0 ? static_cast<double>(done_now) / t : 0;
    const int64_t done = done_before_ + done_now;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : -1;
    std::string line =
        cat(done, "/", total_, " (", 100 * done / std::max<int64_t>(1, total_), "%)  ",
            static_cast<long long>(rate), " ", unit_, "/s  ETA ", format_duration(eta));
    if (!detail.empty()) line += cat("  ", detail);
    return line;
}

void ProgressLine::update(int64_t done_now, std::string_view detail, bool final) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since_s = std::chrono::duration<double>(now - last_draw_).count();
    // A plain log gets no final line: the command's summary follows.
    if (final ? !tty_ : since_s < (tty_ ? kTerminalPeriodS : kPlainPeriodS)) return;
    last_draw_ = now;
    if (tty_) {
        std::cerr << "\r\033[K" << text(done_now, detail) << std::flush;
        drawn_ = true;
    } else {
        std::cerr << "reachdb: " << text(done_now, detail) << "\n" << std::flush;
    }
}

void ProgressLine::finish() {
    if (drawn_) std::cerr << "\n";
    drawn_ = false;
}

}  // namespace reachdb::cli
