#include "render/film/exr_writer.h"

#include "render/film/image_file.h"

#include <OpenImageIO/imageio.h>

#include <stdexcept>
#include <vector>

namespace mien::render {

void write_exr(const FrameImage& img, const std::filesystem::path& file) {
  const std::size_t n = img.pixel_count();
  if (n == 0 || img.beauty.size() != 3 * n || img.alpha.size() != n || img.albedo.size() != 3 * n ||
      img.normal.size() != 3 * n || img.depth.size() != n)
    throw std::invalid_argument("write_exr: FrameImage buffers do not match its size");

  constexpr int kChannels = 11;
  OIIO::ImageSpec spec(img.width, img.height, kChannels, OIIO::TypeDesc::HALF);
  spec.channelnames = {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B",
                       "normal.X", "normal.Y", "normal.Z", "depth.Z"};
  spec.alpha_channel = 3;
  spec.z_channel = 10;
  spec.attribute("compression", "zip");
  spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), kAcesCgChromaticities);
  spec.attribute("oiio:ColorSpace", "ACEScg");
  spec.attribute("mien:frame", img.frame_number);
  // OIIO stamps the current time as DateTime unless one is given; an empty value keeps the
  // header (and so the file's bytes) a function of the frame alone.
  spec.attribute("DateTime", "");

  std::vector<float> interleaved(n * kChannels);
  for (std::size_t i = 0; i < n; ++i) {
    float* p = &interleaved[i * kChannels];
    p[0] = img.beauty[3 * i];
    p[1] = img.beauty[3 * i + 1];
    p[2] = img.beauty[3 * i + 2];
    p[3] = img.alpha[i];
    p[4] = img.albedo[3 * i];
    p[5] = img.albedo[3 * i + 1];
    p[6] = img.albedo[3 * i + 2];
    p[7] = img.normal[3 * i];
    p[8] = img.normal[3 * i + 1];
    p[9] = img.normal[3 * i + 2];
    p[10] = img.depth[i];
  }

  write_image_file(file, "openexr", spec, OIIO::TypeDesc::FLOAT, interleaved.data());
}

}  // namespace mien::render
