#pragma once
// Half-float OpenEXR output through OpenImageIO. Channels (EXR sorts them by name on disk):
//   R, G, B        beauty, ACEScg linear
//   A              alpha (coverage of the subject)
//   albedo.R/G/B   first-hit base colour
//   normal.X/Y/Z   first-hit world-space shading normal (0 on background)
//   depth.Z        camera distance through the pixel centre (+inf on background)
// Header: chromaticities = ACES AP1 primaries with the ACES white point; zip compression;
// mien:frame = frame number; empty DateTime (bytes depend on the image alone). Half float:
// values above 65504 are stored as +inf.
// The file is written under a temporary name in the same directory and renamed into place.
#include <filesystem>

#include "render/integrator/frame_image.h"

namespace mien::render {

// Throws std::invalid_argument when the image's buffers disagree with its size and
// std::runtime_error naming `file` when it cannot be written.
void write_exr(const FrameImage& image, const std::filesystem::path& file);

// ACEScg (AP1) primaries + ACES white: Rx Ry Gx Gy Bx By Wx Wy.
inline constexpr float kAcesCgChromaticities[8] = {0.713f, 0.293f, 0.165f, 0.830f,
                                                   0.128f, 0.044f, 0.32168f, 0.33767f};

}  // namespace mien::render
