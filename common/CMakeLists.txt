# mien_common: the few helpers anim/ and render/ share without depending on each other.
add_library(mien_common INTERFACE)
target_include_directories(mien_common INTERFACE ${PROJECT_SOURCE_DIR})
