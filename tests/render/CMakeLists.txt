# Render tests: one GTest executable, discovered per test case.
add_executable(mien_render_tests
  subdiv_test.cpp
  scene_test.cpp
  integrator_test.cpp
  film_test.cpp
  color_test.cpp
  regression_test.cpp
  physics_test.cpp
  subsurface_test.cpp
  dielectric_test.cpp
  texture_test.cpp
  camera_test.cpp
  sampler_test.cpp
  environment_test.cpp
  pixel_filter_test.cpp
  motion_blur_test.cpp
  denoiser_test.cpp
  backdrop_test.cpp)
target_link_libraries(mien_render_tests PRIVATE mien_render_film OpenImageIO::OpenImageIO TBB::tbb
                      GTest::gtest GTest::gtest_main)
target_compile_definitions(mien_render_tests PRIVATE
  MIEN_RENDER_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
mien_warnings(mien_render_tests)
gtest_discover_tests(mien_render_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS render)
