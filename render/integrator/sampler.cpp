#include "render/integrator/sampler.h"

#include <sstream>
#include <string>

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/tsv.h"

namespace mien::render {

// Joe & Kuo's construction (the notes to new-joe-kuo-6.21201; Bratley & Fox 1988): with the
// primitive polynomial x^s + a_1 x^(s-1) + ... + a_(s-1) x + 1 and initial odd integers
// m_1..m_s (m_k < 2^k), v_k = m_k / 2^k for k <= s and
// v_k = a_1 v_(k-1) ^ ... ^ a_(s-1) v_(k-s+1) ^ v_(k-s) ^ (v_(k-s) / 2^s) after.
SobolMatrices SobolMatrices::load(const std::filesystem::path& file) {
  SobolMatrices m;
  for (int k = 0; k < 32; ++k) m.directions[0][k] = 1u << (31 - k);  // van der Corput
  int next = 1;
  read_tsv(file, "Sobol direction numbers", 4, [&](const std::vector<std::string>& f, int line) {
    const auto bad = [&](const std::string& what) { throw InputError(file.string(), line, what); };
    if (next >= kSobolDimensions) return;  // more rows than the sampler uses
    int d = 0, s = 0;
    unsigned a = 0;
    try {
      d = std::stoi(f[0]);
      s = std::stoi(f[1]);
      a = static_cast<unsigned>(std::stoul(f[2]));
    } catch (const std::exception&) {
      bad("d, s and a must be integers");
    }
    if (d != next + 1) bad("expected dimension " + std::to_string(next + 1));
    if (s < 1 || s > 31 || a >= (1u << (s - 1))) bad("degree s must be in [1, 31] and a < 2^(s-1)");
    std::istringstream ms(f[3]);
    std::array<std::uint32_t, 32>& v = m.directions[next];
    for (int k = 0; k < s; ++k) {
      unsigned long mk = 0;
      if (!(ms >> mk) || mk % 2 == 0 || mk >= (1ul << (k + 1))) bad("m needs s odd integers, m_k < 2^k");
      v[k] = static_cast<std::uint32_t>(mk) << (31 - k);
    }
    for (int k = s; k < 32; ++k) {
      std::uint32_t x = v[k - s] ^ (v[k - s] >> s);
      for (int i = 1; i < s; ++i)
        if ((a >> (s - 1 - i)) & 1u) x ^= v[k - i];
      v[k] = x;
    }
    ++next;
  });
  if (next < kSobolDimensions) throw InputError(file.string(), 0, "fewer Sobol dimensions than the sampler uses");
  return m;
}

const SobolMatrices& SobolMatrices::get() {
  static const SobolMatrices matrices = load(data_path("render/integrator/data/sobol_joe_kuo.tsv"));
  return matrices;
}

}  // namespace mien::render
