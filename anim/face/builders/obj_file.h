#pragma once
// Wavefront OBJ meshes as the ICT-FaceKit ships them (optionally gzip-compressed): positions,
// polygon faces and each face's `usemtl` name, and the texture coordinates its corners name
// (`vt`, `f v/vt`). Normals are skipped.
#include <filesystem>
#include <string>
#include <vector>

#include <Imath/ImathVec.h>

namespace mien::anim {

struct ObjMesh {
  std::vector<Imath::V3f> positions;
  std::vector<std::vector<int>> faces;  // 0-based vertex indices
  std::vector<std::string> face_material;
  std::vector<Imath::V2f> uvs;            // `vt` u v, as written (OBJ's v is up)
  std::vector<std::vector<int>> face_uvs;  // per face, its corners' 0-based `vt` indices; empty
                                           // when the face's corners name none
};

// Reads FILE (a .gz name is decompressed). Throws InputError naming the file and line.
ObjMesh read_obj(const std::filesystem::path& file);

// The whole text of a file, gunzipped when its name ends in .gz. Throws InputError.
std::string read_maybe_gzip(const std::filesystem::path& file);

}  // namespace mien::anim
