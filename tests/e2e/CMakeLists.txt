add_executable(mien_e2e_test mien_cli_test.cpp)
target_link_libraries(mien_e2e_test PRIVATE mien_base mien_anim_base OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(mien_e2e_test PRIVATE MIEN_BINARY="$<TARGET_FILE:mien>"
                                                 MIEN_SPEAK_BINARY="$<TARGET_FILE:mien_speak>"
                                                 MIEN_E2E_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
mien_use_default_character(mien_e2e_test)
add_dependencies(mien_e2e_test mien mien_speak)
# Each case runs the executable on a whole shot (seconds to a minute each): started before the
# unit tests (COST, as tests/farm says), so that the short ones fill the end of the run.
gtest_discover_tests(mien_e2e_test DISCOVERY_TIMEOUT 30 PROPERTIES COST 100)
