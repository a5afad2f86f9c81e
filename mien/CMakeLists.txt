# The mien executable composes anim/ and render/ through the per-frame mesh seam (character_mesh.h).
add_library(mien_cli_support frame_range.cpp character_mesh.cpp)
target_include_directories(mien_cli_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mien_cli_support PUBLIC mien_anim_face mien_render_subdiv mien_render_scene)
mien_warnings(mien_cli_support)

add_executable(mien main.cpp shot.cpp render_command.cpp animate_command.cpp rig_command.cpp analyze_command.cpp
  compare_command.cpp measure_command.cpp shot_plan.cpp plan_command.cpp preview_command.cpp progress.cpp contact_sheet.cpp
  version.cpp farm_command.cpp export_command.cpp)
target_link_libraries(mien PRIVATE mien_cli_support mien_anim_face_builders mien_anim_timeline mien_anim_exporters mien_anim_emotion mien_anim_text
  mien_anim_speech mien_render_film mien_render_image_compare mien_render_color mien_render_scene CLI11::CLI11 TBB::tbb nlohmann_json::nlohmann_json
  OpenImageIO::OpenImageIO embree mien::opensubdiv mien::ocio mien::espeak)
target_compile_definitions(mien PRIVATE MIEN_VERSION="${PROJECT_VERSION}")
mien_use_default_character(mien)
mien_warnings(mien)
