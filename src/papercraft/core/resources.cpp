#include "papercraft/core/resources.hpp"

#include <sys/resource.h>

#include <string>

#include "papercraft/core/error.hpp"
#include "papercraft/core/progress.hpp"

namespace papercraft {

double peak_memory_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

void report_progress(const ProgressCallback& callback, std::string_view stage, double fraction) {
    if (callback && !callback(stage, fraction))
        throw CancelledError("cancelled during stage '" + std::string(stage) + "'");
}

}  // namespace papercraft
