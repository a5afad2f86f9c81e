#include "anim/face/builders/obj_file.h"

#include "base/input_error.h"
#include "base/read_file.h"

#include <zlib.h>

#include <charconv>
#include <sstream>

namespace mien::anim {

std::string read_maybe_gzip(const std::filesystem::path& file) {
  if (file.extension() != ".gz") return read_file(file);
  gzFile in = gzopen(file.c_str(), "rb");
  if (!in) throw InputError(file.string(), 0, "cannot open");
  std::string text;
  char buffer[1 << 16];
  int n = 0;
  while ((n = gzread(in, buffer, sizeof buffer)) > 0) text.append(buffer, static_cast<std::size_t>(n));
  const bool failed = n < 0;
  gzclose(in);
  if (failed) throw InputError(file.string(), 0, "not a valid gzip file");
  return text;
}

ObjMesh read_obj(const std::filesystem::path& file) {
  const std::string text = read_maybe_gzip(file);
  ObjMesh mesh;
  std::string material = "default";
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    std::istringstream words(line);
    std::string tag;
    words >> tag;
    if (tag == "v") {
      Imath::V3f p;
      if (!(words >> p.x >> p.y >> p.z)) throw InputError(file.string(), number, "a vertex needs three numbers");
      mesh.positions.push_back(p);
    } else if (tag == "vt") {
      Imath::V2f uv;
      if (!(words >> uv.x >> uv.y)) throw InputError(file.string(), number, "a texture coordinate needs two numbers");
      mesh.uvs.push_back(uv);
    } else if (tag == "usemtl") {
      words >> material;
    } else if (tag == "f") {
      std::vector<int> face, uvs;
      std::string corner;
      while (words >> corner) {
        int index = 0;
        const char* const last = corner.data() + corner.size();
        const auto [end, error] = std::from_chars(corner.data(), last, index);
        if (error != std::errc() || index < 1 || index > static_cast<int>(mesh.positions.size()))
          throw InputError(file.string(), number, "face corner '" + corner + "' is not a vertex defined above");
        face.push_back(index - 1);
        // v/vt, v/vt/vn or v//vn: the texture coordinate, when named, follows the first slash.
        if (end != last && *end == '/' && end + 1 != last && end[1] != '/') {
          int uv = 0;
          const auto [uv_end, uv_error] = std::from_chars(end + 1, last, uv);
          if (uv_error != std::errc() || uv < 1 || uv > static_cast<int>(mesh.uvs.size()))
            throw InputError(file.string(), number, "face corner '" + corner + "' names no texture coordinate defined above");
          uvs.push_back(uv - 1);
        }
      }
      if (face.size() < 3) throw InputError(file.string(), number, "a face needs at least three corners");
      if (!uvs.empty() && uvs.size() != face.size())
        throw InputError(file.string(), number, "some of the face's corners name a texture coordinate and some do not");
      mesh.faces.push_back(std::move(face));
      mesh.face_uvs.push_back(std::move(uvs));
      mesh.face_material.push_back(material);
    }
  }
  if (mesh.faces.empty()) throw InputError(file.string(), 0, "no faces");
  return mesh;
}

}  // namespace mien::anim
