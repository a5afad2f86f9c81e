#pragma once
// One rendered frame's AOVs, row-major from the top-left pixel, float32 in memory.
#include <cstddef>
#include <vector>

namespace mien::render {

struct FrameImage {
  int width = 0;
  int height = 0;
  int frame_number = 0;
  std::vector<float> beauty;  // RGB, ACEScg linear radiance (3 per pixel)
  std::vector<float> alpha;   // fraction of camera samples that hit the subject (1 per pixel)
  std::vector<float> albedo;  // RGB base colour at the first hit, sample average (3 per pixel)
  std::vector<float> normal;  // world-space shading normal at the first hit, unit or 0 (3)
  std::vector<float> depth;   // camera distance through the pixel centre; +inf = background

  void resize(int w, int h) {
    width = w;
    height = h;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    beauty.assign(3 * n, 0.0f);
    alpha.assign(n, 0.0f);
    albedo.assign(3 * n, 0.0f);
    normal.assign(3 * n, 0.0f);
    depth.assign(n, 0.0f);
  }
  std::size_t pixel_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
};

}  // namespace mien::render
