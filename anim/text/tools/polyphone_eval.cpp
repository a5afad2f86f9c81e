// Measures polyphone accuracy on the held-out test split (cpp_split) of the CPP dev data: first
// dictionary reading, the train split's majority reading per character, and the shipped reader
// (lexical_readings: particles, context rules, the polyphone model, phrase readings), the figure
// docs/text.md reports, with the committed or the given weights.
//   mien_polyphone_eval DEV.sent DEV.lb [WEIGHTS.tsv] [--errors test]
#include <cstdio>
#include <map>
#include <iostream>
#include <string>
#include <vector>

#include "base/data_path.h"
#include "anim/text/pinyin.h"
#include "anim/text/text_models.h"
#include "anim/text/tools/cpp_data.h"

using namespace mien;
using namespace mien::anim;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: mien_polyphone_eval dev.sent dev.lb [weights.tsv] [--errors test]\n";
    return 2;
  }
  std::string weights = data_path("anim/text/data/polyphone_weights.tsv").string();
  std::string errors_of;  // "test": print the shipped reader's mistakes on the held-out split
  for (int a = 3; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--errors" && a + 1 < argc) errors_of = argv[++a];
    else weights = s;
  }
  const auto data = cpp_data::read(argv[1], argv[2]);
  TextModels models = TextModels::load_default();
  models.polyphones = PolyphoneModel::load(weights);
  // The train split's most frequent reading of each character (ties: the first seen).
  std::map<char32_t, std::map<std::string, int>> counts;
  for (std::size_t i = 0; i < data.size(); ++i)
    if (cpp_split(i) == CppSplit::train) ++counts[data[i].sentence[data[i].index]][data[i].label];
  auto majority = [&](char32_t c) {
    std::string best;
    int n = 0;
    for (const auto& [r, k] : counts[c])
      if (k > n) best = r, n = k;
    return best;
  };
  {
    const CppSplit split = CppSplit::test;
    const std::string name = "test";
    std::size_t n = 0, first = 0, most = 0, shipped = 0;
    std::map<std::string, int> errors_by_char;
    for (std::size_t i = 0; i < data.size(); ++i) {
      if (cpp_split(i) != split) continue;
      const auto& e = data[i];
      const char32_t c = e.sentence[e.index];
      ++n;
      const auto d = dictionary_readings(c);
      if (!d.empty() && d.front() == e.label) ++first;
      std::string maj = majority(c);
      if (maj.empty() && !d.empty()) maj = d.front();
      if (maj == e.label) ++most;
      const std::string reading = lexical_readings(models, e.sentence)[e.index];
      if (reading == e.label) {
        ++shipped;
        continue;
      }
      ++errors_by_char[encode_utf8(c) + " " + reading + "->" + e.label];
      if (errors_of == name)
        std::printf("%s\t%s\t%s\t%s\n", encode_utf8(c).c_str(), reading.c_str(), e.label.c_str(),
                    encode_utf8(e.sentence).c_str());
    }
    std::printf("test (held-out) split: %zu examples\n", n);
    std::printf("  first dictionary reading (go-pinyin): %6.2f %%\n", 100.0 * first / n);
    std::printf("  majority reading per char (train):    %6.2f %%\n", 100.0 * most / n);
    std::printf("  shipped reader (%s): %6.2f %%\n", weights.c_str(), 100.0 * shipped / n);
    if (errors_of == name) {
      std::printf("  errors by character (read -> labelled):");
      for (const auto& [k, m] : errors_by_char) std::printf(" %s x%d", k.c_str(), m);
      std::printf("\n");
    }
  }
  return 0;
}
