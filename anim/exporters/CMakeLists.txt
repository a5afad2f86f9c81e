# Exports for the tools animators use (docs/exports.md): ARKit blendshape weights (Live Link
# Face CSV, JSON), Rhubarb Lip Sync mouth cues, the animated character as a glTF binary, and the
# meshes: OBJ and point caches (PC2, MDD).
add_library(mien_anim_exporters arkit.cpp rhubarb.cpp gltf_animation.cpp obj_mesh.cpp point_cache.cpp)
target_link_libraries(mien_anim_exporters PUBLIC mien_anim_timeline mien_anim_lips PRIVATE nlohmann_json::nlohmann_json)
mien_warnings(mien_anim_exporters)
