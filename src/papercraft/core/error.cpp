#include "papercraft/core/error.hpp"

namespace papercraft {

void assertion_failed(const char* condition, const char* file, int line,
                      const std::string& message) {
    throw AssertionError(std::string("internal error: ") + message + " (" + condition + " at " +
                         file + ":" + std::to_string(line) + ")");
}

}  // namespace papercraft
