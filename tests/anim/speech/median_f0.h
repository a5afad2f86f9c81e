#pragma once
// A simple pitch measure for the voice tests (docs/speech.md, "Voices").
#include "anim/speech/speech.h"

#include <algorithm>
#include <numeric>
#include <vector>

namespace mien::test {

// The median fundamental frequency of the voiced 40 ms frames (10 ms hop) of an utterance from
// `from` to `to` seconds, by autocorrelation: a frame louder than a tenth of the loudest is
// voiced where its normalised autocorrelation peaks above 0.5 at a lag of 60-500 Hz.
inline double median_f0(const anim::Utterance& u, double from = 0, double to = 1e30) {
  const int rate = u.sample_rate, n = rate / 25, hop = rate / 100, low = rate / 500, high = rate / 60;
  std::vector<std::vector<double>> frames;
  double loudest = 0;
  const auto last = std::min(u.samples.size(), static_cast<std::size_t>(std::max(0.0, std::min(to, 1e9)) * rate));
  for (std::size_t at = static_cast<std::size_t>(from * rate); at + n <= last; at += hop) {
    std::vector<double> x(u.samples.begin() + at, u.samples.begin() + at + n);
    const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
    for (double& v : x) v -= mean;
    loudest = std::max(loudest, std::inner_product(x.begin(), x.end(), x.begin(), 0.0));
    frames.push_back(std::move(x));
  }
  std::vector<double> f0;
  for (const std::vector<double>& x : frames) {
    const double energy = std::inner_product(x.begin(), x.end(), x.begin(), 0.0);
    if (energy < 0.01 * loudest) continue;  // a tenth of the loudest RMS
    int best = 0;
    double peak = 0.5;
    for (int lag = low; lag <= high; ++lag) {
      const double r = std::inner_product(x.begin() + lag, x.end(), x.begin(), 0.0) / energy;
      if (r > peak) peak = r, best = lag;
    }
    if (best > 0) f0.push_back(static_cast<double>(rate) / best);
  }
  if (f0.empty()) return 0.0;
  std::nth_element(f0.begin(), f0.begin() + static_cast<std::ptrdiff_t>(f0.size() / 2), f0.end());
  return f0[f0.size() / 2];
}

}  // namespace mien::test
