# Lips: Table 2 lip shapes per phoneme (data/lip_shapes.json) and the eq. 16 keyframe track.
# docs/lips.md.
add_library(mien_anim_lips lip_track.cpp)
target_link_libraries(mien_anim_lips PUBLIC mien_anim_base mien_anim_speech PRIVATE nlohmann_json::nlohmann_json)
mien_warnings(mien_anim_lips)
