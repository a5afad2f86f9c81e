add_executable(mien_anim_face_tests test_face.cpp)
target_link_libraries(mien_anim_face_tests PRIVATE mien_anim_face GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(mien_anim_face_tests PRIVATE
  MIEN_FACE_MESH_DIR="${MIEN_FACE_MESH_DIR}"
  MIEN_DEFAULT_CHARACTER_GLTF="${MIEN_DEFAULT_CHARACTER_GLTF}"
  MIEN_DEFAULT_CHARACTER_KEYPOINTS="${MIEN_DEFAULT_CHARACTER_KEYPOINTS}")
add_dependencies(mien_anim_face_tests mien_default_character)
mien_warnings(mien_anim_face_tests)
gtest_discover_tests(mien_anim_face_tests)
