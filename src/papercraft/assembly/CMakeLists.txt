# The assembly order (issue 11): which part to glue after which, from the part adjacency.
# Depends on core only; its input is plain value types (assembly.hpp).
papercraft_add_library(assembly
  SOURCES assembly.cpp
  DEPS papercraft::core)
