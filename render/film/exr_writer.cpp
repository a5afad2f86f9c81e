#include "render/film/exr_writer.h"

#include "render/film/image_file.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace mien::render {

namespace {
std::uint32_t bcd(int value) { return static_cast<std::uint32_t>((value / 10) << 4 | (value % 10)); }

// The rate as a rational: whole rates over 1, NTSC rates (23.976, 29.97, ...) as N*1000/1001.
std::array<int, 2> rate_rational(double fps) {
  const double whole = std::round(fps);
  if (std::abs(fps - whole) < 1e-6) return {static_cast<int>(whole), 1};
  const double ntsc = std::round(fps * 1.001);
  if (std::abs(fps - ntsc / 1.001) < 1e-3) return {static_cast<int>(ntsc) * 1000, 1001};
  return {static_cast<int>(std::lround(fps * 1000.0)), 1000};
}
}  // namespace

std::uint32_t smpte_time_and_flags(int frame, double frames_per_second) {
  const int rate = std::max(1, static_cast<int>(std::lround(frames_per_second)));
  // Timecode wraps at 24 hours.
  const long total = static_cast<long>(std::max(frame, 0)) % (24L * 3600L * rate);
  const int ff = static_cast<int>(total % rate);
  const long seconds = total / rate;
  const int ss = static_cast<int>(seconds % 60), mm = static_cast<int>(seconds / 60 % 60),
            hh = static_cast<int>(seconds / 3600);
  // Frames in bits 0-5, seconds 8-14, minutes 16-22, hours 24-29 (OpenEXR's TimeCode layout).
  return bcd(ff) | bcd(ss) << 8 | bcd(mm) << 16 | bcd(hh) << 24;
}

void write_exr(const FrameImage& img, const std::filesystem::path& file) {
  const std::size_t n = img.pixel_count();
  const std::size_t parts = img.part_names.size();
  const auto rgb_ok = [&](const std::vector<float>& v) { return v.size() == 3 * n; };
  if (n == 0 || !rgb_ok(img.beauty) || !rgb_ok(img.background) || !rgb_ok(img.diffuse) ||
      !rgb_ok(img.specular) || !rgb_ok(img.subsurface) || !rgb_ok(img.albedo) || !rgb_ok(img.normal) || img.alpha.size() != n ||
      img.depth.size() != n || img.part_coverage.size() != parts * n ||
      (!img.emission.empty() && !rgb_ok(img.emission)) || (!img.noisy_beauty.empty() && !rgb_ok(img.noisy_beauty)) || (!img.beauty_variance.empty() && !rgb_ok(img.beauty_variance)))
    throw std::invalid_argument("write_exr: FrameImage buffers do not match its size");

  // (channel name prefix, buffer, components) in the order they are interleaved.
  struct Layer {
    const char* name;
    const std::vector<float>* data;
    int components;
  };
  std::vector<Layer> layers = {{"", &img.beauty, 3},           {"A", &img.alpha, 1},
                                {"background.", &img.background, 3}, {"diffuse.", &img.diffuse, 3},
                                {"specular.", &img.specular, 3},  {"subsurface.", &img.subsurface, 3},
                                {"albedo.", &img.albedo, 3},
                                {"normal.", &img.normal, 3},      {"depth.Z", &img.depth, 1}};
  if (!img.emission.empty()) layers.push_back({"emission.", &img.emission, 3});  // a frame with emitting materials
  // A denoised frame: the traced beauty and its variance under Cycles' pass names.
  if (!img.noisy_beauty.empty()) layers.push_back({"Noisy Image.", &img.noisy_beauty, 3});
  if (!img.beauty_variance.empty()) layers.push_back({"Denoising Variance.", &img.beauty_variance, 3});
  std::vector<std::string> names;
  for (const Layer& l : layers) {
    if (l.components == 1) {
      names.emplace_back(l.name);
      continue;
    }
    const char* suffixes = std::string(l.name) == "normal." ? "XYZ" : "RGB";
    for (int c = 0; c < 3; ++c) names.push_back(std::string(l.name) + suffixes[c]);
  }
  for (const std::string& part : img.part_names) names.push_back("id." + part);
  const int channels = static_cast<int>(names.size());

  OIIO::ImageSpec spec(img.width, img.height, channels, OIIO::TypeDesc::HALF);
  spec.channelnames = names;
  spec.alpha_channel = 3;
  spec.z_channel = static_cast<int>(std::find(names.begin(), names.end(), "depth.Z") - names.begin());
  spec.attribute("compression", "zip");
  spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), kAcesCgChromaticities);
  spec.attribute("colorSpace", "ACEScg");
  spec.attribute("worldToCamera", OIIO::TypeMatrix44, &img.world_to_camera);
  spec.attribute("worldToNDC", OIIO::TypeMatrix44, &img.world_to_ndc);
  if (img.frames_per_second > 0.0) {
    const std::array<int, 2> rate = rate_rational(img.frames_per_second);
    spec.attribute("FramesPerSecond", OIIO::TypeRational, rate.data());
    const std::uint32_t timecode[2] = {smpte_time_and_flags(img.frame_number, img.frames_per_second), 0};
    spec.attribute("smpte:TimeCode", OIIO::TypeTimeCode, timecode);
  }
  spec.attribute("mien:frame", img.frame_number);
  // OIIO stamps the current time as DateTime unless one is given; an empty value keeps the
  // header (and so the file's bytes) a function of the frame alone.
  spec.attribute("DateTime", "");

  // Interleaved in the file's half floats (Imath's rounding, what OIIO's conversion does): OIIO
  // writes them as they are, where from floats it would convert into a frame-sized buffer of
  // its own (about 3 % of a preview frame in its allocation and conversion).
  std::vector<Imath::half> interleaved(n * channels);
  for (std::size_t i = 0; i < n; ++i) {
    Imath::half* p = &interleaved[i * channels];
    for (const Layer& l : layers)
      for (int c = 0; c < l.components; ++c) *p++ = (*l.data)[i * l.components + c];
    for (std::size_t k = 0; k < parts; ++k) *p++ = img.part_coverage[i * parts + k];
  }

  write_image_file(file, "openexr", spec, OIIO::TypeDesc::HALF, interleaved.data());
}

}  // namespace mien::render
