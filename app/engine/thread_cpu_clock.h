#pragma once
// CPU time of the calling thread: what a phase cost, whatever else shares the machine's cores.
#include <ctime>

namespace protoplan::app {

/// Seconds of CPU the calling thread has used since it started (CLOCK_THREAD_CPUTIME_ID).
inline double threadCpuSeconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace protoplan::app
