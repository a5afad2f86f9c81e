// Build-time generator of the word lexicon (docs/text.md, "Words"): jieba's dictionary (Debian
// package python3-jieba, MIT) gives the words and their corpus frequencies; Rime's Terra Pinyin
// dictionary (rime-data-terra-pinyin, CC-BY-SA 3.0, from CC-CEDICT) gives phrase readings in
// numbered tones. Terra is written in traditional characters, so its phrases are converted to
// simplified ones with OpenCC's t2s.json (libopencc, Apache-2.0). Nothing of either is committed;
// the table exists only in the build tree. Rime's Luna Pinyin (rime-data-luna-pinyin, LGPL-3,
// mainland readings without tones, converted the same way) gives toneless phrase readings.
// pinyin-pro's complete dictionary (npm package @pinyin-pro/data, ISC, simplified characters,
// mainland readings with tone marks) gives mainland phrase readings with tones.
//   mien_lexicon_gen JIEBA_DICT.txt TERRA_PINYIN.dict.yaml LUNA_PINYIN.dict.yaml COMPLETE.json OUT.inc
// OUT.inc is one C++ raw string literal holding lines
// "word<TAB>frequency<TAB>readings<TAB>toneless<TAB>mainland", readings (Terra), toneless (Luna)
// and mainland (pinyin-pro) being one syllable per character, "-" where the dictionary's
// readings of the phrase disagree at that character (or, in pinyin-pro, a syllable cannot be
// read), or empty when the dictionary does not list the word.
#include <nlohmann/json.hpp>
#include <opencc/opencc.h>

#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "anim/text/tools/tone_marks.h"

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(s);
  while (std::getline(in, field, sep))
    if (!field.empty()) out.push_back(field);
  return out;
}

std::size_t code_points(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

// The code point at the start of each character of `s`, as UTF-8 substrings.
std::vector<std::string> characters(const std::string& s) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) out.emplace_back();
    out.back().push_back(s[i]);
  }
  return out;
}

// Terra and pinyin-pro write 一 and 不 with their tone sandhi inside words (一個 yi2 ge4, 一下
// yí xià); the lexical layer keeps citation tones and the spoken layer applies the sandhi itself.
void citation_tones(const std::vector<std::string>& chars, std::vector<std::string>& syllables) {
  for (std::size_t k = 0; k < chars.size(); ++k) {
    const bool toned = !syllables[k].empty() && syllables[k].back() >= '1' && syllables[k].back() <= '5';
    if (toned && chars[k] == "一") syllables[k] = "yi1";
    if (toned && chars[k] == "不") syllables[k] = "bu4";
  }
}

// Simplified phrase -> per-character readings ("-" where the dictionary's entries disagree) of a
// Rime dictionary (entries "word<TAB>syllables..." after the YAML header's closing "..."),
// its traditional phrases made simplified with `t2s`. Returns false when the file cannot be read.
bool read_rime_phrases(const char* path, opencc_t t2s, std::map<std::string, std::vector<std::string>>& phrases) {
  std::ifstream dict(path);
  if (!dict) return false;
  std::string line;
  bool body = false;
  while (std::getline(dict, line)) {
    if (!body) {
      body = line == "...";
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    const auto cols = split(line, '\t');
    if (cols.size() < 2 || code_points(cols[0]) < 2) continue;
    char* converted = opencc_convert_utf8(t2s, cols[0].c_str(), cols[0].size());
    const std::string word = converted;
    opencc_convert_utf8_free(converted);
    std::vector<std::string> syllables = split(cols[1], ' ');
    const auto chars = characters(word);
    if (syllables.size() != chars.size()) continue;
    citation_tones(chars, syllables);  // (Luna has no tones: nothing changes there)
    auto [it, fresh] = phrases.emplace(word, syllables);
    if (!fresh)
      for (std::size_t k = 0; k < syllables.size(); ++k)
        if (it->second[k] != syllables[k]) it->second[k] = "-";
  }
  return true;
}

// pinyin-pro's complete.json: {"word": ["syllables with tone marks", frequency], ...}. Phrases of
// two or more characters, their syllables numbered ("-" for one that cannot be read).
bool read_pinyin_pro_phrases(const char* path, std::map<std::string, std::vector<std::string>>& phrases) {
  std::ifstream in(path);
  if (!in) return false;
  const nlohmann::json dict = nlohmann::json::parse(in, nullptr, false);
  if (!dict.is_object()) return false;
  for (const auto& [word, entry] : dict.items()) {
    if (code_points(word) < 2 || !entry.is_array() || entry.empty() || !entry[0].is_string()) continue;
    std::vector<std::string> syllables = split(entry[0].get<std::string>(), ' ');
    const auto chars = characters(word);
    if (syllables.size() != chars.size()) continue;
    for (auto& syllable : syllables) {
      syllable = mien::anim::tone_marks::numbered(mien::anim::tone_marks::decode(syllable));
      if (syllable.empty()) syllable = "-";
    }
    citation_tones(chars, syllables);
    phrases.emplace(word, std::move(syllables));
  }
  return true;
}

// The readings of `word` in `phrases`, space-separated, or "" when it is not listed.
std::string joined(const std::map<std::string, std::vector<std::string>>& phrases, const std::string& word) {
  std::string out;
  if (const auto p = phrases.find(word); p != phrases.end())
    for (const auto& s : p->second) out += (out.empty() ? "" : " ") + s;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: mien_lexicon_gen jieba_dict.txt terra_pinyin.dict.yaml luna_pinyin.dict.yaml complete.json out.inc\n";
    return 2;
  }
  opencc_t t2s = opencc_open("t2s.json");
  if (t2s == reinterpret_cast<opencc_t>(-1)) {
    std::cerr << "mien_lexicon_gen: OpenCC cannot open t2s.json (apt-get install libopencc-data)\n";
    return 1;
  }
  std::map<std::string, std::vector<std::string>> terra, luna;
  for (const auto& [path, phrases] : {std::pair{argv[2], &terra}, std::pair{argv[3], &luna}})
    if (!read_rime_phrases(path, t2s, *phrases)) {
      std::cerr << "mien_lexicon_gen: cannot read " << path << "\n";
      return 1;
    }
  opencc_close(t2s);
  std::map<std::string, std::vector<std::string>> mainland;
  if (!read_pinyin_pro_phrases(argv[4], mainland)) {
    std::cerr << "mien_lexicon_gen: cannot read " << argv[4] << " as pinyin-pro's dictionary\n";
    return 1;
  }
  std::ifstream jieba(argv[1]);
  std::ofstream out(argv[5]);
  if (!jieba || !out) {
    std::cerr << "mien_lexicon_gen: cannot read " << argv[1] << " or write " << argv[5] << "\n";
    return 1;
  }
  out << "// Generated by mien_lexicon_gen from " << argv[1] << ", " << argv[2] << ", " << argv[3] << " and " << argv[4] << "\n";
  std::string line;
  std::size_t rows = 0;
  out << "R\"MIENLEXICON(";
  while (std::getline(jieba, line)) {
    const auto cols = split(line, ' ');
    if (cols.size() < 2) continue;
    out << cols[0] << '\t' << cols[1] << '\t' << joined(terra, cols[0]) << '\t' << joined(luna, cols[0]) << '\t'
        << joined(mainland, cols[0]) << '\n';
    ++rows;
  }
  out << ")MIENLEXICON\"\n";
  std::cerr << "mien_lexicon_gen: " << rows << " words, " << terra.size() << " Terra phrases, " << luna.size()
            << " Luna phrases, " << mainland.size() << " pinyin-pro phrases\n";
  return out ? 0 : 1;
}
