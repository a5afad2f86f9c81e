#include "anim/speech/speech.h"

#include <algorithm>
#include <cmath>

namespace mien::anim {
namespace {

double rms_at(const Utterance& audio, double t, double window) {
  if (audio.sample_rate <= 0 || audio.samples.empty()) return 0.0;
  const double rate = audio.sample_rate;
  const auto n = static_cast<long long>(audio.samples.size());
  const long long first = std::max(0LL, std::llround((t - window / 2) * rate));
  const long long last = std::min(n, std::llround((t + window / 2) * rate));
  if (last <= first) return 0.0;
  double sum = 0.0;
  for (long long i = first; i < last; ++i) {
    const double x = audio.samples[static_cast<std::size_t>(i)] / 32768.0;
    sum += x * x;
  }
  // Divide by the full window so the audio's edges fade rather than jump.
  return std::sqrt(sum / (window * rate));
}

double peak_rms(const Utterance& audio, double window) {
  if (audio.sample_rate <= 0) return 0.0;
  const double duration = static_cast<double>(audio.samples.size()) / audio.sample_rate;
  double peak = 0.0;
  for (double t = 0.0; t <= duration; t += 0.005) peak = std::max(peak, rms_at(audio, t, window));
  return peak;
}

}  // namespace

double normalised_rms(const Utterance& audio, double t, double window) {
  const double peak = peak_rms(audio, window);
  return peak > 0.0 ? std::clamp(rms_at(audio, t, window) / peak, 0.0, 1.0) : 0.0;
}

std::vector<double> amplitude_envelope(const Utterance& audio, double fps, int frame_count,
                                       const EnvelopeSettings& settings) {
  std::vector<double> w(static_cast<std::size_t>(std::max(frame_count, 0)), 0.0);
  if (!(fps > 0.0) || w.empty()) return w;
  const double window = std::max(settings.window, 1.0 / fps);
  const double peak = peak_rms(audio, window);
  if (peak <= 0.0) return w;
  const double dt = 1.0 / fps;
  const double a_up = settings.attack > 0 ? 1.0 - std::exp(-dt / settings.attack) : 1.0;
  const double a_down = settings.release > 0 ? 1.0 - std::exp(-dt / settings.release) : 1.0;
  double y = 0.0;
  for (std::size_t f = 0; f < w.size(); ++f) {
    const double x = std::clamp(rms_at(audio, f * dt, window) / peak, 0.0, 1.0);
    y += (x > y ? a_up : a_down) * (x - y);
    w[f] = std::clamp(y, 0.0, 1.0);
  }
  return w;
}

}  // namespace mien::anim
