# One folder and one library target per pipeline stage, in pipeline order; the dependency graph
# is declared in each folder so that an include across a missing edge fails to link.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(surface)
add_subdirectory(preprocess)
add_subdirectory(segment)
add_subdirectory(seams)
add_subdirectory(unfold)
add_subdirectory(layout)
add_subdirectory(assembly)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(pipeline)
