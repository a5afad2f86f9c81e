#pragma once
// Deterministic per-sample random numbers. The stream for one camera sample depends only on
// (frame, pixel x, pixel y, sample index): it is seeded by hashing those four integers and
// then advanced with SplitMix64. No thread ids, no shared state.
#include <cstdint>

namespace mien::render {

inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t value) {
  std::uint64_t s = seed ^ (value + 0x9E3779B97F4A7C15ull + (seed << 6) + (seed >> 2));
  return splitmix64(s);
}

class SampleStream {
 public:
  SampleStream(int frame, int x, int y, int sample) {
    std::uint64_t h = 0x4D49454E52454E44ull;  // "MIENREND"
    h = hash_combine(h, static_cast<std::uint32_t>(frame));
    h = hash_combine(h, static_cast<std::uint32_t>(x));
    h = hash_combine(h, static_cast<std::uint32_t>(y));
    h = hash_combine(h, static_cast<std::uint32_t>(sample));
    state_ = h;
  }
  // Uniform in [0, 1): 24 random mantissa bits.
  float next() { return static_cast<float>(splitmix64(state_) >> 40) * 0x1.0p-24f; }

 private:
  std::uint64_t state_;
};

}  // namespace mien::render
