#pragma once
// The numbered-pinyin syllable the text stage writes and the speech stage speaks: lower-case
// letters (ü may be written "v" or "ü"), then a tone digit 1-5, which may be left out for the
// neutral tone ("hao3", "lv4", "nve4", "le5", "le"). Both stages check against this one
// definition, so a reading the text stage produces is never rejected by the speech stage.
#include <string_view>

namespace mien::anim {

inline bool is_numbered_pinyin_syllable(std::string_view token) {
  std::size_t i = 0;
  while (i < token.size()) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 'a' && c <= 'z') { ++i; continue; }
    if (token.substr(i, 2) == "\xC3\xBC") { i += 2; continue; }  // ü
    break;
  }
  if (i == 0) return false;
  if (i == token.size()) return true;                                   // neutral tone, unnumbered
  return i + 1 == token.size() && token[i] >= '1' && token[i] <= '5';  // tone digit last
}

}  // namespace mien::anim
