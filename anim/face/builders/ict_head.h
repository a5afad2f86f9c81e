#pragma once
// The ICT-FaceKit head (anim/face/data/ict-facekit, MIT) as a Mien character: metres, +y up,
// facing +z; one material per part (skin, lips, mouth, gums, tongue, teeth, sclera, iris,
// pupil, cornea); the real-time helper shells left out; keypoints and regions bound from the
// kit's 68 landmarks; the jaw, eyeballs and lids marked and the jaw and eye pivots measured
// from the kit's scanned shapes (docs/character.md).
#include "anim/face/builders/landmark_rig.h"
#include "anim/face/builders/obj_file.h"
#include "anim/face/character.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mien::anim {

struct IctAsset {
  ObjMesh neutral;  // centimetres, as shipped
  Landmarks68 landmarks;
  struct Part {
    std::string name, use;  // use: a material name, or "skip"
    int first, last;        // OBJ vertex range, inclusive
  };
  std::vector<Part> parts;
  // The cornea's cap on each eyeball, seen from the eyeball's centre (parts.json "eyes").
  float cornea_half_angle_degrees = 30.0f;
  // Each scanned expression shape: (OBJ vertex, offset in centimetres) for the vertices it moves.
  std::map<std::string, std::vector<std::pair<int, Imath::V3f>>> shapes;
};
IctAsset read_ict_asset(const std::filesystem::path& dir);
std::filesystem::path default_ict_asset_dir();

// The outer lip contour seen from the front (x, y): the closed Catmull-Rom curve through
// landmarks 48-59, 8 points a span, so a border follows the lips' curve instead of twelve chords.
std::vector<Imath::V2f> outer_lip_contour(const std::vector<Imath::V3f>& positions, const Landmarks68& landmarks);

struct IctCharacter {
  Character character;
  std::vector<int> vertex_of_obj;  // OBJ vertex -> character vertex, -1 for a skipped shell
  Landmarks68 landmarks{};         // the kit's 68 landmarks as character vertices
  // A scanned shape at full activation as character vertex displacements (metres). Throws
  // std::out_of_range for an unknown shape.
  std::vector<Imath::V3f> shape(const IctAsset& asset, const std::string& name) const;
};
IctCharacter build_ict_character(const IctAsset& asset, const KeypointLayout& layout,
                                 std::vector<std::string>* skipped_keypoints = nullptr);

}  // namespace mien::anim
