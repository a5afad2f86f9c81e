# The generators that the build runs to make its data (anim/text's pinyin table and word lexicon,
# anim/face's built-in characters). Built here, or, where MIEN_GENERATORS_FROM names another build
# tree of the same sources, taken from it ready-built: .ci/robustness points its sanitizer build at
# the release build that `make test` has just made, so that CI neither compiles them again under
# ASan nor runs them at ASan's speed. They write the same files either way; what the sanitizer
# build checks is the code that reads them.
set(MIEN_GENERATORS_FROM "" CACHE PATH "A build tree of these sources whose generators this build runs instead of building its own")

# mien_generator(<name> SOURCES <file>... [LINK <target>...] [INCLUDE <dir>...]): the executable
# <name> built from SOURCES, or MIEN_GENERATORS_FROM's <name> at the same place in its tree.
function(mien_generator name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LINK;INCLUDE")
  if(MIEN_GENERATORS_FROM)
    file(RELATIVE_PATH dir "${PROJECT_BINARY_DIR}" "${CMAKE_CURRENT_BINARY_DIR}")
    set(location "${MIEN_GENERATORS_FROM}/${dir}/${name}")
    if(NOT EXISTS "${location}")
      message(FATAL_ERROR "MIEN_GENERATORS_FROM: ${location} not found (build it there first)")
    endif()
    add_executable(${name} IMPORTED GLOBAL)
    set_target_properties(${name} PROPERTIES IMPORTED_LOCATION "${location}")
  else()
    add_executable(${name} ${arg_SOURCES})
    target_link_libraries(${name} PRIVATE ${arg_LINK})
    target_include_directories(${name} PRIVATE ${arg_INCLUDE})
    mien_warnings(${name})
  endif()
endfunction()
