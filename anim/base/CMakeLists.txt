add_library(mien_anim_base INTERFACE)
target_include_directories(mien_anim_base INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_anim_base INTERFACE mien_common nlohmann_json::nlohmann_json)
target_compile_definitions(mien_anim_base INTERFACE MIEN_DATA_DIR="${MIEN_DATA_DIR}")
