// Builds anim/emotion/data/zh_emotion_lexicon.tsv from the TRAIN split (id % 5 != 0) of
// CLUEmotion valid.jsonl: per-emotion counts of Hanzi unigrams and bigrams, each counted once
// per post, kept when seen in at least MIN posts (default 3).
//   mien_emotion_train valid.jsonl OUT.tsv [MIN]
#include <iostream>
#include <string>
#include <vector>

#include "anim/emotion/tools/clue_data.h"
#include "anim/emotion/tools/zh_lexicon_counts.h"

using namespace mien::anim;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: mien_emotion_train valid.jsonl out.tsv [min_posts]\n";
    return 2;
  }
  const int min_posts = argc > 3 ? std::stoi(argv[3]) : 3;
  const auto data = clue_data::read(argv[1]);
  std::vector<const clue_data::Example*> train;
  for (const auto& ex : data)
    if (!clue_data::is_test(ex.id)) train.push_back(&ex);
  clue_data::write_zh_lexicon(train, min_posts, argv[1], argv[2]);
  std::cerr << "wrote " << argv[2] << "\n";
  return 0;
}
