# Shared compile settings, as INTERFACE targets so they are opted into per target.

add_library(papercraft_warnings INTERFACE)
target_compile_options(papercraft_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wno-unused-parameter>
  $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)  # clang has no -Wshadow=local
if(PAPERCRAFT_WERROR)
  target_compile_options(papercraft_warnings INTERFACE -Werror)
endif()

add_library(papercraft_sanitizers INTERFACE)
if(PAPERCRAFT_SANITIZE)
  target_compile_options(papercraft_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(papercraft_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

# papercraft_add_library(NAME SOURCES ... DEPS ...): one library target per stage folder,
# named papercraft_NAME with the alias papercraft::NAME. Headers are included as
# "papercraft/NAME/file.hpp" from src/.
function(papercraft_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(papercraft_${name} STATIC ${ARG_SOURCES})
  add_library(papercraft::${name} ALIAS papercraft_${name})
  target_include_directories(papercraft_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(papercraft_${name} PUBLIC ${ARG_DEPS} papercraft_sanitizers
                        PRIVATE ${ARG_PRIVATE_DEPS} papercraft_warnings)
endfunction()
