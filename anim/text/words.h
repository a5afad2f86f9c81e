#pragma once
// Word segmentation of Hanzi text with a frequency dictionary, and the dictionary's phrase
// readings (docs/text.md, "Words"). The lexicon is generated at build time from the installed
// Debian packages python3-jieba (words, frequencies), rime-data-terra-pinyin and
// rime-data-luna-pinyin and the npm package @pinyin-pro/data (phrase readings); see
// anim/text/CMakeLists.txt.
#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace mien::anim {

// A word of a text: code points [start, start + length).
struct Word {
  std::size_t start = 0;
  std::size_t length = 0;
};

class Lexicon {
 public:
  // Parses the generated lexicon, which is compiled into the library.
  static Lexicon load();

  // Words of every maximal stretch of Hanzi in `text`, in order; other characters belong to no
  // word. Within a stretch the split maximises the product of the words' unigram probabilities
  // (a character missing from the dictionary counts as frequency 1), as jieba does without its
  // HMM for unknown words.
  std::vector<Word> segment(std::u32string_view text) const;

  // The dictionary's reading of character k of `word` ("" when the word has no phrase reading
  // or the phrase's readings disagree there).
  std::string phrase_reading(std::u32string_view word, std::size_t k) const;
  // Luna Pinyin's toneless reading of character k of `word` ("zhang"; "" as above).
  std::string toneless_reading(std::u32string_view word, std::size_t k) const;
  // pinyin-pro's mainland reading of character k of `word`, with tones ("" as above).
  std::string mainland_reading(std::u32string_view word, std::size_t k) const;

  bool contains(std::u32string_view word) const;
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    double log_probability = 0;  // log(frequency / total frequency)
    std::string_view readings;   // space-separated, "-" for an undetermined character
    std::string_view toneless;   // the same from Luna Pinyin, without tones
    std::string_view mainland;   // the same from pinyin-pro, with tones
  };
  const Entry* find(std::u32string_view word) const;

  std::unordered_map<std::string_view, Entry> entries_;  // UTF-8 word -> entry
  double log_unknown_ = 0;                               // log(1 / total frequency)
  std::size_t max_length_ = 1;                           // longest word, in code points
};

}  // namespace mien::anim
