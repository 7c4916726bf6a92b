# Stage 5b: tabs, labels and packing onto pages. Depends on core only; its input is plain value
# types (layout.hpp). Clipper (libpolyclipping, integer coordinates) lives here only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(polyclipping REQUIRED IMPORTED_TARGET polyclipping)

papercraft_add_library(layout
  SOURCES layout.cpp check.cpp text_metrics.cpp
          detail/polygon.cpp detail/tabs.cpp detail/labels.cpp detail/pack.cpp
  DEPS papercraft::core
  PRIVATE_DEPS PkgConfig::polyclipping TBB::tbb)

# The adapter from the unfolding's and the seam graph's types. A separate target so that the
# layout builds and tests on its own; the pipeline links it.
papercraft_add_library(layout_unfold
  SOURCES from_unfold.cpp
  DEPS papercraft::layout papercraft::unfold papercraft::seams)
