#pragma once
// Reads CLUEmotion jsonl ({"id", "content", "label"}) and maps its seven labels onto Mien's
// five emotions: like -> happiness, disgust -> anger (docs/emotion.md).
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "anim/base/emotion.h"

namespace mien::anim::clue_data {

struct Example {
  long id = 0;
  std::string content;
  Emotion label = Emotion::happiness;
};

inline std::optional<Emotion> map_label(const std::string& l) {
  if (l == "like") return Emotion::happiness;
  if (l == "disgust") return Emotion::anger;
  return emotion_from_name(l);
}

// Fixed split by id: id % 5 == 0 is held out for testing, the rest trains the lexicon.
inline bool is_test(long id) { return id % 5 == 0; }

inline std::vector<Example> read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<Example> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line);
    const auto e = map_label(j.at("label").get<std::string>());
    if (!e) throw std::runtime_error("unknown label in " + line);
    out.push_back({j.at("id").get<long>(), j.at("content").get<std::string>(), *e});
  }
  return out;
}

}  // namespace mien::anim::clue_data
