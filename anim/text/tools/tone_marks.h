#pragma once
// Pinyin written with tone marks -> numbered pinyin, for the build-time generators of
// anim/text/tools (go-pinyin's character table, pinyin-pro's phrase readings): shàng -> shang4,
// lǜ -> lv4, a syllable without a mark -> tone 5 (le -> le5), ê -> e.
#include <string>

namespace mien::anim::tone_marks {

// UTF-8 -> code points (the generators' input is well-formed UTF-8).
inline std::u32string decode(const std::string& s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int len = b < 0x80 ? 1 : (b & 0xE0) == 0xC0 ? 2 : (b & 0xF0) == 0xE0 ? 3 : 4;
    char32_t cp = len == 1 ? b : len == 2 ? (b & 0x1F) : len == 3 ? (b & 0x0F) : (b & 0x07);
    for (int k = 1; k < len && i + k < s.size(); ++k)
      cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    out.push_back(cp);
    i += static_cast<std::size_t>(len);
  }
  return out;
}

// Returns the numbered form or "" when a character is not understood.
inline std::string numbered(const std::u32string& marked) {
  static const std::u32string tone_vowels[] = {U"āáǎà", U"ēéěè", U"īíǐì", U"ōóǒò", U"ūúǔù",
                                               U"ǖǘǚǜ", U"ńňǹ", U"ḿ"};
  static const char base[] = {'a', 'e', 'i', 'o', 'u', 'v', 'n', 'm'};
  std::string out;
  int tone = 5;
  for (char32_t c : marked) {
    if (c < 0x80) {
      out.push_back(static_cast<char>(c));
      continue;
    }
    if (c == U'ü') { out.push_back('v'); continue; }
    if (c == U'ê') { out.push_back('e'); continue; }
    if (c == U'ế') { out.push_back('e'); tone = 2; continue; }
    if (c == U'ề') { out.push_back('e'); tone = 4; continue; }
    if (c == 0x0304) { tone = 1; continue; }  // combining macron
    if (c == 0x0301) { tone = 2; continue; }
    if (c == 0x030C) { tone = 3; continue; }
    if (c == 0x0300) { tone = 4; continue; }
    bool found = false;
    for (int v = 0; v < 8 && !found; ++v) {
      const auto pos = tone_vowels[v].find(c);
      if (pos == std::u32string::npos) continue;
      out.push_back(base[v]);
      if (v == 6) tone = pos == 0 ? 2 : pos == 1 ? 3 : 4;
      else if (v == 7) tone = 2;
      else tone = static_cast<int>(pos) + 1;
      found = true;
    }
    if (!found) return "";
  }
  return out + std::to_string(tone);
}


}  // namespace mien::anim::tone_marks
