#pragma once
// The built-in characters every character test runs on: the ICT-FaceKit head and the MediaPipe
// mask, loaded once. Targets that include this call mien_use_default_character.
#include "anim/face/character.h"

#include <gtest/gtest.h>

namespace mien::test {

inline const anim::Character& built_in(bool ict) {
  static const anim::Character head = anim::load_character(MIEN_ICT_CHARACTER_GLTF, MIEN_ICT_CHARACTER_KEYPOINTS);
  static const anim::Character mask = anim::load_character(MIEN_MEDIAPIPE_CHARACTER_GLTF, MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS);
  return ict ? head : mask;
}

// Names the parameter of a TEST_P over both: .../ict, .../mediapipe.
inline std::string character_name(const ::testing::TestParamInfo<bool>& info) { return info.param ? "ict" : "mediapipe"; }

}  // namespace mien::test
