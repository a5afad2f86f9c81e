# anim/face: the character (mesh + keypoints + DFFD regions), its file I/O, and the converter
# that makes the default character from MediaPipe's canonical face mesh at build time.
add_library(mien_anim_face
  character.cpp
  embedding.cpp
  default_character.cpp
  face_mesh_asset.cpp
  tinygltf_impl.cpp)
target_include_directories(mien_anim_face PUBLIC ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(mien_anim_face PUBLIC mien_anim_base Imath::Imath PRIVATE nlohmann_json::nlohmann_json)
mien_warnings(mien_anim_face)
# tinygltf's own code trips -Wextra; keep the warnings for our files only.
set_source_files_properties(tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")

add_executable(mien_facebuild tools/facebuild.cpp)
target_link_libraries(mien_facebuild PRIVATE mien_anim_face)
mien_warnings(mien_facebuild)

set(_mien_char_dir "${CMAKE_BINARY_DIR}/characters/default")
set(_mien_face_inputs
  "${MIEN_FACE_MESH_DIR}/face_mesh_solution_packed_assets_loader.js"
  "${MIEN_FACE_MESH_DIR}/face_mesh_solution_packed_assets.data")
add_custom_command(
  OUTPUT "${_mien_char_dir}/face.gltf" "${_mien_char_dir}/face.keypoints.json"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_mien_char_dir}"
  COMMAND mien_facebuild "${MIEN_FACE_MESH_DIR}" "${_mien_char_dir}/face.gltf" "${_mien_char_dir}/face.keypoints.json"
  DEPENDS mien_facebuild ${_mien_face_inputs}
  COMMENT "Converting @mediapipe/face_mesh into the default character"
  VERBATIM)
add_custom_target(mien_default_character ALL
  DEPENDS "${_mien_char_dir}/face.gltf" "${_mien_char_dir}/face.keypoints.json")

set(MIEN_DEFAULT_CHARACTER_GLTF "${_mien_char_dir}/face.gltf" CACHE INTERNAL "Default character mesh")
set(MIEN_DEFAULT_CHARACTER_KEYPOINTS "${_mien_char_dir}/face.keypoints.json" CACHE INTERNAL "Default character keypoints")

# For a target that reads the default character: its paths as compile definitions
# (MIEN_DEFAULT_CHARACTER_GLTF, MIEN_DEFAULT_CHARACTER_KEYPOINTS), built before the target.
function(mien_use_default_character target)
  target_compile_definitions(${target} PRIVATE
    MIEN_DEFAULT_CHARACTER_GLTF="${MIEN_DEFAULT_CHARACTER_GLTF}"
    MIEN_DEFAULT_CHARACTER_KEYPOINTS="${MIEN_DEFAULT_CHARACTER_KEYPOINTS}")
  add_dependencies(${target} mien_default_character)
endfunction()
