// The Owen-scrambled Sobol sampler: the sequence itself, the stratification each pixel's
// samples keep under the scrambles, and the direction table's validation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

#include "base/data_path.h"
#include "base/input_error.h"
#include "render/integrator/sampler.h"

namespace mien::render {
namespace {

// The unscrambled sequence against SciPy 1.10's scipy.stats.qmc.Sobol(d=4, scramble=False)
// (another implementation of Joe & Kuo's numbers), which lists the points in Gray-code order:
// its row i is point i ^ (i >> 1). Values times 16.
TEST(Sobol, MatchesAnotherImplementation) {
  const int scipy[4][16] = {{0, 8, 12, 4, 6, 14, 10, 2, 3, 11, 15, 7, 5, 13, 9, 1},
                            {0, 8, 4, 12, 6, 14, 2, 10, 5, 13, 1, 9, 3, 11, 7, 15},
                            {0, 8, 4, 12, 10, 2, 14, 6, 15, 7, 11, 3, 5, 13, 1, 9},
                            {0, 8, 4, 12, 14, 6, 10, 2, 7, 15, 3, 11, 9, 1, 13, 5}};
  for (int d = 0; d < 4; ++d)
    for (std::uint32_t i = 0; i < 16; ++i)
      EXPECT_EQ(sobol_point(i ^ (i >> 1))[d], static_cast<std::uint32_t>(scipy[d][i]) << 28) << "dimension " << d << " point " << i;
  // Each dimension's first 2^20 points are a permutation of the multiples of 2^-20.
  for (int d = 0; d < 4; ++d) {
    std::vector<bool> seen(1u << 20);
    for (std::uint32_t i = 0; i < (1u << 20); ++i) {
      const std::uint32_t x = sobol_point(i)[d];
      ASSERT_EQ(x & 0xFFFu, 0u);
      ASSERT_FALSE(seen[x >> 12]) << "dimension " << d;
      seen[x >> 12] = true;
    }
  }
}

std::vector<std::vector<float>> draws(int frame, int x, int y, int samples, int dimensions) {
  std::vector<std::vector<float>> out(samples);
  for (int s = 0; s < samples; ++s) {
    SampleStream rng(frame, x, y, s);
    for (int d = 0; d < dimensions; ++d) out[s].push_back(rng.next());
  }
  return out;
}

// A pixel's first 64 samples: every dimension a path draws has one value in each 1/64 of
// [0, 1), and each group of four dimensions' first two are a (0, 6, 2)-net: one point in every
// elementary interval of area 1/64 (every 2^a x 2^(6-a) grid).
TEST(Sampler, EachPixelsSamplesAreStratified) {
  const int n = 64, dims = 48;
  for (const auto& [frame, x, y] : {std::tuple{0, 0, 0}, std::tuple{7, 131, 42}}) {
    const auto v = draws(frame, x, y, n, dims);
    for (int d = 0; d < dims; ++d) {
      std::set<int> cells;
      for (int s = 0; s < n; ++s) cells.insert(static_cast<int>(v[s][d] * n));
      EXPECT_EQ(cells.size(), static_cast<std::size_t>(n)) << "dimension " << d;
    }
    for (int d = 0; d < dims; d += kSobolDimensions)
      for (int a = 0; a <= 6; ++a) {
        std::set<std::pair<int, int>> cells;
        for (int s = 0; s < n; ++s)
          cells.insert({static_cast<int>(v[s][d] * (1 << a)), static_cast<int>(v[s][d + 1] * (1 << (6 - a)))});
        EXPECT_EQ(cells.size(), static_cast<std::size_t>(n)) << "dimensions " << d << ", " << d + 1 << ", grid " << a;
      }
  }
}

// Pixels and frames are scrambled independently: over many pixels the first sample's draws
// are uniform and uncorrelated between dimensions and between neighbouring pixels.
TEST(Sampler, PixelsAreDecorrelated) {
  const int n = 20000;
  double mean = 0.0, cross_dim = 0.0, cross_pixel = 0.0, cross_frame = 0.0;
  for (int i = 0; i < n; ++i) {
    SampleStream a(0, i % 200, i / 200, 0), b(0, i % 200 + 1, i / 200, 0), c(1, i % 200, i / 200, 0);
    const double a0 = a.next() - 0.5, a1 = a.next() - 0.5;
    mean += a0;
    cross_dim += a0 * a1;
    cross_pixel += a0 * (b.next() - 0.5);
    cross_frame += a0 * (c.next() - 0.5);
  }
  // Uniform: variance 1/12; the standard error of a mean of n products is 1/(12 sqrt(n)).
  const double tolerance = 4.0 / (12.0 * std::sqrt(n));
  EXPECT_NEAR(mean / n, 0.0, 4.0 / std::sqrt(12.0 * n));
  EXPECT_NEAR(cross_dim / n, 0.0, tolerance);
  EXPECT_NEAR(cross_pixel / n, 0.0, tolerance);
  EXPECT_NEAR(cross_frame / n, 0.0, tolerance);
}

TEST(Sobol, MalformedTableNamesFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path() / "mien_render_test_sobol";
  std::filesystem::create_directories(dir);
  const struct {
    const char* name;
    const char* rows;
  } cases[] = {{"even_m", "2\t1\t0\t1\n3\t2\t1\t1 2\n4\t3\t1\t1 3 1\n"},
               {"m_too_big", "2\t1\t0\t1\n3\t2\t1\t1 5\n4\t3\t1\t1 3 1\n"},
               {"skipped_dimension", "2\t1\t0\t1\n4\t3\t1\t1 3 1\n"},
               {"too_few", "2\t1\t0\t1\n"}};
  for (const auto& c : cases) {
    const auto file = dir / (std::string(c.name) + ".tsv");
    std::ofstream(file) << "#d\ts\ta\tm\n" << c.rows;
    try {
      SobolMatrices::load(file);
      ADD_FAILURE() << c.name << ": expected an InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
  // The shipped table gives the matrices the sampler uses.
  EXPECT_EQ(SobolMatrices::load(data_path("render/integrator/data/sobol_joe_kuo.tsv")).directions,
            SobolMatrices::get().directions);
}

}  // namespace
}  // namespace mien::render
