#include "anim/exporters/obj_mesh.h"

#include "base/temporary_file.h"

#include <charconv>
#include <fstream>
#include <stdexcept>

namespace mien::anim {
namespace {

// Appends numbers without a stream: std::to_chars into the string's spare room.
class Text {
 public:
  std::string& str() { return s_; }
  void reserve(std::size_t n) { s_.reserve(n); }
  Text& operator<<(const char* literal) {
    s_ += literal;
    return *this;
  }
  Text& operator<<(char c) {
    s_ += c;
    return *this;
  }
  Text& operator<<(const std::string& text) {
    s_ += text;
    return *this;
  }
  template <typename Number>
  Text& operator<<(Number value) {
    char buffer[32];  // a float's shortest form is at most 15 characters, an int's 11
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
    s_.append(buffer, end);
    return *this;
  }

 private:
  std::string s_;
};

}  // namespace

ObjMeshWriter::ObjMeshWriter(const Character& character, Uvs uvs) : vertex_count_(character.positions.size()) {
  Text t;
  const bool textured = uvs == Uvs::with && !character.triangle_uvs.empty();
  if (textured)
    for (const Imath::V2f& uv : character.uvs) t << "vt " << uv.x << ' ' << 1.0f - uv.y << '\n';
  int material = -1;
  for (std::size_t i = 0; i < character.triangles.size(); ++i) {
    if (character.triangle_material[i] != material) {
      material = character.triangle_material[i];
      t << "usemtl " << character.materials[material] << '\n';
    }
    t << 'f';
    for (int k = 0; k < 3; ++k) {
      t << ' ' << character.triangles[i][k] + 1;
      if (textured) t << '/' << character.triangle_uvs[i][k] + 1;
    }
    t << '\n';
  }
  topology_ = std::move(t.str());
}

void ObjMeshWriter::write(const std::vector<Imath::V3f>& positions, const std::filesystem::path& file) const {
  if (positions.size() != vertex_count_)
    throw std::invalid_argument("OBJ " + file.string() + ": " + std::to_string(positions.size()) + " positions for a mesh of " +
                                std::to_string(vertex_count_) + " vertices");
  Text t;
  t.reserve(positions.size() * 40 + 32);  // "v " and three numbers of up to 12 characters a line
  t << "# mien control mesh\n";
  for (const Imath::V3f& p : positions) t << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  write_file_atomically(file, [&](std::ofstream& out) {
    out.write(t.str().data(), static_cast<std::streamsize>(t.str().size()));
    out.write(topology_.data(), static_cast<std::streamsize>(topology_.size()));
  });
}

}  // namespace mien::anim
