#pragma once
// The character's mesh as a tinygltf model, for writers that add to it (save_character_mesh,
// the animated .glb of anim/exporters): one POSITION accessor (accessor 0) shared by every
// primitive, so the merged vertex order survives; one primitive per run of triangles with the
// same material and deformable flag; node 0 holds mesh 0; buffer 0 holds the data.
#include "anim/face/character.h"

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <cstddef>

namespace mien::anim {

// with_texture_coordinates: TEXCOORD_0 and, where a UV seam splits a vertex, copies of it after
// the character's vertices named by the _MIEN_VERTEX attribute (accessor 0 then holds more
// vertices than the character; the animated .glb's per-vertex data keeps to the character's).
tinygltf::Model character_gltf_model(const Character& c, bool with_texture_coordinates = false);
// The character vertex each glTF vertex of character_gltf_model(c, true) is: the character's own
// first (itself), then the UV seams' copies.
std::vector<int> gltf_vertex_sources(const Character& c);

// Appends n bytes to buffer 0, 4-byte aligned, as a new buffer view; returns its index.
int append_buffer_view(tinygltf::Model& m, const void* data, std::size_t n, int target = 0);

}  // namespace mien::anim
