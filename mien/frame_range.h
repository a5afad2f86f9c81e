#pragma once
// `--frames A-B`: 1-based, inclusive, checked against the shot before anything is written.
#include <optional>
#include <string>

namespace mien::cli {

struct FrameRange {
  int first;  // 1-based
  int last;   // inclusive
};

// Throws std::invalid_argument with a one-line reason for malformed or impossible ranges.
FrameRange parse_frame_range(const std::string& text, int frame_count);

}  // namespace mien::cli
