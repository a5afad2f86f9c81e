#pragma once
// Reads the CPP polyphone dev data (dev.sent / dev.lb): each sentence with the annotated
// character wrapped in U+2581 on both sides, and its label.
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "anim/text/utf8.h"

namespace mien::anim::cpp_data {

struct Example {
  std::u32string sentence;  // markers removed
  std::size_t index = 0;    // position of the annotated character
  std::string label;        // e.g. "le5"
};

inline std::vector<Example> read(const std::string& sent_path, const std::string& lb_path) {
  std::ifstream s(sent_path), l(lb_path);
  if (!s || !l) throw std::runtime_error("cannot read " + sent_path + " / " + lb_path);
  std::vector<Example> out;
  std::string sent, lb;
  int line = 0;
  while (std::getline(s, sent)) {
    ++line;
    if (!std::getline(l, lb)) throw std::runtime_error(lb_path + ": fewer lines than " + sent_path);
    const std::u32string raw = decode_utf8(sent, sent_path, line);
    const auto a = raw.find(U'\u2581');
    const auto b = a == raw.npos ? raw.npos : raw.find(U'\u2581', a + 1);
    if (b != a + 2) throw std::runtime_error(sent_path + ":" + std::to_string(line) + ": bad markers");
    Example e;
    e.sentence = raw.substr(0, a) + raw.substr(a + 1, 1) + raw.substr(b + 1);
    e.index = a;
    while (!lb.empty() && (lb.back() == '\r' || lb.back() == ' ')) lb.pop_back();
    // CPP writes ü as "u:" ("nu:3"); Mien's numbered pinyin writes it "v", as the dictionary does.
    for (std::size_t i = 0; i < lb.size(); ++i) {
      const bool umlaut = lb.compare(i, 2, "u:") == 0;
      e.label += umlaut ? 'v' : lb[i];
      i += umlaut ? 1 : 0;
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace mien::anim::cpp_data
