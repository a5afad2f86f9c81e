#include "anim/exporters/point_cache.h"

#include "base/temporary_file.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

namespace mien::anim {
namespace {

// Appends the formats' 32-bit fields in the file's byte order, whatever the host's.
class Bytes {
 public:
  explicit Bytes(bool big_endian) : big_endian_(big_endian) {}
  void u32(std::uint32_t v) {
    char b[4];
    for (int i = 0; i < 4; ++i) b[i] = static_cast<char>(v >> (big_endian_ ? 24 - 8 * i : 8 * i));
    data_.append(b, 4);
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v) { u32(std::bit_cast<std::uint32_t>(v)); }
  void text(const char* s, std::size_t n) { data_.append(s, n); }
  // A frame's points, x, y, z each, into one buffer written at once.
  void points(const std::vector<Imath::V3f>& p) {
    data_.resize(p.size() * 12);
    char* at = data_.data();
    for (const Imath::V3f& v : p)
      for (float c : {v.x, v.y, v.z}) {
        const std::uint32_t u = std::bit_cast<std::uint32_t>(c);
        for (int i = 0; i < 4; ++i) *at++ = static_cast<char>(u >> (big_endian_ ? 24 - 8 * i : 8 * i));
      }
  }
  void write(std::ofstream& out) const { out.write(data_.data(), static_cast<std::streamsize>(data_.size())); }

 private:
  bool big_endian_;
  std::string data_;
};

std::int32_t int32_field(std::size_t value, const char* what) {
  if (value > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::invalid_argument(std::string("point cache: ") + what + " " + std::to_string(value) + " does not fit the format's 32-bit field");
  return static_cast<std::int32_t>(value);
}

}  // namespace

void write_point_cache(PointCacheFormat format, const std::filesystem::path& file, std::size_t point_count,
                       const PointCacheFrames& frames,
                       const std::function<std::vector<Imath::V3f>(int frame)>& points) {
  const std::int32_t points_field = int32_field(point_count, "point count");
  const std::int32_t frames_field = int32_field(static_cast<std::size_t>(std::max(frames.count, 0)), "frame count");
  const bool mdd = format == PointCacheFormat::mdd;
  write_file_atomically(file, [&](std::ofstream& out) {
    Bytes bytes(mdd);
    if (mdd) {
      bytes.i32(frames_field);
      bytes.i32(points_field);
      for (int k = 0; k < frames.count; ++k) bytes.f32(static_cast<float>((frames.first - 1 + k) / frames.fps));
    } else {
      bytes.text("POINTCACHE2", 12);  // with its terminating NUL: the 12-byte signature
      bytes.i32(1);                   // the format's version
      bytes.i32(points_field);
      bytes.f32(static_cast<float>(frames.first));
      bytes.f32(1.0f);  // frames between samples: one sample a frame
      bytes.i32(frames_field);
    }
    bytes.write(out);
    for (int k = 0; k < frames.count; ++k) {
      const int frame = frames.first + k;
      const std::vector<Imath::V3f> p = points(frame);
      if (p.size() != point_count)
        throw std::invalid_argument("point cache: frame " + std::to_string(frame) + " has " + std::to_string(p.size()) +
                                    " points, the cache " + std::to_string(point_count));
      bytes.points(p);
      bytes.write(out);
    }
  });
}

}  // namespace mien::anim
