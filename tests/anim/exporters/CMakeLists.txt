add_executable(mien_anim_exporters_test exporters_test.cpp mesh_exports_test.cpp)
target_link_libraries(mien_anim_exporters_test PRIVATE mien_anim_exporters mien_anim_emotion GTest::gtest_main)
mien_use_default_character(mien_anim_exporters_test)
gtest_discover_tests(mien_anim_exporters_test)

# Blender's glTF importer on the animated .glb (skipped without blender).
add_test(NAME blender_glb_import
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/blender_glb_test.sh" "$<TARGET_FILE:mien>"
                 "${CMAKE_CURRENT_SOURCE_DIR}/data/blender.script" "${CMAKE_CURRENT_BINARY_DIR}/blender_glb")
set_tests_properties(blender_glb_import PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# Blender's Mesh Cache modifier on the PC2 and MDD point caches (skipped without blender).
add_test(NAME blender_mesh_cache
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/blender_mesh_cache_test.sh" "$<TARGET_FILE:mien>"
                 "${CMAKE_CURRENT_SOURCE_DIR}/data/blender.script" "${CMAKE_CURRENT_BINARY_DIR}/blender_mesh_cache")
set_tests_properties(blender_mesh_cache PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
