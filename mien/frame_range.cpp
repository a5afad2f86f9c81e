#include "mien/frame_range.h"

#include <charconv>
#include <stdexcept>

namespace mien::cli {
namespace {

int parse_int(std::string_view s, const std::string& whole) {
  int value = 0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || error != std::errc() || end != s.data() + s.size())
    throw std::invalid_argument("--frames '" + whole + "' is not A-B with whole numbers A and B");
  return value;
}

}  // namespace

FrameRange parse_frame_range(const std::string& text, int frame_count) {
  const auto dash = text.find('-');
  const std::string_view view(text);
  const FrameRange range = dash == std::string::npos
                               ? FrameRange{parse_int(view, text), parse_int(view, text)}
                               : FrameRange{parse_int(view.substr(0, dash), text),
                                            parse_int(view.substr(dash + 1), text)};
  if (range.first < 1 || range.last < range.first || range.last > frame_count)
    throw std::invalid_argument("--frames " + text + " is outside the shot's frames 1-" +
                                std::to_string(frame_count));
  return range;
}

}  // namespace mien::cli
