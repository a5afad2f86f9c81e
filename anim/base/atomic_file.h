#pragma once
// Every output file is written under a temporary name beside its target and renamed into place
// once complete, so a farm job that dies mid-write never leaves a half-written file.
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

namespace mien::anim {

inline void write_file_atomically(const std::filesystem::path& file,
                                  const std::function<void(std::ofstream&)>& write) {
  std::filesystem::path temporary = file;
  temporary += ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw std::runtime_error(temporary.string() + ": cannot open for writing");
    write(out);
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(temporary);
      throw std::runtime_error(temporary.string() + ": write failed");
    }
  }
  std::filesystem::rename(temporary, file);
}

}  // namespace mien::anim
