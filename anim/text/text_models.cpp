#include "anim/text/text_models.h"

#include "base/data_path.h"

namespace mien::anim {

TextModels TextModels::load_default() {
  return {Lexicon::load(), PolyphoneModel::load(data_path("anim/text/data/polyphone_weights.tsv")),
          FinalParticles::load(data_path("anim/text/data/sentence_final_particles.tsv")),
          ContextReadings::load(data_path("anim/text/data/context_readings.tsv")),
          NeutralToneWords::load(data_path("anim/text/data/neutral_tone_words.tsv")),
          load_measure_words(data_path("anim/text/data/measure_words.tsv")),
          EnglishAbbreviations::load(data_path("anim/text/data/english_abbreviations.tsv")),
          AcronymWords::load(data_path("anim/text/data/acronym_words.tsv"))};
}

}  // namespace mien::anim
