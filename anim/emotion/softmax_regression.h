#pragma once
// Multinomial logistic (softmax) regression over sparse features with an L2 penalty, fitted by
// L-BFGS: the trained emotion classifier's learner (docs/emotion.md, "Classifier").
// Deterministic: a fixed start (all zeros), a fixed order of the examples and of the sums.
#include <array>
#include <cstddef>
#include <vector>

#include "anim/base/emotion.h"

namespace mien::anim {

// One example: (feature index, value) pairs and its class.
struct SparseExample {
  std::vector<std::pair<std::size_t, double>> features;
  std::size_t label = 0;  // < kEmotionCount
};

struct SoftmaxModel {
  std::vector<std::array<double, kEmotionCount>> weights;  // one row per feature
  std::array<double, kEmotionCount> bias{};                // not penalised: the class priors
  std::array<double, kEmotionCount> scores(const std::vector<std::pair<std::size_t, double>>& features) const;
};

struct SoftmaxTraining {
  double l2 = 1e-4;         // lambda of (lambda / 2) |W|^2, added to the mean log-loss
  int max_iterations = 300;  // L-BFGS iterations
  int history = 10;          // L-BFGS correction pairs
  double tolerance = 1e-7;   // stop when the objective improves by less than this (relative)
};

// Fits weights for `feature_count` features minimising the mean cross-entropy plus the L2 term.
SoftmaxModel train_softmax(const std::vector<SparseExample>& examples, std::size_t feature_count,
                           const SoftmaxTraining& settings = {});

}  // namespace mien::anim
