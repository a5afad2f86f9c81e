#pragma once
// The seam between anim/ and render/: a character's fixed topology as the renderer takes it.
// Per frame only the control positions change (a span over FaceAnimator::pose's result).
#include "anim/face/character.h"
#include "render/scene/material.h"
#include "render/subdiv/mesh.h"

namespace mien::cli {

render::MeshTopology render_topology(const anim::Character& character);
// The look with the character's own glTF textures as maps of its materials (docs/render.md,
// "Maps"): a material's base colour and metallic-roughness textures replace the look's colour
// and roughness where it has texture coordinates. A material the look does not name is the
// glTF's own metallic-roughness (docs/character.md, "A head's own materials"): its factors,
// times its textures.
render::MaterialLibrary character_looks(const anim::Character& character, render::MaterialLibrary looks);

// Where the camera focuses by default (docs/render.md, "Camera"): each eye's opening in the
// rest pose, the mean of its lid and corner keypoints (every character has them; the
// eyeball's pivot lies a centimetre behind the cornea).
std::vector<Imath::V3f> eye_points(const anim::Character& character);

}  // namespace mien::cli
