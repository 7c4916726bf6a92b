#pragma once
/// ceres::GradientChecker's probe as the Jacobian tests use it (fit_cost_test, refine_test):
/// 1e-6 relative precision, the error log as a test failure. Header-only: only tests that link
/// Ceres include it.

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

namespace papercraft::test {

/// Under AddressSanitizer the results are not requested: ProbeResults holds Eigen matrices
/// allocated inside the (uninstrumented) Ceres library, and Eigen's allocator choice differs
/// between instrumented and uninstrumented code, so freeing them here would be reported as a
/// bad free.
inline bool probe(const ceres::GradientChecker& checker, const double* const* params) {
#if defined(__SANITIZE_ADDRESS__)
    return checker.Probe(params, 1e-6, nullptr);
#else
    ceres::GradientChecker::ProbeResults results;
    const bool ok = checker.Probe(params, 1e-6, &results);
    if (!ok) ADD_FAILURE() << results.error_log;
    return ok;
#endif
}

}  // namespace papercraft::test
