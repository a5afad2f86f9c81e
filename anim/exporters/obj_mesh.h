#pragma once
// Wavefront OBJ of the character's control mesh at some positions (docs/exports.md), through
// the project's OBJ writer (base/obj_writer.h): `v` lines (metres, y up), where asked the
// texture coordinates, and per material a `usemtl` run of its triangles.
#include "anim/face/character.h"
#include "base/obj_writer.h"

#include <Imath/ImathVec.h>

#include <filesystem>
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
  ObjWriter writer_;
};

}  // namespace mien::anim
