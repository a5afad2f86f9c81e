#include "anim/emotion/softmax_regression.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>
#include <stdexcept>

namespace mien::anim {

std::array<double, kEmotionCount> SoftmaxModel::scores(const std::vector<std::pair<std::size_t, double>>& features) const {
  std::array<double, kEmotionCount> z = bias;
  for (const auto& [f, v] : features)
    for (std::size_t c = 0; c < kEmotionCount; ++c) z[c] += v * weights[f][c];
  return z;
}

namespace {

constexpr std::size_t K = kEmotionCount;

// Parameters: feature_count rows of K weights, then the K biases.
double objective(const std::vector<SparseExample>& examples, std::size_t feature_count, double l2,
                 const std::vector<double>& w, std::vector<double>& grad) {
  std::fill(grad.begin(), grad.end(), 0.0);
  const double n = static_cast<double>(examples.size());
  double loss = 0;
  const double* bias = w.data() + feature_count * K;
  for (const SparseExample& ex : examples) {
    std::array<double, K> z{};
    for (std::size_t c = 0; c < K; ++c) z[c] = bias[c];
    for (const auto& [f, v] : ex.features)
      for (std::size_t c = 0; c < K; ++c) z[c] += v * w[f * K + c];
    const double mx = *std::max_element(z.begin(), z.end());
    double sum = 0;
    for (double& x : z) sum += x = std::exp(x - mx);
    loss -= std::log(z[ex.label] / sum);
    for (std::size_t c = 0; c < K; ++c) {
      const double d = (z[c] / sum - (c == ex.label ? 1.0 : 0.0)) / n;
      grad[feature_count * K + c] += d;
      for (const auto& [f, v] : ex.features) grad[f * K + c] += d * v;
    }
  }
  loss /= n;
  for (std::size_t i = 0; i < feature_count * K; ++i) {
    loss += 0.5 * l2 * w[i] * w[i];
    grad[i] += l2 * w[i];
  }
  return loss;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  return std::inner_product(a.begin(), a.end(), b.begin(), 0.0);
}

}  // namespace

SoftmaxModel train_softmax(const std::vector<SparseExample>& examples, std::size_t feature_count,
                           const SoftmaxTraining& settings) {
  if (examples.empty()) throw std::invalid_argument("train_softmax: no examples");
  for (const SparseExample& ex : examples) {
    if (ex.label >= K) throw std::invalid_argument("train_softmax: label out of range");
    for (const auto& [f, v] : ex.features)
      if (f >= feature_count) throw std::invalid_argument("train_softmax: feature index out of range");
  }
  const std::size_t dim = feature_count * K + K;
  std::vector<double> w(dim, 0.0), g(dim), w_new(dim), g_new(dim), dir(dim);
  double f = objective(examples, feature_count, settings.l2, w, g);
  std::deque<std::pair<std::vector<double>, std::vector<double>>> pairs;  // (s, y), newest last
  for (int it = 0; it < settings.max_iterations; ++it) {
    // Two-loop recursion: dir = -H g.
    dir = g;
    std::vector<double> alpha(pairs.size());
    for (std::size_t k = pairs.size(); k-- > 0;) {
      const auto& [s, y] = pairs[k];
      alpha[k] = dot(s, dir) / dot(y, s);
      for (std::size_t i = 0; i < dim; ++i) dir[i] -= alpha[k] * y[i];
    }
    if (!pairs.empty()) {
      const auto& [s, y] = pairs.back();
      const double gamma = dot(s, y) / dot(y, y);
      for (double& d : dir) d *= gamma;
    }
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto& [s, y] = pairs[k];
      const double beta = dot(y, dir) / dot(y, s);
      for (std::size_t i = 0; i < dim; ++i) dir[i] += (alpha[k] - beta) * s[i];
    }
    for (double& d : dir) d = -d;
    double slope = dot(g, dir);
    if (slope >= 0) {  // not a descent direction: restart from the gradient
      pairs.clear();
      for (std::size_t i = 0; i < dim; ++i) dir[i] = -g[i];
      slope = -dot(g, g);
    }
    // Backtracking line search (Armijo); the first step of plain gradient descent is kept small.
    double step = pairs.empty() ? 1.0 / std::max(1.0, std::sqrt(-slope)) : 1.0;
    double f_new = f;
    bool moved = false;
    for (int tries = 0; tries < 40; ++tries, step *= 0.5) {
      for (std::size_t i = 0; i < dim; ++i) w_new[i] = w[i] + step * dir[i];
      f_new = objective(examples, feature_count, settings.l2, w_new, g_new);
      if (f_new <= f + 1e-4 * step * slope) {
        moved = true;
        break;
      }
    }
    if (!moved) break;
    std::vector<double> s(dim), y(dim);
    for (std::size_t i = 0; i < dim; ++i) s[i] = w_new[i] - w[i], y[i] = g_new[i] - g[i];
    if (dot(s, y) > 1e-12) {
      pairs.emplace_back(std::move(s), std::move(y));
      if (pairs.size() > static_cast<std::size_t>(settings.history)) pairs.pop_front();
    }
    const double improvement = f - f_new;
    w.swap(w_new), g.swap(g_new), f = f_new;
    if (improvement < settings.tolerance * std::max(1.0, std::abs(f))) break;
  }
  SoftmaxModel m;
  m.weights.resize(feature_count);
  for (std::size_t r = 0; r < feature_count; ++r)
    for (std::size_t c = 0; c < K; ++c) m.weights[r][c] = w[r * K + c];
  for (std::size_t c = 0; c < K; ++c) m.bias[c] = w[feature_count * K + c];
  return m;
}

}  // namespace mien::anim
