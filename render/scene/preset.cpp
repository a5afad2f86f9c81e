#include "render/scene/preset.h"

#include <stdexcept>

namespace mien::render {

RenderPreset preset_by_name(std::string_view name) {
  // preview has film's 16:9 framing at a quarter of its width, so a preview frame shows what the
  // final frame will.
  if (name == "preview") return {"preview", 480, 270, 16, 2, 3, 3};
  if (name == "film") return {"film", 1920, 1080, 256, 3, 6, 3};
  throw std::invalid_argument("unknown render preset '" + std::string(name) +
                              "' (valid: preview, film)");
}

std::vector<std::string> preset_names() { return {"preview", "film"}; }

}  // namespace mien::render
