#pragma once
// The text stage's method data, loaded once per test process and passed in like the executable does.
#include "anim/text/text_models.h"

#include <string>
#include <string_view>

inline const mien::anim::TextModels& text_models() {
  static const mien::anim::TextModels models = mien::anim::TextModels::load_default();
  return models;
}

// The polyphone model's reading of text[i] (a Hanzi) from its features in `text`, without the
// particle and context rules that lexical_readings applies first.
inline std::string polyphone_model_reading(std::u32string_view text, std::size_t i) {
  const auto& m = text_models();
  const auto words = m.lexicon.segment(text);
  for (std::size_t w = 0; w < words.size(); ++w)
    if (words[w].start <= i && i < words[w].start + words[w].length)
      return m.polyphones.reading(text[i], mien::anim::PolyphoneModel::features(m.lexicon, text, words, w, i));
  return {};
}
