#pragma once
// The text stage's method data (docs/text.md): the word lexicon, the polyphone context model and
// the hand-made reading tables. Loaded once by whoever runs the stage (the executable, a test,
// a tool) and passed by reference to segment_line and the pinyin functions; nothing in the
// stage loads data behind its callers' backs.
#include "anim/text/english.h"
#include "anim/text/pinyin.h"
#include "anim/text/segment.h"
#include "anim/text/spoken.h"
#include "anim/text/words.h"

namespace mien::anim {

struct TextModels {
  Lexicon lexicon;
  PolyphoneModel polyphones;
  FinalParticles final_particles;
  ContextReadings context_readings;
  NeutralToneWords neutral_tone_words;
  std::u32string measure_words;  // load_measure_words (segment.h)
  EnglishAbbreviations english_abbreviations;  // English lines (english.h)
  AcronymWords acronym_words;                  // Latin words in Chinese lines (english.h)

  // The generated lexicon and the committed tables under data_path("anim/text/data/"); throws
  // InputError naming a malformed table.
  static TextModels load_default();
};

}  // namespace mien::anim
