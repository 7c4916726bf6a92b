# The conic surface model: distance, projection, development map, fitting (DESIGN §2, §3, §8).
# Ceres is used only in this folder's .cpp files (and detail/fit_cost.hpp, which the tests and
# seams/refine.cpp include); no public header includes it, so it is a private dependency.
find_package(Ceres REQUIRED)
papercraft_add_library(surface
  SOURCES conic.cpp development.cpp plane_moments.cpp fit.cpp
          detail/fit_cost.cpp detail/initial_guess.cpp
  DEPS papercraft::core
  PRIVATE_DEPS Ceres::ceres)
