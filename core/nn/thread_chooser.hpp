#pragma once
// The automatic thread count (--threads 0) for work made of many like units
// (training batches): all cores when they are free, one thread when another
// process holds a core and the threads' barriers would wait for it (measured
// 3-4x slower than one thread, docs/RESULTS.md "Automatic threads"). It
// decides by measuring, again and again as the load changes: each window of
// units starts with a few at one thread and a few at all, and runs the rest
// at the faster (all cores only when clearly faster). The work must give
// the same result on any thread count (block_product.hpp), so the choice
// changes the speed only.
#include <array>

namespace reachdb::nn {

class ThreadChooser {
  public:
    // Units per window, and per probe of each count (the first of a probe
    // is not timed: it warms caches after a switch). A probe at the slower
    // count costs at most (kProbe - 1) * 3 units of a 4x slowdown: 3 % of
    // the window.
    static constexpr int kWindow = 500, kProbe = 6;
    // All cores are chosen only when their median unit beats one thread's by
    // this factor: when the two are close (another process on a core), one
    // thread loses nothing to itself, and a median of five shrugs off a unit
    // the scheduler preempted.
    static constexpr double kAllMustWin = 0.9;

    // Measures between 1 and max_threads (>= 1; 1 never probes).
    static ThreadChooser automatic(int max_threads);
    // Always `threads` (>= 1).
    static ThreadChooser fixed(int threads);
    // The thread count for the next unit.
    int next() const;
    // The wall time of the unit just run at next()'s count.
    void record(double seconds);
    int max_threads() const { return max_; }

  private:
    ThreadChooser(int max_threads, bool measure);
    int max_;
    bool measure_;
    int unit_ = 0;                                      // in the window
    std::array<double, kProbe - 1> one_s_{}, all_s_{};  // the timed units of each probe
    int chosen_;
};

}  // namespace reachdb::nn
