# Tests of mien/'s seam between anim/ and render/ (mien/character_mesh.h): a user head's glTF
# materials as the renderer sees them.
add_executable(mien_cli_support_tests character_looks_test.cpp)
target_link_libraries(mien_cli_support_tests PRIVATE mien_cli_support mien_render_film OpenImageIO::OpenImageIO
                      nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(mien_cli_support_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
mien_warnings(mien_cli_support_tests)
gtest_discover_tests(mien_cli_support_tests DISCOVERY_TIMEOUT 60)
