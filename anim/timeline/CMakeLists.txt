add_library(mien_anim_timeline timeline.cpp performance.cpp motion.cpp cues.cpp lid_seal.cpp)
target_link_libraries(mien_anim_timeline
  PUBLIC mien_anim_script mien_anim_speech mien_anim_lips mien_anim_dffd mien_anim_expression mien_anim_text
         mien_anim_emotion
  PRIVATE nlohmann_json::nlohmann_json)
mien_warnings(mien_anim_timeline)
