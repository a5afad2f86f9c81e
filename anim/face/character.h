#pragma once
// A character: one merged triangle mesh (skin, eyeballs, teeth, mouth cavity), the paper's
// keypoints bound to vertex indices, and the two DFFD regions (paper sec. 3.2).
// File formats: docs/character.md.
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Imath/ImathVec.h>

#include "anim/face/keypoints.h"

namespace mien::anim {

// A neutral face's keypoints by name, as the rig file and the measures read them once; the
// per-frame stages use KeypointIndex and KeypointOffsets (keypoints.h).
using KeypointPositions = std::map<std::string, Imath::V3f>;

// The plane DFFD's Sibson coordinates live in (anim/face/embedding.h).
enum class DffdPlane { frontal, cylinder };

// Named vertex sets a rig may mark, each optional: the jaw (lower teeth, gums, tongue), each
// eyeball, each eye's upper and lower lid skin, and the tongue (docs/character.md).
inline constexpr std::array<std::string_view, 8> kVertexSetNames = {
    "jaw", "eyeball_l", "eyeball_r", "lid_upper_l", "lid_upper_r", "lid_lower_l", "lid_lower_r", "tongue"};
// Named pivots a rig may give, each optional: the jaw hinge (its x is the midline; the hinge
// axis is x) and each eyeball's centre of rotation.
inline constexpr std::array<std::string_view, 3> kPivotNames = {"jaw", "eye_l", "eye_r"};

// A glTF texture reference (docs/character.md, "Texture coordinates and maps"): the image file
// and the texture's KHR_texture_transform, uv' = offset + R(rotation) (scale * uv).
struct TextureRef {
  std::filesystem::path file;  // absolute once loaded; empty: no texture
  Imath::V2f offset{0.0f}, scale{1.0f};
  float rotation = 0.0f;  // radians, counter-clockwise in the image as the extension defines it
  bool operator==(const TextureRef&) const = default;
};
// A material's glTF metallic-roughness textures (pbrMetallicRoughness): base colour (its file's
// colour space, sRGB for PNG and JPEG), roughness in the metallic-roughness map's green and
// metallic in its blue; and its surface detail: a tangent-space normal map (normalTexture, data,
// with its scale), an occlusion map (occlusionTexture's red, data, with its strength) and an
// emission map (emissiveTexture, a colour like the base colour's).
struct MaterialTextures {
  TextureRef base_color, metallic_roughness;
  TextureRef normal, occlusion, emissive;
  float normal_scale = 1.0f;        // normalTexture.scale
  float occlusion_strength = 1.0f;  // occlusionTexture.strength, [0, 1]
  // glTF alphaMode MASK: where the base colour's alpha (its texture's fourth channel) is below
  // this the surface is a hole (the ICT head's lash cards). 0: alphaMode OPAQUE. BLEND is read
  // as MASK at alphaCutoff (a path tracer's cutout; no blending).
  float alpha_cutoff = 0.0f;
  bool operator==(const MaterialTextures&) const = default;
};

// A material's glTF pbrMetallicRoughness factors, glTF's defaults where the file gives none:
// the look of a material looks/materials.json does not name (mien/character_mesh.h). They
// multiply the material's textures (MaterialTextures).
struct MaterialFactors {
  Imath::V3f base_color{1.0f};  // baseColorFactor's RGB: linear, in sRGB's primaries (glTF)
  float metallic = 1.0f;        // metallicFactor
  float roughness = 1.0f;       // roughnessFactor
  Imath::V3f emissive{0.0f};    // emissiveFactor: linear, in sRGB's primaries; glTF's default emits nothing
  bool operator==(const MaterialFactors&) const = default;
};

struct Character {
  std::vector<Imath::V3f> positions;             // metres, y up, face looking towards +z
  std::vector<std::array<int, 3>> triangles;     // counter-clockwise seen from outside
  std::vector<int> triangle_material;            // per triangle, index into materials
  std::vector<std::string> materials;            // "skin", "sclera", "iris", "pupil", "teeth", "mouth"
  // The modelled polygons, where the source has more than triangles (the ICT kit's quads):
  // polygon p of n sides is the fan of n - 2 consecutive triangles. Empty: every triangle is a
  // face. The renderer subdivides quads with Catmull-Clark (docs/render.md).
  std::vector<int> polygon_sizes;
  // Texture coordinates, face-varying (a vertex on a UV seam has one per side): corner k of
  // triangle t has uvs[triangle_uvs[t][k]]. glTF's convention: s to the right, t down from the
  // image's top-left corner. Both empty: no texture coordinates.
  std::vector<Imath::V2f> uvs;
  std::vector<std::array<int, 3>> triangle_uvs;
  // Per material (parallel to materials, or empty): its glTF textures.
  std::vector<MaterialTextures> material_textures;
  // Per material (parallel to materials, or empty): its glTF factors.
  std::vector<MaterialFactors> material_factors;
  std::map<std::string, int> keypoints;          // keypoint name -> vertex index
  struct Region {
    std::string name;                   // "eyes_brows" or "mouth"
    std::vector<std::string> keypoints; // keypoints that move
    std::vector<int> auxiliary;         // fixed control vertices; their (x,y) hull bounds the region
  };
  std::vector<Region> regions;
  std::vector<bool> deformable;  // per vertex: true for skin, false for eyeballs/teeth/cavity
  std::string source;            // where the mesh came from (free text)
  DffdPlane dffd_plane = DffdPlane::frontal;
  std::map<std::string, std::vector<int>> vertex_sets;  // names from kVertexSetNames
  std::map<std::string, Imath::V3f> pivots;             // names from kPivotNames
  // Keypoints that move as the mean of others under the lip and eye equations (lip-contour
  // points beside the paper's), in the order they are resolved.
  std::vector<std::pair<std::string, std::vector<std::string>>> follows;

  const Region* region(std::string_view name) const;
  int keypoint(std::string_view name) const;  // throws std::out_of_range when absent
  int keypoint(Keypoint k) const { return keypoint(anim::name(k)); }
};

// The keypoint names every character must bind ("l"/"r" = the character's own left/right;
// the character's left is +x).
const std::vector<std::string>& required_keypoint_names();
// The regions every character must define, in this order.
inline constexpr std::array<std::string_view, 2> kRequiredRegions = {"eyes_brows", "mouth"};

// Loads a glTF 2.0 file (.gltf with embedded or external buffers, or .glb) and its keypoint
// JSON file. Every triangle primitive of every mesh is merged in node order into one vertex
// array (primitives sharing a POSITION accessor within a node share vertices); node transforms
// are applied. Any problem throws InputError naming the file (and the line where known).
Character load_character(const std::filesystem::path& gltf, const std::filesystem::path& keypoints);

// The two halves of load_character and save_character: the mesh (gltf_file.cpp: positions,
// triangles, materials, deformable flags; c.source set by the caller) and the rig file
// (rig_file.cpp; load_rig validates the whole character). save_rig names `gltf` in its "mesh"
// field, relative to the rig file.
void load_character_mesh(const std::filesystem::path& gltf, Character& c);
void load_rig(const std::filesystem::path& rig, Character& c);
void save_character_mesh(const Character& c, const std::filesystem::path& gltf);
void save_rig(const Character& c, const std::filesystem::path& rig, const std::filesystem::path& gltf);

// Writes `gltf` (.gltf, buffer embedded as a data URI) and `keypoints`. The keypoint file's
// "mesh" field names the glTF relative to the keypoint file. load_character of the result
// gives back the same character. Throws std::invalid_argument when `c` is inconsistent.
void save_character(const Character& c, const std::filesystem::path& gltf,
                    const std::filesystem::path& keypoints);

// The vertices keypoints and DFFD regions bind to: the deformable ones on an opaque surface. A
// vertex only cutout triangles use (alpha_cutoff > 0: the ICT head's lash cards) stands in front
// of the skin the landmarks mark, so `mien rig` and the ICT build leave it out alike.
std::vector<bool> bindable_vertices(const Character& c);

// Checks the invariants load_character guarantees (indices in range, all required keypoints,
// no duplicates, regions' hulls contain their keypoints). Throws InputError(file, 0, ...).
void validate_character(const Character& c, const std::string& file);

// Neutral measurements the expression equations scale by (metres).
struct NeutralMeasures {
  float H = 0;                 // |y(lip_upper_top) - y(chin)|
  float eye_opening_l = 0;     // |y(eyelid_upper_l) - y(eyelid_lower_l)|
  float eye_opening_r = 0;     // |y(eyelid_upper_r) - y(eyelid_lower_r)|
  float brow_width_l = 0;      // (x,y) distance brow_l_inner to brow_l_outer
  float brow_width_r = 0;      // (x,y) distance brow_r_inner to brow_r_outer
  float mouth_width = 0;       // (x,y) distance mouth_corner_l to mouth_corner_r
  float lip_gap = 0;           // |y(lip_upper_low) - y(lip_lower_top)|, the neutral opening
};
NeutralMeasures neutral_measures(const Character& c);
// The same from keypoint positions alone (name -> position); throws std::out_of_range when a
// required keypoint is missing.
NeutralMeasures neutral_measures(const KeypointPositions& keypoint_positions);
KeypointPositions keypoint_positions(const Character& c);

// Area-weighted vertex normals of c's triangles (+z for a vertex no triangle uses).
std::vector<Imath::V3f> vertex_normals(const Character& c);

// Whether p lies inside the closed polygon (even-odd rule).
bool inside_polygon(const std::vector<Imath::V2f>& polygon, const Imath::V2f& p);

// Convex hull (counter-clockwise) of points in the frontal (x,y) plane.
std::vector<Imath::V2f> convex_hull_xy(std::vector<Imath::V2f> points);
// Signed distance from p to the hull's boundary: positive inside, negative outside.
float hull_inside_distance(const std::vector<Imath::V2f>& hull, const Imath::V2f& p);
// A region's auxiliary vertices' hull in the character's DFFD plane.
std::vector<Imath::V2f> region_hull(const Character& c, const Character::Region& r);

}  // namespace mien::anim
