cmake_minimum_required(VERSION 3.25)
project(mien VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")

include(MienDependencies)
include(MienWarnings)
include(MienGenerators)

# The robustness builds of .ci/run (docs/FARM.md): AddressSanitizer + UndefinedBehaviorSanitizer
# for everything, and with clang the libFuzzer targets of tests/fuzz (coverage for every library).
option(MIEN_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(MIEN_FUZZ "Build the libFuzzer targets (clang)" OFF)
if(MIEN_SANITIZE)
  # Every report is fatal, vptr included: nothing is suppressed (docs/FUZZING.md).
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MIEN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Where the method's data files (anim/*/data, looks/) are read from at run time.
set(MIEN_DATA_DIR "${CMAKE_SOURCE_DIR}" CACHE PATH "Root of Mien's data files")
# Where `make` installed the npm package the default character is converted from.
set(MIEN_FACE_MESH_DIR "${CMAKE_SOURCE_DIR}/.deps/npm/node_modules/@mediapipe/face_mesh"
    CACHE PATH "Installed @mediapipe/face_mesh package")

enable_testing()
add_subdirectory(base)
add_subdirectory(anim)
add_subdirectory(render)
add_subdirectory(mien)
add_subdirectory(tests)
