#pragma once
// The seam between anim/ and render/: a character's fixed topology as the renderer takes it.
// Per frame only the control positions change (a span over FaceAnimator::pose's result).
#include "anim/face/character.h"
#include "render/subdiv/mesh.h"

namespace mien::cli {

render::MeshTopology render_topology(const anim::Character& character);

}  // namespace mien::cli
