papercraft_add_library(unfold
  SOURCES unfold.cpp triangulate.cpp mirror.cpp
  DEPS papercraft::core papercraft::surface papercraft::segment papercraft::seams
  PRIVATE_DEPS CGAL::CGAL TBB::tbb)
