#pragma once
// Locates render data files (looks/, scenes/). They are read from the source tree the binary
// was built from (MIEN_DATA_DIR at configure time), or from $MIEN_DATA_DIR when set.
#include <cstdlib>
#include <filesystem>
#include <string_view>

namespace mien::render {

inline std::filesystem::path data_path(std::string_view relative) {
  const char* override_dir = std::getenv("MIEN_DATA_DIR");
  const std::filesystem::path root =
      override_dir && *override_dir ? override_dir : MIEN_RENDER_DATA_DIR;
  return root / relative;
}

}  // namespace mien::render
