#pragma once
// Half-float OpenEXR output through OpenImageIO. Channels (EXR sorts them by name on disk):
//   R, G, B                 beauty: the subject, ACEScg linear, premultiplied by A
//   A                       alpha (coverage of the subject)
//   background.R/G/B        what the camera saw past the subject, premultiplied by 1 - A
//   diffuse.R/G/B, specular.R/G/B   the beauty split by its first bounce (R = diffuse.R + specular.R)
//   albedo.R/G/B            first-hit base colour
//   normal.X/Y/Z            first-hit world-space shading normal (0 on background)
//   depth.Z                 camera distance through the pixel centre (kEmptyDepth = 65504 where
//                           it misses the subject)
//   id.<part>               coverage matte of each part (material), e.g. id.skin, id.teeth
//   Noisy Image.R/G/B       a denoised frame's beauty as traced (R, G, B are then denoised)
//   Denoising Variance.R/G/B  the estimated variance of each noisy pixel (render/film/denoiser.h)
// Header: chromaticities = ACES AP1 primaries with the ACES white point, colorSpace = "ACEScg"
// (a colour space of looks/config.ocio, which also answers to OIIO's default "Linear");
// worldToCamera, worldToNDC; with a known frame rate framesPerSecond and a SMPTE timeCode
// (frame number counted from 00:00:00:00 at the nearest whole rate, non-drop); zip
// compression; mien:frame = frame number; empty DateTime (bytes depend on the image alone).
// Half float: values above 65504 are stored as +inf.
// The file is written under a temporary name in the same directory and renamed into place.
#include <cstdint>
#include <filesystem>

#include "render/integrator/frame_image.h"

namespace mien::render {

// Throws std::invalid_argument when the image's buffers disagree with its size and
// std::runtime_error naming `file` when it cannot be written.
void write_exr(const FrameImage& image, const std::filesystem::path& file);

// ACEScg (AP1) primaries + ACES white: Rx Ry Gx Gy Bx By Wx Wy.
inline constexpr float kAcesCgChromaticities[8] = {0.713f, 0.293f, 0.165f, 0.830f,
                                                   0.128f, 0.044f, 0.32168f, 0.33767f};

// SMPTE 12M time-and-flags word (BCD hours:minutes:seconds:frames, no flags) of `frame`
// counted from zero at `frames_per_second` rounded to a whole rate (at least 1).
std::uint32_t smpte_time_and_flags(int frame, double frames_per_second);

}  // namespace mien::render
