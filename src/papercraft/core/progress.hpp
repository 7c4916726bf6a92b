#pragma once
/// Progress reporting from long stages to whoever runs them (the CLI draws a bar).

#include <functional>
#include <string_view>

namespace papercraft {

/// Called with a stage name and the fraction of it done, in [0, 1]. Returning false asks the
/// running stage to stop: it then throws CancelledError at its next check.
using ProgressCallback = std::function<bool(std::string_view stage, double fraction)>;

/// Reports progress if a callback is set; throws CancelledError if it asks to stop.
void report_progress(const ProgressCallback& callback, std::string_view stage, double fraction);

}  // namespace papercraft
