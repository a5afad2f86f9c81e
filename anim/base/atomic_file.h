#pragma once
// Every output file is written under a temporary name beside its target and renamed into place
// once complete, so a farm job that dies mid-write never leaves a half-written file. The name is
// hidden and carries the process id, so two jobs writing the same file never share it and a
// glob for the outputs never matches it (render/film/exr_writer.cpp names its frames the same way).
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace mien::anim {

inline void write_file_atomically(const std::filesystem::path& file,
                                  const std::function<void(std::ofstream&)>& write) {
  std::string name = ".";
  name += file.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += file.extension().string();
  const std::filesystem::path temporary = file.parent_path() / name;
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
