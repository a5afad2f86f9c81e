#include "anim/text/pinyin.h"

#include "anim/base/pinyin_syllable.h"
#include "base/tsv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "base/input_error.h"
#include "anim/text/segment.h"
#include "anim/text/text_models.h"
#include "anim/text/utf8.h"

namespace mien::anim {

namespace {

struct TableRow {
  char32_t cp;
  const char* readings;
};

// Generated at build time from go-pinyin's pinyin_dict.go, sorted by code point.
constexpr TableRow kTable[] = {
#include "pinyin_table.inc"
};

}  // namespace

bool is_hanzi(char32_t c) {
  return c == 0x3007 || (c >= 0x3400 && c <= 0x4DBF) || (c >= 0x4E00 && c <= 0x9FFF) ||
         (c >= 0xF900 && c <= 0xFAFF) || (c >= 0x20000 && c <= 0x323AF);
}

namespace {
const TableRow* table_row(char32_t c) {
  const auto* end = std::end(kTable);
  const auto* it = std::lower_bound(std::begin(kTable), end, c,
                                    [](const TableRow& r, char32_t v) { return r.cp < v; });
  return it == end || it->cp != c ? nullptr : it;
}
}  // namespace

std::vector<std::string> dictionary_readings(char32_t c) {
  const TableRow* row = table_row(c);
  return row ? split_fields(row->readings, ',') : std::vector<std::string>{};
}

bool has_reading(const PolyphoneModel& polyphones, char32_t c) { return table_row(c) != nullptr || polyphones.knows(c); }

InitialFinal initial_and_final(std::string_view syllable) {
  // Two-letter initials first; y and w are the written initials of i-, u- finals.
  for (std::string_view i : {"zh", "ch", "sh", "b", "p", "m", "f", "d", "t", "n", "l", "g", "k", "h", "j", "q", "x",
                             "r", "z", "c", "s", "y", "w"})
    if (syllable.substr(0, i.size()) == i && syllable.size() > i.size() && !(syllable[i.size()] >= '1' && syllable[i.size()] <= '5'))
      return {std::string(i), std::string(syllable.substr(i.size()))};
  return {"", std::string(syllable)};
}

int tone_of(std::string_view syllable) {
  if (syllable.empty()) return 0;
  const char last = syllable.back();
  return last >= '1' && last <= '5' ? last - '0' : 0;
}

std::vector<std::string> PolyphoneModel::features(const Lexicon& lexicon, std::u32string_view text,
                                                  const std::vector<Word>& words, std::size_t word_index,
                                                  std::size_t i) {
  auto at = [&](long k) -> std::string {
    if (k < 0) return "^";
    if (static_cast<std::size_t>(k) >= text.size()) return "$";
    return encode_utf8(text[static_cast<std::size_t>(k)]);
  };
  auto word_text = [&](std::size_t j) { return encode_utf8(text.substr(words[j].start, words[j].length)); };
  const Word& w = words[word_index];
  const long p = static_cast<long>(i);
  const long start = static_cast<long>(w.start);
  const long end = static_cast<long>(w.start + w.length);
  // The neighbouring words: the adjacent word of the segmentation, else the character beside
  // the word (punctuation, a digit, a Latin letter) or the line's edge.
  const bool left_adjacent = word_index > 0 && words[word_index - 1].start + words[word_index - 1].length == w.start;
  const bool right_adjacent = word_index + 1 < words.size() && words[word_index + 1].start == w.start + w.length;
  std::vector<std::string> out = {
      "*",
      "L1:" + at(p - 1),
      "R1:" + at(p + 1),
      "L2:" + at(p - 2) + at(p - 1),
      "R2:" + at(p + 1) + at(p + 2),
      "LR:" + at(p - 1) + "|" + at(p + 1),
      "C-2:" + at(p - 2),
      "C+2:" + at(p + 2),
      "C-3:" + at(p - 3),
      "C+3:" + at(p + 3),
      "W:" + word_text(word_index) + "/" + std::to_string(p - start),
      "WL:" + (left_adjacent ? word_text(word_index - 1) : at(start - 1)),
      "WR:" + (right_adjacent ? word_text(word_index + 1) : at(end)),
  };
  // The phrase readings (Terra's, "PR:", Luna's toneless, "PT:", pinyin-pro's, "PM:") of the
  // longest listed phrase inside the word that holds text[i] (the word itself first: 微处理器 is not listed, 处理器 is).
  auto longest = [&](const std::string& prefix, auto reading_of) {
    for (std::size_t length = w.length; length > 1; --length)
      for (std::size_t from = i + 1 - std::min(i + 1 - w.start, length); from <= i && from + length <= w.start + w.length; ++from) {
        const std::string r = reading_of(text.substr(from, length), i - from);
        if (!r.empty()) return out.push_back(prefix + r);
      }
  };
  longest("PR:", [&](std::u32string_view word, std::size_t k) { return lexicon.phrase_reading(word, k); });
  longest("PT:", [&](std::u32string_view word, std::size_t k) { return lexicon.toneless_reading(word, k); });
  longest("PM:", [&](std::u32string_view word, std::size_t k) { return lexicon.mainland_reading(word, k); });
  return out;
}

void PolyphoneModel::add_weight(char32_t c, const std::string& feature, const std::string& reading, double weight) {
  CharWeights& cw = chars_[c];
  auto r = std::find(cw.readings.begin(), cw.readings.end(), reading);
  const auto k = static_cast<std::size_t>(r - cw.readings.begin());
  if (r == cw.readings.end()) {
    cw.readings.push_back(reading);
    for (auto& [name, weights] : cw.by_feature) weights.push_back(0);
  }
  auto& weights = cw.by_feature[feature];
  weights.resize(cw.readings.size(), 0);
  weights[k] += weight;
}

PolyphoneModel PolyphoneModel::load(const std::filesystem::path& tsv) {
  const std::string file = tsv.string();
  PolyphoneModel m;
  read_tsv(tsv, "polyphone weights", 4, [&](const std::vector<std::string>& cols, int line_no) {
    const auto ch = decode_utf8(cols[0], file, line_no);
    if (ch.size() != 1 || !is_hanzi(ch[0])) throw InputError(file, line_no, "expected one Hanzi");
    if (cols[1].empty()) throw InputError(file, line_no, "empty feature");
    if (tone_of(cols[2]) == 0 || !is_numbered_pinyin_syllable(cols[2]))
      throw InputError(file, line_no, "expected a numbered pinyin reading, got '" + cols[2] + "'");
    double weight = 0;
    const char* const first = cols[3].data();
    const char* const last = first + cols[3].size();
    const auto [end, ec] = std::from_chars(first, last, weight);
    if (ec != std::errc() || end != last || !std::isfinite(weight))
      throw InputError(file, line_no, "bad weight '" + cols[3] + "'");
    m.add_weight(ch[0], cols[1], cols[2], weight);
  });
  return m;
}

std::string PolyphoneModel::reading(char32_t c, const std::vector<std::string>& features) const {
  const auto found = chars_.find(c);
  if (found == chars_.end()) return {};
  const CharWeights& cw = found->second;
  std::vector<double> score(cw.readings.size(), 0);
  for (const std::string& f : features) {
    const auto k = cw.by_feature.find(f);
    if (k == cw.by_feature.end()) continue;
    for (std::size_t r = 0; r < k->second.size(); ++r) score[r] += k->second[r];
  }
  return cw.readings[static_cast<std::size_t>(std::max_element(score.begin(), score.end()) - score.begin())];
}

FinalParticles FinalParticles::load(const std::filesystem::path& tsv) {
  const std::string file = tsv.string();
  FinalParticles p;
  read_tsv(tsv, "the sentence-final particle table", 3, [&](const std::vector<std::string>& cols, int line_no) {
    const auto ch = decode_utf8(cols[0], file, line_no);
    if (ch.size() != 1 || !is_hanzi(ch[0])) throw InputError(file, line_no, "expected one Hanzi");
    if (tone_of(cols[1]) != 5) throw InputError(file, line_no, "expected a neutral-tone reading ending in 5");
    const std::u32string not_after = cols[2] == "-" ? std::u32string() : decode_utf8(cols[2], file, line_no);
    const bool all_hanzi = std::all_of(not_after.begin(), not_after.end(), is_hanzi);
    if ((not_after.empty() && cols[2] != "-") || !all_hanzi)
      throw InputError(file, line_no, "not_after must list Hanzi or be \"-\"");
    if (!p.rows_.emplace(ch[0], Row{cols[1], not_after}).second)
      throw InputError(file, line_no, "duplicate particle " + cols[0]);
  });
  return p;
}

std::string FinalParticles::clause_final_reading(std::u32string_view text, std::size_t i) const {
  const auto row = rows_.find(text[i]);
  if (row == rows_.end() || i == 0 || !is_hanzi(text[i - 1])) return {};
  if (row->second.not_after.find(text[i - 1]) != std::u32string::npos) return {};
  return row->second.reading;
}

ContextReadings ContextReadings::load(const std::filesystem::path& tsv) {
  const std::string file = tsv.string();
  ContextReadings rules;
  read_tsv(tsv, "the context reading table", 4, [&](const std::vector<std::string>& cols, int line_no) {
    const auto ch = decode_utf8(cols[0], file, line_no);
    if (ch.size() != 1 || !is_hanzi(ch[0])) throw InputError(file, line_no, "expected one Hanzi");
    if (tone_of(cols[3]) == 0 || !is_numbered_pinyin_syllable(cols[3]))
      throw InputError(file, line_no, "expected a numbered pinyin reading, got '" + cols[3] + "'");
    auto contexts = [&](const std::string& field) {
      std::vector<std::u32string> out;
      if (field == "*") return out;
      for (const auto& s : split_fields(field, '|')) {
        const auto chars = decode_utf8(s, file, line_no);
        if (chars.empty() || !std::all_of(chars.begin(), chars.end(), is_hanzi))
          throw InputError(file, line_no, "a context is \"*\" or Hanzi strings separated by '|', got '" + field + "'");
        out.push_back(chars);
      }
      return out;
    };
    Row row{contexts(cols[1]), contexts(cols[2]), cols[3]};
    if (row.left.empty() && row.right.empty())
      throw InputError(file, line_no, "a rule needs a left or a right context");
    rules.rows_[ch[0]].push_back(std::move(row));
  });
  return rules;
}

std::string ContextReadings::reading(std::u32string_view text, std::size_t i) const {
  const auto found = rows_.find(text[i]);
  if (found == rows_.end()) return {};
  auto matches = [](const std::vector<std::u32string>& options, auto&& has) {
    return options.empty() || std::any_of(options.begin(), options.end(), has);
  };
  for (const Row& row : found->second) {
    const bool left = matches(row.left, [&](const std::u32string& s) {
      return s.size() <= i && text.substr(i - s.size(), s.size()) == s;
    });
    const bool right = matches(row.right, [&](const std::u32string& s) {
      return text.substr(i + 1, s.size()) == s;
    });
    if (left && right) return row.reading;
  }
  return {};
}

std::vector<std::string> lexical_readings(const TextModels& models, std::u32string_view text) {
  return lexical_readings(models, text, models.lexicon.segment(text));
}

std::vector<std::string> lexical_readings(const TextModels& models, std::u32string_view text,
                                          const std::vector<Word>& words) {
  std::vector<std::string> out(text.size());
  const PolyphoneModel& model = models.polyphones;
  const Lexicon& lexicon = models.lexicon;
  for (std::size_t wi = 0; wi < words.size(); ++wi) {
    const Word& w = words[wi];
    for (std::size_t k = 0; k < w.length; ++k) {
      const std::size_t i = w.start + k;
      if (ends_clause(text, i)) out[i] = models.final_particles.clause_final_reading(text, i);
      if (out[i].empty()) out[i] = models.context_readings.reading(text, i);
      if (out[i].empty() && model.knows(text[i]))
        out[i] = model.reading(text[i], PolyphoneModel::features(lexicon, text, words, wi, i));
      if (out[i].empty() && w.length > 1) out[i] = lexicon.phrase_reading(text.substr(w.start, w.length), k);
      if (out[i].empty()) {
        const auto d = dictionary_readings(text[i]);
        if (!d.empty()) out[i] = d.front();
      }
    }
  }
  return out;
}

std::vector<std::string> to_pinyin(const TextModels& models, std::u32string_view hanzi) {
  return lexical_readings(models, hanzi);
}

std::string to_pinyin_string(const TextModels& models, std::string_view utf8) {
  const auto text = decode_utf8(utf8, "<text>", 0);
  std::string out;
  for (const std::string& r : lexical_readings(models, text)) {
    if (r.empty()) continue;
    if (!out.empty()) out += ' ';
    out += r;
  }
  return out;
}

}  // namespace mien::anim
