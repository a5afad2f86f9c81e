#pragma once
// Text and binary outputs of anim/ (WAV, timeline.json, OBJ, keypoints) go through
// common/temporary_file.h: written under a hidden temporary name and renamed into place.
#include "common/temporary_file.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace mien::anim {

inline void write_file_atomically(const std::filesystem::path& file,
                                  const std::function<void(std::ofstream&)>& write) {
  write_atomically(file, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw std::runtime_error(temporary.string() + ": cannot open for writing");
    write(out);
    out.flush();
    if (!out) throw std::runtime_error(temporary.string() + ": write failed");
  });
}

}  // namespace mien::anim
