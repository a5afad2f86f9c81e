#pragma once
// Colour management: loads looks/config.ocio (OCIO 2.1, BuiltinTransforms only) and hands out
// CPU processors from the working space (ACEScg, role scene_linear) to a display/view.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace mien::render {

// Converts packed RGB float pixels in place. Cheap to copy (shares the OCIO processor).
class DisplayProcessor {
 public:
  DisplayProcessor() = default;
  // rgb holds pixel_count * 3 floats, converted in place.
  void apply(float* rgb, std::size_t pixel_count) const;
  bool valid() const { return impl_ != nullptr; }
  // The conversion changes nothing (OCIO's isNoOp: e.g. a texture's "Linear", ACEScg's alias,
  // to ACEScg), so a caller may skip apply().
  bool identity() const;

 private:
  friend class ColorConfig;
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

class ColorConfig {
 public:
  // Throws std::runtime_error naming the file when it cannot be read or validated.
  explicit ColorConfig(const std::filesystem::path& config_file);
  // looks/config.ocio under the data dir.
  static std::filesystem::path default_path();

  // Name of the scene_linear role's colour space ("ACEScg").
  std::string working_space() const;
  std::vector<std::string> displays() const;
  std::vector<std::string> views(const std::string& display) const;

  // working space -> display/view, e.g. ("sRGB", "ACES 1.0 SDR-video").
  DisplayProcessor display_processor(const std::string& display, const std::string& view) const;
  // working space -> another scene colour space, e.g. "Linear sRGB", "ACES2065-1".
  DisplayProcessor colorspace_processor(const std::string& to_space) const;
  // Another colour space (a texture's, e.g. "sRGB" for a PNG) -> the working space.
  DisplayProcessor to_working_processor(const std::string& from_space) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

inline constexpr const char* kDefaultDisplay = "sRGB";
inline constexpr const char* kDefaultView = "ACES 1.0 SDR-video";

}  // namespace mien::render
