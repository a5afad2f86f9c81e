#pragma once
// Point caches (docs/exports.md): every frame's vertex positions of one mesh, which animation
// packages read to deform a mesh of the same vertices in the same order (Blender's Mesh Cache
// modifier, 3ds Max's Point Cache, Houdini, LightWave). Two formats:
// * PC2, 3ds Max's Point Cache 2, little-endian: a 32-byte header (signature "POINTCACHE2\0",
//   version 1, point count, start frame, frames a sample, sample count), then per sample every
//   point's x, y, z as float32.
// * MDD, LightWave's Motion Designer, big-endian: frame count, point count, each frame's time in
//   seconds as float32, then per frame every point's x, y, z as float32.
// Positions as given: mien's metres, y up (anim::Character).
#include <Imath/ImathVec.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

namespace mien::anim {

enum class PointCacheFormat { pc2, mdd };

struct PointCacheFrames {
  int first = 1;     // the first frame's number, mien's 1-based numbering (frame n is at (n - 1) / fps)
  int count = 0;
  double fps = 24.0;
};

// Writes `frames` of a mesh of `point_count` points to `file` under a temporary name, renamed
// once complete. points(n) gives frame n's positions; frames are asked for in order and only one
// is held at a time, so a long shot costs no more memory than a short one. A frame with another
// number of points is std::invalid_argument; nothing is left on any failure.
void write_point_cache(PointCacheFormat format, const std::filesystem::path& file, std::size_t point_count,
                       const PointCacheFrames& frames,
                       const std::function<std::vector<Imath::V3f>(int frame)>& points);

}  // namespace mien::anim
