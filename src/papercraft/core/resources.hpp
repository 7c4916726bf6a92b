#pragma once
/// Wall-clock timing and memory use of the running process.

#include <chrono>

namespace papercraft {

/// Seconds since construction (steady clock).
class Stopwatch {
public:
    Stopwatch() : start_(std::chrono::steady_clock::now()) {}
    double seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

private:
    std::chrono::steady_clock::time_point start_;
};

/// Peak resident set size of this process so far, in MiB (getrusage).
double peak_memory_mb();

}  // namespace papercraft
