#pragma once
// Hanzi -> numbered pinyin ("wan3", "lv4", neutral tone "le5").
// Dictionary readings come from a table generated at build time from the installed go-pinyin
// package (see anim/text/CMakeLists.txt); polyphonic characters are disambiguated from their
// context with the linear model of anim/text/data/polyphone_weights.tsv (docs/text.md).
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "anim/text/words.h"

namespace mien::anim {

struct TextModels;  // text_models.h
class PolyphoneModel;

// CJK ideographs the table may hold: U+3007, U+3400-4DBF, U+4E00-9FFF, U+F900-FAFF,
// U+20000-323AF.
bool is_hanzi(char32_t c);

// All dictionary readings of `c`, most common first; empty when the table has none.
std::vector<std::string> dictionary_readings(char32_t c);
// True when lexical_readings gives `c` a reading (the dictionary or the polyphone table has it).
bool has_reading(const PolyphoneModel& polyphones, char32_t c);

// The written initial of a numbered syllable ("zhang3" -> "zh", "an4" -> "", "yi1" -> "y") and
// the rest, its final with the tone digit ("ang3").
struct InitialFinal {
  std::string initial, final_part;
};
InitialFinal initial_and_final(std::string_view syllable);

// Tone digit 1-5 of a numbered syllable ("hao3" -> 3), 0 when it ends in no digit.
int tone_of(std::string_view syllable);

// Per-polyphone linear model (a multinomial logistic regression) over the context of the
// character: its neighbouring characters, the words the lexicon segments around it and the
// lexicon's three phrase readings (Terra, Luna, pinyin-pro). Trained by mien_polyphone_train on
// the CPP dev data's train split; weights in anim/text/data/polyphone_weights.tsv (schema in
// docs/text.md).
class PolyphoneModel {
 public:
  // Loads weights in the schema of docs/text.md; throws InputError when malformed.
  static PolyphoneModel load(const std::filesystem::path& tsv);
  // Features of text[i], a character of words[word_index] (Lexicon::segment of `text`), in the
  // spelling of the weights file's "feature" column.
  static std::vector<std::string> features(const Lexicon& lexicon, std::u32string_view text,
                                           const std::vector<Word>& words, std::size_t word_index,
                                           std::size_t i);
  // The reading of `c` whose weights over `features` sum highest (ties: the earlier reading of
  // the file, the more frequent in training); "" when the model does not know `c`.
  std::string reading(char32_t c, const std::vector<std::string>& features) const;
  // True when the model has weights for `c`.
  bool knows(char32_t c) const { return chars_.count(c) != 0; }
  // Adds `weight` to (c, feature, reading); a reading new to `c` becomes its last one. load
  // builds the model this way, and so does the trainer.
  void add_weight(char32_t c, const std::string& feature, const std::string& reading, double weight);

 private:
  struct CharWeights {
    std::vector<std::string> readings;
    std::unordered_map<std::string, std::vector<double>> by_feature;  // one weight per reading
  };
  std::unordered_map<char32_t, CharWeights> chars_;
};

// Sentence-final modal particles (啊 吧 呢 吗 呀 啦 嘛 哦 哈 了): at the end of a clause they take
// the neutral tone. Table anim/text/data/sentence_final_particles.tsv, schema in docs/text.md.
class FinalParticles {
 public:
  // Throws InputError(file, line, ...) when the table is malformed.
  static FinalParticles load(const std::filesystem::path& tsv);

  // The neutral-tone reading of text[i], which the caller knows ends a clause, when it is a
  // particle there: it must follow a Hanzi (a lone "啊！" is an interjection) that is not in the
  // row's not_after list (酒吧 is a bar, 受不了 is liao3). Empty when the rule does not apply.
  std::string clause_final_reading(std::u32string_view text, std::size_t i) const;

 private:
  struct Row {
    std::string reading;
    std::u32string not_after;
  };
  std::unordered_map<char32_t, Row> rows_;
};

// Grammatical context rules for readings that a word's neighbours decide (得 de5 before a degree
// adverb, 长 chang2 after one, ...). Hand-made table anim/text/data/context_readings.tsv, schema
// in docs/text.md.
class ContextReadings {
 public:
  // Throws InputError(file, line, ...) when the table is malformed.
  static ContextReadings load(const std::filesystem::path& tsv);

  // The reading of the first row for text[i] whose left and right contexts both match, or "".
  std::string reading(std::u32string_view text, std::size_t i) const;

 private:
  struct Row {
    std::vector<std::u32string> left, right;  // empty: any context
    std::string reading;
  };
  std::unordered_map<char32_t, std::vector<Row>> rows_;
};

// Lexical reading of every character of a line (citation tones; "" for a character that is not
// Hanzi or has no reading), in this order of precedence (docs/text.md, "Hanzi -> pinyin"):
// the neutral-tone particle reading when text[i] ends a clause (ends_clause in segment.h); the
// grammatical context rules of anim/text/data/context_readings.tsv; the polyphone model's
// reading; for a character it does not know, the phrase reading of the word that holds text[i]
// (Lexicon::segment), then the first dictionary reading.
std::vector<std::string> lexical_readings(const TextModels& models, std::u32string_view text);
// The same with the line's words already known (models.lexicon.segment(text)).
std::vector<std::string> lexical_readings(const TextModels& models, std::u32string_view text,
                                          const std::vector<Word>& words);

// lexical_readings of `hanzi`; the end of `hanzi` counts as the end of a clause.
std::vector<std::string> to_pinyin(const TextModels& models, std::u32string_view hanzi);
// UTF-8 convenience: "晚上好" -> "wan3 shang4 hao3", read with lexical_readings. Throws
// InputError("<text>", 0, ...) on invalid UTF-8; non-Hanzi characters are skipped.
std::string to_pinyin_string(const TextModels& models, std::string_view utf8);

// Fixed split of the CPP dev data by 0-based line index: 90 % train (index % 10 in 0..8), 10 %
// held-out test (index % 10 == 9).
enum class CppSplit { train, test };
inline CppSplit cpp_split(std::size_t line_index) { return line_index % 10 == 9 ? CppSplit::test : CppSplit::train; }

}  // namespace mien::anim
