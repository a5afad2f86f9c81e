#pragma once
// Wavefront OBJ of the character's control mesh at some positions (docs/exports.md): `v` lines
// (metres, y up), where asked the texture coordinates as `vt` (OBJ's v up: 1 - glTF's t), then
// per material run a `usemtl` and the triangles as `f v/vt` (or `f v`). Numbers are the shortest
// text that reads back as the same float (std::to_chars), so an OBJ is its pose exactly and the
// same whatever wrote it. The texture coordinates and faces, the same every frame, are
// formatted once.
#include "anim/face/character.h"

#include <Imath/ImathVec.h>

#include <filesystem>
#include <string>
#include <vector>

namespace mien::anim {

class ObjMeshWriter {
 public:
  enum class Uvs { with, without };
  // Without: a frame of a sequence, whose texture coordinates are the rest mesh's; they would
  // double its size (docs/exports.md).
  ObjMeshWriter(const Character& character, Uvs uvs);
  // Writes `file` (under a temporary name, renamed once complete); positions are the
  // character's vertices in order (std::invalid_argument if their number differs).
  void write(const std::vector<Imath::V3f>& positions, const std::filesystem::path& file) const;

 private:
  std::size_t vertex_count_;
  std::string topology_;  // the vt, usemtl and f lines
};

}  // namespace mien::anim
