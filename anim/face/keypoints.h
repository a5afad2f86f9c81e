#pragma once
// The paper's keypoints (sec. 3.3) as a typed vocabulary, in the manner of Rhubarb Lip Sync's
// core/phone.h: the equations name them by enum, never by strings built at run time. A rig may
// add keypoints of its own by name (the keypoint layout's lid rows, cheeks, ...); these 37 it
// must have. "l"/"r" are the character's own left (+x) and right.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace mien::anim {

enum class Keypoint : std::uint8_t {
  lip_upper_top, lip_upper_low, lip_upper_top_l, lip_upper_top_r, lip_upper_low_l, lip_upper_low_r,
  lip_lower_top, lip_lower_bottom, lip_lower_top_l, lip_lower_top_r, lip_lower_bottom_l, lip_lower_bottom_r,
  mouth_corner_l, mouth_corner_r, chin,
  eyelid_upper_l, eyelid_upper_r, eyelid_upper_l_in, eyelid_upper_l_out, eyelid_upper_r_in, eyelid_upper_r_out,
  eyelid_lower_l, eyelid_lower_r, eyelid_lower_l_in, eyelid_lower_l_out, eyelid_lower_r_in, eyelid_lower_r_out,
  eye_corner_l_in, eye_corner_l_out, eye_corner_r_in, eye_corner_r_out,
  brow_l_inner, brow_l_mid, brow_l_outer, brow_r_inner, brow_r_mid, brow_r_outer,
};
inline constexpr std::size_t kKeypointCount = 37;

inline constexpr std::array<std::string_view, kKeypointCount> kKeypointNames = {
    "lip_upper_top", "lip_upper_low", "lip_upper_top_l", "lip_upper_top_r", "lip_upper_low_l", "lip_upper_low_r",
    "lip_lower_top", "lip_lower_bottom", "lip_lower_top_l", "lip_lower_top_r", "lip_lower_bottom_l",
    "lip_lower_bottom_r", "mouth_corner_l", "mouth_corner_r", "chin",
    "eyelid_upper_l", "eyelid_upper_r", "eyelid_upper_l_in", "eyelid_upper_l_out", "eyelid_upper_r_in",
    "eyelid_upper_r_out", "eyelid_lower_l", "eyelid_lower_r", "eyelid_lower_l_in", "eyelid_lower_l_out",
    "eyelid_lower_r_in", "eyelid_lower_r_out", "eye_corner_l_in", "eye_corner_l_out", "eye_corner_r_in",
    "eye_corner_r_out", "brow_l_inner", "brow_l_mid", "brow_l_outer", "brow_r_inner", "brow_r_mid", "brow_r_outer"};

// The keypoint's name as the rig file spells it; the strings are made once, so a lookup by name
// allocates nothing.
inline const std::string& name(Keypoint k) {
  static const auto names = [] {
    std::array<std::string, kKeypointCount> n;
    for (std::size_t i = 0; i < kKeypointCount; ++i) n[i] = std::string(kKeypointNames[i]);
    return n;
  }();
  return names[static_cast<std::size_t>(k)];
}

// One side of the face: the equations run once per side over these.
struct FaceSide {
  bool left;
  Keypoint lip_upper_top, lip_upper_low, lip_lower_top, lip_lower_bottom, mouth_corner;
  Keypoint eyelid_upper, eyelid_lower;
  std::array<Keypoint, 2> eyelid_upper_ends, eyelid_lower_ends;  // inner, outer
  Keypoint eye_corner_in, eye_corner_out;
  Keypoint brow_inner, brow_mid, brow_outer;
};
inline constexpr std::array<FaceSide, 2> kFaceSides = {{
    {true, Keypoint::lip_upper_top_l, Keypoint::lip_upper_low_l, Keypoint::lip_lower_top_l, Keypoint::lip_lower_bottom_l,
     Keypoint::mouth_corner_l, Keypoint::eyelid_upper_l, Keypoint::eyelid_lower_l,
     {Keypoint::eyelid_upper_l_in, Keypoint::eyelid_upper_l_out}, {Keypoint::eyelid_lower_l_in, Keypoint::eyelid_lower_l_out},
     Keypoint::eye_corner_l_in, Keypoint::eye_corner_l_out, Keypoint::brow_l_inner, Keypoint::brow_l_mid, Keypoint::brow_l_outer},
    {false, Keypoint::lip_upper_top_r, Keypoint::lip_upper_low_r, Keypoint::lip_lower_top_r, Keypoint::lip_lower_bottom_r,
     Keypoint::mouth_corner_r, Keypoint::eyelid_upper_r, Keypoint::eyelid_lower_r,
     {Keypoint::eyelid_upper_r_in, Keypoint::eyelid_upper_r_out}, {Keypoint::eyelid_lower_r_in, Keypoint::eyelid_lower_r_out},
     Keypoint::eye_corner_r_in, Keypoint::eye_corner_r_out, Keypoint::brow_r_inner, Keypoint::brow_r_mid, Keypoint::brow_r_outer},
}};

}  // namespace mien::anim
