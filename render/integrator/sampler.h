#pragma once
// Deterministic per-sample random numbers from an Owen-scrambled Sobol sequence.
//
// Camera sample `sample` of a pixel is point `sample` of the pixel's own randomisation of the
// Sobol sequence, so the pixel's first 2^m samples stratify the pixel (and the lens, and the
// first light sample) like a (0, m, 2)-net. The numbers a path draws are taken four dimensions
// at a time ("padding", Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4)): draw d
// is dimension d mod 4 of a 4-D Sobol point whose index is shuffled, and whose coordinates are
// Owen-scrambled, by hashes of (frame, pixel x, pixel y, d / 4). Sobol's first four dimensions
// (Joe & Kuo's direction numbers, render/integrator/data/sobol_joe_kuo.tsv) thus serve every
// depth of the path, each group of four independent of the others. Nothing depends on thread
// ids or on shared state: a sample's numbers are a function of (frame, x, y, sample) alone.
#include <array>
#include <bit>
#include <cstdint>
#include <filesystem>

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

inline constexpr int kSobolDimensions = 4;

// Sobol's generator matrices as 32 direction integers a dimension: bit k of an index
// contributes directions[d][k] (its most significant bit weighs 1/2).
struct SobolMatrices {
  std::array<std::array<std::uint32_t, 32>, kSobolDimensions> directions{};
  // Built from sobol_joe_kuo.tsv under the data dir, once; a missing or malformed table is an
  // InputError naming the file (PathTracer's constructor asks first, before any render).
  static const SobolMatrices& get();
  // Joe & Kuo's table at `file` (their columns d, s, a, m; its first rows are enough).
  static SobolMatrices load(const std::filesystem::path& file);
};

// Point `index` of the Sobol sequence, its kSobolDimensions coordinates as 32 bits of [0, 1)
// each (dimension 0 = van der Corput). One pass over the index's set bits for all dimensions:
// a shuffled index is a random 32-bit number, whose bit-by-bit test mispredicted half its
// branches (about 8 % of a preview frame).
inline std::array<std::uint32_t, kSobolDimensions> sobol_point(std::uint32_t index) {
  const auto& v = SobolMatrices::get().directions;
  std::array<std::uint32_t, kSobolDimensions> x{};
  for (; index != 0; index &= index - 1) {
    const int k = std::countr_zero(index);
    for (int d = 0; d < kSobolDimensions; ++d) x[d] ^= v[d][k];
  }
  return x;
}

inline std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

// A base-2 Owen scramble of x, one random permutation per binary-tree node, from a hash whose
// bit k depends only on bits 0..k of its input (Burley 2020's improved Laine-Karras hash, on
// the reversed bits, so each output bit depends on the input's more significant bits only).
inline std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  x = reverse_bits(x);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return reverse_bits(x);
}

class SampleStream {
 public:
  SampleStream(int frame, int x, int y, int sample) : index_(static_cast<std::uint32_t>(sample)) {
    std::uint64_t h = 0x4D49454E52454E44ull;  // "MIENREND"
    h = hash_combine(h, static_cast<std::uint32_t>(frame));
    h = hash_combine(h, static_cast<std::uint32_t>(x));
    pixel_seed_ = hash_combine(h, static_cast<std::uint32_t>(y));
  }
  // The next dimension, uniform in [0, 1): 24 bits.
  float next() {
    const int lane = static_cast<int>(dimension_ % kSobolDimensions);
    if (lane == 0) draw_point(dimension_ / kSobolDimensions);
    ++dimension_;
    return static_cast<float>(point_[lane] >> 8) * 0x1.0p-24f;
  }

 private:
  void draw_point(std::uint32_t group) {
    std::uint64_t h = hash_combine(pixel_seed_, group);
    // An Owen scramble of the index keeps any aligned run of 2^m samples an aligned block of
    // 2^m Sobol points (a net), in another order for each group.
    const std::uint32_t shuffled = owen_scramble(index_, static_cast<std::uint32_t>(splitmix64(h)));
    const std::array<std::uint32_t, kSobolDimensions> point = sobol_point(shuffled);
    for (int d = 0; d < kSobolDimensions; ++d)
      point_[d] = owen_scramble(point[d], static_cast<std::uint32_t>(splitmix64(h)));
  }

  std::uint64_t pixel_seed_;
  std::uint32_t index_;
  std::uint32_t dimension_ = 0;
  std::array<std::uint32_t, kSobolDimensions> point_{};
};

}  // namespace mien::render
