#pragma once
// The five basic emotions the paper analyses text into (sec. 3.3), in the paper's order.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace mien::anim {

enum class Emotion : std::size_t { happiness, anger, sadness, fear, surprise };
inline constexpr std::size_t kEmotionCount = 5;
inline constexpr std::array<std::string_view, kEmotionCount> kEmotionNames = {
    "happiness", "anger", "sadness", "fear", "surprise"};

// Weights of the five emotions; every producer normalises them to sum to 1.
using EmotionWeights = std::array<double, kEmotionCount>;

inline std::optional<Emotion> emotion_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kEmotionCount; ++i)
    if (kEmotionNames[i] == name) return static_cast<Emotion>(i);
  return std::nullopt;
}

}  // namespace mien::anim
