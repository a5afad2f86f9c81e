#pragma once
// Text -> five emotion weights (sum 1) and an intensity in [0, 1] (paper sec. 3.3).
// Chinese: per-emotion log-likelihood ratios of Hanzi unigrams and bigrams learned from
// CLUEmotion (anim/emotion/data/zh_emotion_lexicon.tsv, mien_emotion_train). English: a small
// hand-made lexicon (anim/emotion/data/en_emotion_lexicon.tsv). Negators, intensifiers and
// Chinese degree words: anim/emotion/data/emotion_modifiers.tsv (hand-made).
// Method and measured accuracy: docs/emotion.md.
#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "anim/base/emotion.h"

namespace mien::anim {

struct EmotionAnalysis {
  EmotionWeights weights{};  // sums to 1
  double intensity = 0;      // [0, 1]
  // Raw per-emotion evidence (sum of clipped log-likelihood ratios, English lexicon hits).
  std::array<double, kEmotionCount> evidence{};
  Emotion dominant() const;  // argmax of weights (first on ties)
};

struct AnalyzerParams {
  double alpha = 0.5;   // additive smoothing of the Chinese feature counts
  double tau = 0.3;     // per-feature log-ratio soft threshold: weak cues count for nothing
  double beta = 0.6;    // softmax scale from evidence to weights
  double e0 = 8.0;      // evidence at which the lexical part of intensity reaches 1 - 1/e
  double english_scale = 2.5;  // evidence per unit of English lexicon weight
};

class EmotionAnalyzer {
 public:
  // Throws InputError naming the file and line when a lexicon or the modifier file is malformed.
  static EmotionAnalyzer load(const std::filesystem::path& zh_tsv,
                              const std::filesystem::path& en_tsv,
                              const std::filesystem::path& modifiers_tsv);
  // The committed lexicons under data_path("anim/emotion/data/"), loaded once.
  static const EmotionAnalyzer& shared();

  // Throws InputError(file, line, "invalid UTF-8 at byte N") on invalid UTF-8; characters that
  // are neither Hanzi nor Latin are ignored (segmentation validates them).
  EmotionAnalysis analyze(std::string_view utf8, const std::string& file = "<text>",
                          int line = 0) const;

  AnalyzerParams params;

 private:
  struct ZhEntry {
    std::array<double, kEmotionCount> count{};
    double total = 0;
  };
  std::unordered_map<std::string, ZhEntry> zh_;
  std::array<double, kEmotionCount> zh_tokens_{};  // feature tokens per emotion in training
  double zh_vocab_ = 1;
  std::unordered_map<std::string, std::array<double, kEmotionCount>> en_;

  // emotion_modifiers.tsv
  struct Intensifier {
    double scale = 1;  // multiplies the next English lexicon word
    double boost = 0;  // added to the intensity
  };
  struct DegreeWord {
    std::u32string word;
    double boost = 0;
  };
  void load_modifiers(const std::filesystem::path& tsv);
  bool is_negator(const std::string& w) const;
  std::unordered_set<std::string> negators_;
  std::vector<std::string> negator_suffixes_;
  std::unordered_map<std::string, Intensifier> intensifiers_;
  std::vector<DegreeWord> zh_degree_;  // in file order
};

}  // namespace mien::anim
