#pragma once
// Text -> five emotion weights (sum 1) and an intensity in [0, 1] (paper sec. 3.3).
// Chinese: per-emotion log-likelihood ratios of Hanzi unigrams and bigrams learned from
// CLUEmotion (anim/emotion/data/zh_emotion_lexicon.tsv, mien_emotion_train). English: a small
// hand-made lexicon (anim/emotion/data/en_emotion_lexicon.tsv). Negators, intensifiers and
// Chinese degree words: anim/emotion/data/emotion_modifiers.tsv (hand-made).
// Method and measured accuracy: docs/emotion.md.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "anim/base/emotion.h"
#include "anim/text/english.h"

namespace mien::anim {

// The analysis of one clause of a line (text up to and with a run of clause punctuation).
struct ClauseEmotion {
  std::size_t begin = 0, end = 0;  // code points [begin, end) of the line
  EmotionWeights weights{};        // sums to 1
  double neutral = 1;              // [0, 1]: the share of no emotion (no evidence: 1)
  double intensity = 0;            // [0, 1]
  double weight = 1;               // its weight in the line's evidence (contrast)
  std::array<double, kEmotionCount> evidence{};
  std::array<double, kEmotionCount> zh_evidence{};  // the Chinese lexicon's part of it
  double zh_cues = 0;                                // Chinese lexicon features found
  // The trained classifier's features found, and their weights summed.
  double classifier_cues = 0;
  std::array<double, kEmotionCount> classifier_sum{};
};

struct EmotionAnalysis {
  EmotionWeights weights{};  // sums to 1
  // The share of no emotion, from how little the evidence favours one emotion (docs/emotion.md):
  // the face shows (1 - neutral) of the emotion, through the intensity.
  double neutral = 1;
  double intensity = 0;  // [0, 1], already scaled by (1 - neutral)
  // Raw per-emotion evidence (clause evidence summed with the clauses' weights).
  std::array<double, kEmotionCount> evidence{};
  std::vector<ClauseEmotion> clauses;  // in order, covering the line
  // The emotion with the largest weight, or nullopt ("neutral") when the neutral share is at
  // least 0.5 or the two largest weights tie.
  std::optional<Emotion> dominant() const;
};

struct AnalyzerParams {
  double alpha = 0.5;   // additive smoothing of the Chinese feature counts
  double tau = 0.3;     // per-feature log-ratio soft threshold: weak cues count for nothing
  double beta = 0.6;    // softmax scale from evidence to weights
  double e0 = 8.0;      // evidence at which the lexical part of intensity reaches 1 - 1/e
  double english_scale = 2.5;  // evidence per unit of English lexicon weight (and symbol weight)
  // Neutral share = exp(-(max(0, spread - min(Chinese spread, zh_noise * sqrt(Chinese cues)))
  //                      + emphasis_evidence * boost) / neutral_scale),
  // spread being the evidence's max - mean, boost the intensity boost. Set by hand on the
  // examples of docs/emotion.md: the Chinese lexicon's cues do not cancel on neutral text, so
  // part of their spread is noise; one clear English cue (spread 2) leaves a neutral share of
  // 0.26, a negated one ("not happy", spread 1.1) 0.48, the paper's happy line 0.05.
  double neutral_scale = 1.5;
  double zh_noise = 0.3;
  double emphasis_evidence = 3.0;
  // A clause with a contrast word (但是, but) weighs this much in the line, the clauses before it
  // before_contrast: the point of "A, but B" is B.
  double contrast = 2.0;
  double before_contrast = 0.5;
  // With the classifier, the Chinese lexicon's evidence still adds this share of itself to the
  // weights: the classifier has few examples of some words (生气: most of CLUE's anger is disgust).
  double lexicon_share = 1.0;  // both are log-odds of the same train split: equal footing
  // Hanzi after a Chinese negator (不, 没, ...) whose cues are negated: a verb phrase's length.
  int zh_negation_scope = 4;
};

class EmotionAnalyzer {
 public:
  // Throws InputError naming the file and line when a lexicon or the modifier file is malformed.
  static EmotionAnalyzer load(const std::filesystem::path& zh_tsv,
                              const std::filesystem::path& en_tsv,
                              const std::filesystem::path& modifiers_tsv,
                              // empty: the committed anim/emotion/data/emotion_symbols.tsv
                              const std::filesystem::path& symbols_tsv = {},
                              // empty: no classifier, the Chinese lexicon scores Chinese text
                              const std::filesystem::path& classifier_tsv = {});
  // The committed lexicons and the trained classifier under data_path("anim/emotion/data/").
  static EmotionAnalyzer load_default();
  // The committed files without the classifier: the lexicon sum (the measured baseline).
  static EmotionAnalyzer load_default_lexicon();

  // Throws InputError(file, line, "invalid UTF-8 at byte N") on invalid UTF-8; characters that
  // are neither Hanzi nor Latin are ignored (segmentation validates them).
  EmotionAnalysis analyze(std::string_view utf8, const std::string& file = "<text>",
                          int line = 0) const;

  AnalyzerParams params;

  // A line's clauses (code points [begin, end)) with their weights in the line (contrast).
  std::vector<ClauseEmotion> split_clauses(std::u32string_view text) const;
  // The classifier's features of one clause (docs/emotion.md, "Classifier"): its character
  // n-grams of 1 to 3 code points between the clause marks "^" and "$" that hold a Hanzi (English
  // is the English lexicon's), keyed "g:<n-gram>", and
  // again as "n:<n-gram>" for those starting within the Chinese negation scope.
  std::vector<std::string> clause_features(std::u32string_view clause) const;
  bool has_classifier() const { return !classifier_.empty(); }

 private:
  struct ZhEntry {
    std::array<double, kEmotionCount> count{};
    double total = 0;
  };
  std::unordered_map<std::string, ZhEntry> zh_;
  std::array<double, kEmotionCount> zh_tokens_{};  // feature tokens per emotion in training
  double zh_vocab_ = 1;
  std::unordered_map<std::string, std::array<double, kEmotionCount>> en_;
  // zh_emotion_classifier.tsv: feature key -> per-emotion weights, and the biases.
  std::unordered_map<std::string, std::array<double, kEmotionCount>> classifier_;
  std::array<double, kEmotionCount> classifier_bias_{};
  void load_classifier(const std::filesystem::path& tsv);
  // Chinese positions within zh_negation_scope Hanzi after a negator, in the clause.
  std::vector<bool> negation_scope(std::u32string_view clause) const;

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
  void load_symbols(const std::filesystem::path& tsv);
  // One clause's evidence and intensity boost.
  void score_clause(std::u32string_view clause, std::array<double, kEmotionCount>& evidence,
                    std::array<double, kEmotionCount>& zh_evidence, double& zh_cues,
                    std::array<double, kEmotionCount>& classifier_sum, double& classifier_cues, double& boost) const;
  // Weights, neutral share and intensity from evidence (and its Chinese part) and boost. With
  // the classifier's logits (biases included), they replace the Chinese part in the weights.
  void finish(const std::array<double, kEmotionCount>& evidence, const std::array<double, kEmotionCount>& zh_evidence,
              double zh_cues, double boost, const std::optional<std::array<double, kEmotionCount>>& classifier_logits,
              EmotionWeights& weights, double& neutral, double& intensity) const;
  // The classifier's logits for `cues` features whose weights sum to `sum`; none without cues.
  std::optional<std::array<double, kEmotionCount>> classifier_logits(const std::array<double, kEmotionCount>& sum,
                                                                      double cues) const;
  bool is_negator(const std::string& w) const;
  std::unordered_set<std::string> negators_;
  std::vector<std::string> negator_suffixes_;
  std::unordered_map<std::string, Intensifier> intensifiers_;
  std::vector<DegreeWord> zh_degree_;  // in file order
  std::u32string zh_negators_;          // single Hanzi
  std::vector<std::u32string> contrast_words_;     // Hanzi or lower-case English words
  std::vector<std::u32string> rhetorical_words_;   // Hanzi or lower-case English phrases
  // emotion_symbols.tsv: emoji, emoticons, punctuation runs -> weights; "__rhetorical__" row.
  std::vector<std::pair<std::u32string, std::array<double, kEmotionCount>>> symbols_;
  EnglishAbbreviations abbreviations_;  // the text stage's table: periods that end no clause
  std::array<double, kEmotionCount> rhetorical_{};
};

}  // namespace mien::anim
