#include "anim/exporters/obj_mesh.h"

namespace mien::anim {

ObjMeshWriter::ObjMeshWriter(const Character& character, Uvs uvs)
    : writer_(ObjTopology{character.triangles, character.triangle_material, character.materials, character.uvs,
                          character.triangle_uvs},
              character.positions.size(), uvs == Uvs::with ? ObjWriter::Uvs::with : ObjWriter::Uvs::without,
              ObjWriter::Normals::without) {}

void ObjMeshWriter::write(const std::vector<Imath::V3f>& positions, const std::filesystem::path& file) const {
  writer_.write(positions, {}, file, "mien control mesh");
}

}  // namespace mien::anim
