# anim/face: the character (mesh + keypoints + DFFD regions + rig) and its file I/O. The
# builders that make the built-in characters at build time are a library of their own
# (mien_anim_face_builders), outside the runtime.
add_library(mien_anim_face
  character.cpp
  keypoints.cpp
  gltf_file.cpp
  rig_file.cpp
  geometry.cpp
  embedding.cpp
  tinygltf_impl.cpp)
target_include_directories(mien_anim_face PUBLIC ${TINYGLTF_INCLUDE_DIR})
target_link_libraries(mien_anim_face PUBLIC mien_anim_base Imath::Imath PRIVATE nlohmann_json::nlohmann_json)
mien_warnings(mien_anim_face)
# tinygltf's own code trips -Wextra; keep the warnings for our files only.
set_source_files_properties(tinygltf_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")

add_library(mien_anim_face_builders
  default_character.cpp
  face_mesh_asset.cpp
  builders/obj_file.cpp
  builders/landmark_rig.cpp
  builders/ict_head.cpp
  builders/skin_maps.cpp
  builders/lash_map.cpp)
target_link_libraries(mien_anim_face_builders PUBLIC mien_anim_face PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
mien_warnings(mien_anim_face_builders)

mien_generator(mien_facebuild SOURCES tools/facebuild.cpp LINK mien_anim_face_builders)
mien_generator(mien_ictbuild SOURCES tools/ictbuild.cpp LINK mien_anim_face_builders mien_base OpenImageIO::OpenImageIO)

# The MediaPipe mask (--character mediapipe).
set(_mien_mp_dir "${CMAKE_BINARY_DIR}/characters/mediapipe")
set(_mien_face_inputs
  "${MIEN_FACE_MESH_DIR}/face_mesh_solution_packed_assets_loader.js"
  "${MIEN_FACE_MESH_DIR}/face_mesh_solution_packed_assets.data")
add_custom_command(
  OUTPUT "${_mien_mp_dir}/face.gltf" "${_mien_mp_dir}/face.keypoints.json"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_mien_mp_dir}"
  COMMAND mien_facebuild "${MIEN_FACE_MESH_DIR}" "${_mien_mp_dir}/face.gltf" "${_mien_mp_dir}/face.keypoints.json"
  DEPENDS mien_facebuild ${_mien_face_inputs}
  COMMENT "Converting @mediapipe/face_mesh into the mediapipe character"
  VERBATIM)
# The ICT-FaceKit head (--character ict, the default).
set(_mien_ict_dir "${CMAKE_BINARY_DIR}/characters/ict")
set(_mien_ict_asset "${CMAKE_CURRENT_SOURCE_DIR}/data/ict-facekit")
set(_mien_layout "${CMAKE_CURRENT_SOURCE_DIR}/data/keypoint_layout.json")
add_custom_command(
  OUTPUT "${_mien_ict_dir}/head.gltf" "${_mien_ict_dir}/head.keypoints.json"
         "${_mien_ict_dir}/skin_albedo.exr" "${_mien_ict_dir}/skin_roughness.exr" "${_mien_ict_dir}/lashes.exr"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${_mien_ict_dir}"
  COMMAND mien_ictbuild "${_mien_ict_asset}" "${_mien_layout}" "${_mien_ict_dir}/head.gltf" "${_mien_ict_dir}/head.keypoints.json"
  DEPENDS mien_ictbuild "${_mien_layout}" "${_mien_ict_asset}/generic_neutral_mesh.obj.gz"
          "${_mien_ict_asset}/expressions.tsv.gz" "${_mien_ict_asset}/landmarks.json" "${_mien_ict_asset}/parts.json"
          "${PROJECT_SOURCE_DIR}/looks/skin_maps.json" "${PROJECT_SOURCE_DIR}/looks/materials.json"
  COMMENT "Converting ICT-FaceKit into the ict character"
  VERBATIM)
add_custom_target(mien_default_character ALL
  DEPENDS "${_mien_mp_dir}/face.gltf" "${_mien_mp_dir}/face.keypoints.json"
          "${_mien_ict_dir}/head.gltf" "${_mien_ict_dir}/head.keypoints.json")

set(MIEN_ICT_CHARACTER_GLTF "${_mien_ict_dir}/head.gltf" CACHE INTERNAL "ict character mesh")
set(MIEN_ICT_CHARACTER_KEYPOINTS "${_mien_ict_dir}/head.keypoints.json" CACHE INTERNAL "ict character rig")
set(MIEN_MEDIAPIPE_CHARACTER_GLTF "${_mien_mp_dir}/face.gltf" CACHE INTERNAL "mediapipe character mesh")
set(MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS "${_mien_mp_dir}/face.keypoints.json" CACHE INTERNAL "mediapipe character rig")

# For a target that reads the built-in characters: their paths as compile definitions
# (MIEN_ICT_CHARACTER_GLTF/_KEYPOINTS, MIEN_MEDIAPIPE_CHARACTER_GLTF/_KEYPOINTS, and
# MIEN_DEFAULT_CHARACTER_GLTF/_KEYPOINTS for the default, ict), built before the target.
function(mien_use_default_character target)
  target_compile_definitions(${target} PRIVATE
    MIEN_ICT_CHARACTER_GLTF="${MIEN_ICT_CHARACTER_GLTF}"
    MIEN_ICT_CHARACTER_KEYPOINTS="${MIEN_ICT_CHARACTER_KEYPOINTS}"
    MIEN_MEDIAPIPE_CHARACTER_GLTF="${MIEN_MEDIAPIPE_CHARACTER_GLTF}"
    MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS="${MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS}"
    MIEN_DEFAULT_CHARACTER_GLTF="${MIEN_ICT_CHARACTER_GLTF}"
    MIEN_DEFAULT_CHARACTER_KEYPOINTS="${MIEN_ICT_CHARACTER_KEYPOINTS}")
  add_dependencies(${target} mien_default_character)
endfunction()
