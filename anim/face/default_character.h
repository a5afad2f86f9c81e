#pragma once
// Builds Mien's default character from MediaPipe's canonical face mesh: mouth cut open along
// the inner-lip contour, eye openings cut, eyeballs, teeth and a mouth cavity added, keypoints
// bound and the two DFFD regions chosen. Skin vertices keep the MediaPipe landmark indices
// 0..467; the added parts follow (see docs/character.md).
#include <array>
#include <string>
#include <vector>

#include "anim/face/character.h"
#include "anim/face/face_mesh_asset.h"

namespace mien::anim {

namespace landmarks {
// MediaPipe face-mesh landmark indices (subject's right = -x). Contours run corner to corner.
inline constexpr std::array<int, 11> kInnerLipUpper = {78, 191, 80, 81, 82, 13, 312, 311, 310, 415, 308};
inline constexpr std::array<int, 11> kInnerLipLower = {78, 95, 88, 178, 87, 14, 317, 402, 318, 324, 308};
// Closed loops: outer corner, lower lid to inner corner, upper lid back.
inline constexpr std::array<int, 16> kEyeRight = {33, 7, 163, 144, 145, 153, 154, 155, 133, 173, 157, 158, 159, 160, 161, 246};
inline constexpr std::array<int, 16> kEyeLeft = {263, 249, 390, 373, 374, 380, 381, 382, 362, 398, 384, 385, 386, 387, 388, 466};
}  // namespace landmarks

// Where each keypoint sits on the MediaPipe mesh (name -> landmark index).
const std::vector<std::pair<std::string, int>>& default_keypoint_landmarks();

struct DefaultCharacterReport {
  int removed_mouth_triangles = 0;
  int removed_eye_triangles = 0;
  float eyeball_radius = 0;          // metres
  float teeth_to_lip = 0;            // metres, upper incisor front behind the inner upper lip
  int parts_in_front_of_skin = 0;    // non-skin vertices with skin behind them (should be 0)
  float region_margin_eyes_brows = 0;  // smallest keypoint distance to the hull boundary
  float region_margin_mouth = 0;
};

// Throws std::runtime_error when the asset is not the expected 468-vertex mesh.
Character build_default_character(const FaceMeshAsset& asset, const std::string& source,
                                  DefaultCharacterReport* report = nullptr);

// Number of non-deformable vertices that lie in front of a skin triangle (poke-through).
int count_parts_in_front_of_skin(const Character& c);

}  // namespace mien::anim
