papercraft_add_library(preprocess
  SOURCES repair.cpp symmetry.cpp components.cpp detail/cgal_backend.cpp
  DEPS papercraft::core
  PRIVATE_DEPS CGAL::CGAL TBB::tbb)
