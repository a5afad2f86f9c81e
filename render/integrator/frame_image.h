#pragma once
// One rendered frame's AOVs, row-major from the top-left pixel, float32 in memory.
//
// The beauty holds the subject only, premultiplied by alpha (a pixel's camera samples that hit
// the subject, summed and divided by all its samples); what the camera sees past the subject
// (environment, backdrop, a light) is the `background` layer, premultiplied by 1 - alpha the
// same way. beauty + background is the frame as seen; beauty alone goes over a plate.
// beauty = diffuse + specular + subsurface (+ emission) per sample (the light's path split at its first surface hit).
#include <Imath/ImathMatrix.h>

#include <cstddef>
#include <string>
#include <vector>

namespace mien::render {

// depth of a pixel whose centre ray misses the subject: the largest finite half float, so the
// EXR's depth stays finite ("farther than anything in the frame") for compositing tools.
inline constexpr float kEmptyDepth = 65504.0f;

struct FrameImage {
  int width = 0;
  int height = 0;
  int frame_number = 0;
  std::vector<float> beauty;      // RGB, ACEScg linear radiance of the subject, premultiplied (3)
  std::vector<float> background;  // RGB, what samples missing the subject saw, premultiplied (3)
  std::vector<float> diffuse;     // RGB, beauty's part whose first bounce was the diffuse lobe (3)
  std::vector<float> specular;    // RGB, beauty's part whose first bounce was the GGX lobes (3)
  std::vector<float> subsurface;  // RGB, beauty's part whose first bounce entered the skin (3)
  // RGB, the light the first surface seen emits (Material::emission) (3); empty when no
  // material of the frame emits.
  std::vector<float> emission;
  std::vector<float> alpha;       // fraction of camera samples that hit the subject (1)
  std::vector<float> albedo;      // RGB base colour at the first hit, sample average (3)
  std::vector<float> normal;      // world-space shading normal at the first hit, unit or 0 (3)
  std::vector<float> depth;       // camera distance through the pixel centre; kEmptyDepth if none
  // The denoiser's input (IntegratorSettings::half_buffers; empty otherwise): the beauty of the
  // even-numbered samples alone (0, 2, 4, ...), summed and divided by their count; the odd ones'
  // follow from it and the beauty (render/film/denoiser.h).
  std::vector<float> beauty_even;  // RGB (3)
  // Written by the denoiser (empty otherwise): the beauty as traced, before it was denoised,
  // and the estimated variance of each of its pixel means (the EXR's "Noisy Image" and
  // "Denoising Variance" layers).
  std::vector<float> noisy_beauty;      // RGB (3)
  std::vector<float> beauty_variance;  // RGB (3)
  // One coverage matte per part (material): the fraction of the pixel's camera samples whose
  // first hit was that part; part_names.size() values per pixel, summing to alpha.
  std::vector<std::string> part_names;
  std::vector<float> part_coverage;
  // The camera, as OpenEXR's standard attributes define them (row vectors, p' = p * M):
  // worldToCamera into a left-handed camera space (+x right, +y up, +z the view direction);
  // worldToNDC onto the image, (0, 0) top left, (1, 1) bottom right, after the divide by w.
  Imath::M44f world_to_camera;
  Imath::M44f world_to_ndc;
  double frames_per_second = 0.0;  // 0: unknown (no rate or timecode in the EXR)

  void resize(int w, int h, std::size_t parts) {
    width = w;
    height = h;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    for (auto* rgb : {&beauty, &background, &diffuse, &specular, &subsurface, &albedo, &normal}) rgb->assign(3 * n, 0.0f);
    alpha.assign(n, 0.0f);
    depth.assign(n, 0.0f);
    part_coverage.assign(parts * n, 0.0f);
    for (auto* optional : {&beauty_even, &noisy_beauty, &beauty_variance, &emission}) optional->clear();
  }
  std::size_t pixel_count() const {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  // beauty + background: the frame as the camera saw it (RGB per pixel).
  std::vector<float> composite() const {
    std::vector<float> out(beauty.size());
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = beauty[i] + background[i];
    return out;
  }
};

}  // namespace mien::render
