#include "render/film/image_file.h"

#include <stdexcept>
#include <string>
#include <system_error>

#include <unistd.h>

namespace mien::render {

std::filesystem::path temporary_sibling(const std::filesystem::path& file) {
  std::string name(".");
  name.append(file.stem().string());
  name.append(".tmp");
  name.append(std::to_string(::getpid()));
  name.append(file.extension().string());
  return file.parent_path() / name;
}

void write_image_file(const std::filesystem::path& file, const char* format, const OIIO::ImageSpec& spec,
                      OIIO::TypeDesc pixel_type, const void* pixels) {
  if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path());
  const std::filesystem::path tmp = temporary_sibling(file);
  auto out = OIIO::ImageOutput::create(format);
  if (!out) throw std::runtime_error(std::string("OpenImageIO has no ") + format + " writer");
  if (!out->open(tmp.string(), spec) || !out->write_image(pixel_type, pixels) || !out->close()) {
    const std::string err = out->geterror();
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + file.string() + ": " + err);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " +
                             ec.message());
  }
}

}  // namespace mien::render
