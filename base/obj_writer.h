#pragma once
// Wavefront OBJ of a triangle mesh at some positions (docs/exports.md): `v` lines, where asked
// `vn` lines (one per vertex, indexed as the vertices) and `vt` lines (OBJ's v up: 1 - glTF's
// t), then per material run a `usemtl` and the triangles as `f v/vt/vn`, `f v//vn`, `f v/vt` or
// `f v`. Numbers are the shortest text that reads back as the same float (std::to_chars), so
// an OBJ is its pose exactly and the same whatever wrote it. The texture coordinates and
// faces, the same every frame, are formatted once. The one OBJ writer of the project: the
// animation's control meshes (anim/exporters/obj_mesh.h) and the renderer's refined mesh
// (mien export) both write through it.
#include <Imath/ImathVec.h>

#include <array>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "base/temporary_file.h"

namespace mien {

// What the faces need, as views of the caller's mesh.
struct ObjTopology {
  std::span<const std::array<int, 3>> triangles;
  std::span<const int> triangle_material;          // per triangle, into material_names
  std::span<const std::string> material_names;
  std::span<const Imath::V2f> uvs;                 // s right, t down from the top (glTF's)
  std::span<const std::array<int, 3>> triangle_uvs;  // empty: no texture coordinates
};

class ObjWriter {
 public:
  enum class Uvs { with, without };
  enum class Normals { with, without };

  ObjWriter(const ObjTopology& topology, std::size_t vertex_count, Uvs uvs, Normals normals)
      : vertex_count_(vertex_count), normals_(normals == Normals::with) {
    Text t;
    const bool textured = uvs == Uvs::with && !topology.triangle_uvs.empty();
    if (textured)
      for (const Imath::V2f& uv : topology.uvs) t << "vt " << uv.x << ' ' << 1.0f - uv.y << '\n';
    int material = -1;
    for (std::size_t i = 0; i < topology.triangles.size(); ++i) {
      if (topology.triangle_material[i] != material) {
        material = topology.triangle_material[i];
        t << "usemtl " << topology.material_names[static_cast<std::size_t>(material)] << '\n';
      }
      t << 'f';
      for (int k = 0; k < 3; ++k) {
        const int v = topology.triangles[i][k] + 1;
        t << ' ' << v;
        if (textured) t << '/' << topology.triangle_uvs[i][k] + 1;
        if (normals_) t << (textured ? "/" : "//") << v;
      }
      t << '\n';
    }
    faces_ = std::move(t.str());
  }

  // Writes `file` (under a temporary name, renamed once complete) with `header` as its first
  // comment line; positions (and normals, where the writer has them) are the mesh's vertices in
  // order. std::invalid_argument where their number differs.
  void write(std::span<const Imath::V3f> positions, std::span<const Imath::V3f> normals,
             const std::filesystem::path& file, std::string_view header) const {
    if (positions.size() != vertex_count_ || (normals_ && normals.size() != vertex_count_))
      throw std::invalid_argument("OBJ " + file.string() + ": " + std::to_string(positions.size()) +
                                  " positions (" + std::to_string(normals.size()) + " normals) for a mesh of " +
                                  std::to_string(vertex_count_) + " vertices");
    Text t;
    t.reserve(positions.size() * (normals_ ? 80 : 40) + header.size() + 4);  // a line's three numbers of up to 12 characters
    t << "# " << header << '\n';
    for (const Imath::V3f& p : positions) t << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
    if (normals_)
      for (const Imath::V3f& n : normals) t << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
    write_file_atomically(file, [&](std::ofstream& out) {
      out.write(t.str().data(), static_cast<std::streamsize>(t.str().size()));
      out.write(faces_.data(), static_cast<std::streamsize>(faces_.size()));
    });
  }

 private:
  // Appends numbers without a stream: std::to_chars into the string's spare room.
  class Text {
   public:
    std::string& str() { return s_; }
    void reserve(std::size_t n) { s_.reserve(n); }
    Text& operator<<(std::string_view text) {
      s_ += text;
      return *this;
    }
    Text& operator<<(const char* literal) { return *this << std::string_view(literal); }
    Text& operator<<(const std::string& text) { return *this << std::string_view(text); }
    Text& operator<<(char c) {
      s_ += c;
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

  std::size_t vertex_count_;
  bool normals_;
  std::string faces_;  // the vt, usemtl and f lines
};

}  // namespace mien
