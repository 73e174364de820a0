#include "core/nn/thread_chooser.hpp"

#include <algorithm>

namespace reachdb::nn {

ThreadChooser::ThreadChooser(int max_threads, bool measure)
    : max_(std::max(1, max_threads)), measure_(measure && max_ > 1), chosen_(max_) {}

ThreadChooser ThreadChooser::automatic(int max_threads) { return {max_threads, true}; }
ThreadChooser ThreadChooser::fixed(int threads) { return {threads, false}; }

int ThreadChooser::next() const {
    if (!measure_) return max_;
    if (unit_ < kProbe) return 1;
    if (unit_ < 2 * kProbe) return max_;
    return chosen_;
}

namespace {
template <std::size_t N>
double median(std::array<double, N> v) {
    std::nth_element(v.begin(), v.begin() + N / 2, v.end());
    return v[N / 2];
}
}  // namespace

void ThreadChooser::record(double seconds) {
    if (!measure_) return;
    if (unit_ > 0 && unit_ < kProbe) one_s_[std::size_t(unit_ - 1)] = seconds;
    if (unit_ > kProbe && unit_ < 2 * kProbe) all_s_[std::size_t(unit_ - kProbe - 1)] = seconds;
    if (unit_ == 2 * kProbe - 1) chosen_ = median(all_s_) < kAllMustWin * median(one_s_) ? max_ : 1;
    if (++unit_ == kWindow) unit_ = 0;
}

}  // namespace reachdb::nn
