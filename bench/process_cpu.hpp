#pragma once
// CPU time of this process (user + system, all threads), seconds. On a shared
// machine rates per CPU second say more than wall-clock rates; times the idle
// machine's 2 cores they estimate the idle throughput (an upper bound: it
// assumes perfect parallel scaling, and OpenMP's spin-waiting counts as CPU).
#include <sys/resource.h>

namespace reachdb::bench {

inline double process_cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace reachdb::bench
