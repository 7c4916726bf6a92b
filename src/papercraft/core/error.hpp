#pragma once
/// Errors in three tiers (see STYLE.md): bugs are assertions, bad input is an exception from
/// the small hierarchy below, expected algorithmic outcomes are status values in results.
/// Only main() catches; it maps each exception type to an exit code (README, DESIGN §11).

#include <stdexcept>
#include <string>

namespace papercraft {

/// Base of every exception papercraft throws on purpose.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The input cannot be used: unreadable, malformed, empty, degenerate. Exit code 3.
class InvalidInputError : public Error {
public:
    using Error::Error;
};

/// An option value is out of range or inconsistent. Exit code 2.
class InvalidOptionError : public Error {
public:
    using Error::Error;
};

/// Writing an output failed (disk full, permissions). Exit code 1.
class IoError : public Error {
public:
    using Error::Error;
};

/// The run was cancelled through the progress callback (e.g. Ctrl-C). Exit code 130.
class CancelledError : public Error {
public:
    using Error::Error;
};

/// A broken internal invariant: a bug. Exit code 1.
class AssertionError : public Error {
public:
    using Error::Error;
};

[[noreturn]] void assertion_failed(const char* condition, const char* file, int line,
                                   const std::string& message);

}  // namespace papercraft

/// Checks an internal invariant; throws AssertionError with file and line when it fails.
#define PAPERCRAFT_ASSERT(cond, msg)                                               \
    do {                                                                           \
        if (!(cond)) ::papercraft::assertion_failed(#cond, __FILE__, __LINE__, (msg)); \
    } while (0)
