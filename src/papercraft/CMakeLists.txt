# One folder and one library target per pipeline stage; the dependency graph is declared here
# so that an include across a missing edge fails to link.
add_subdirectory(core)
add_subdirectory(surface)
