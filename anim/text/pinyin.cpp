#include "anim/text/pinyin.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "anim/base/data_path.h"
#include "anim/base/input_error.h"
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

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const auto end = s.find(sep, start);
    out.emplace_back(s.substr(start, end == std::string_view::npos ? s.npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace

bool is_hanzi(char32_t c) {
  return c == 0x3007 || (c >= 0x3400 && c <= 0x4DBF) || (c >= 0x4E00 && c <= 0x9FFF) ||
         (c >= 0xF900 && c <= 0xFAFF) || (c >= 0x20000 && c <= 0x323AF);
}

std::vector<std::string> dictionary_readings(char32_t c) {
  const auto* end = std::end(kTable);
  const auto* it = std::lower_bound(std::begin(kTable), end, c,
                                    [](const TableRow& r, char32_t v) { return r.cp < v; });
  if (it == end || it->cp != c) return {};
  return split(it->readings, ',');
}

int tone_of(std::string_view syllable) {
  if (syllable.empty()) return 0;
  const char last = syllable.back();
  return last >= '1' && last <= '5' ? last - '0' : 0;
}

std::vector<std::string> PolyphoneModel::features(std::u32string_view text, std::size_t i) {
  auto at = [&](long k) -> std::string {
    if (k < 0) return "^";
    if (static_cast<std::size_t>(k) >= text.size()) return "$";
    return encode_utf8(text[static_cast<std::size_t>(k)]);
  };
  const long p = static_cast<long>(i);
  return {"L2:" + at(p - 2) + at(p - 1), "R2:" + at(p + 1) + at(p + 2),
          "LR:" + at(p - 1) + "|" + at(p + 1), "L1:" + at(p - 1), "R1:" + at(p + 1)};
}

PolyphoneModel PolyphoneModel::load(const std::filesystem::path& tsv) {
  std::ifstream in(tsv);
  if (!in) throw InputError(tsv.string(), 0, "cannot read polyphone table");
  PolyphoneModel m;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const auto cols = split(line, '\t');
    if (cols.size() != 4) throw InputError(tsv.string(), line_no, "expected 4 tab-separated columns");
    const auto ch = decode_utf8(cols[0], tsv.string(), line_no);
    int count = 0;
    try {
      count = std::stoi(cols[3]);
    } catch (const std::exception&) {
      throw InputError(tsv.string(), line_no, "bad count '" + cols[3] + "'");
    }
    if (ch.size() != 1 || count <= 0)
      throw InputError(tsv.string(), line_no, "expected one character and a positive count");
    auto& c = m.chars_[ch[0]][cols[1]];
    c.by_reading.emplace_back(cols[2], count);
    c.total += count;
  }
  return m;
}

const PolyphoneModel& PolyphoneModel::shared() {
  static const PolyphoneModel m = load(data_path("anim/text/data/polyphone_context.tsv"));
  return m;
}

std::string PolyphoneModel::majority_reading(char32_t c) const {
  const auto found = chars_.find(c);
  if (found == chars_.end()) return {};
  const auto all = found->second.find("*");
  if (all == found->second.end()) return {};
  const auto& v = all->second.by_reading;
  return std::max_element(v.begin(), v.end(), [](const auto& a, const auto& b) {
           return a.second < b.second;
         })->first;
}

std::string PolyphoneModel::reading_at(std::u32string_view text, std::size_t i) const {
  const char32_t c = text[i];
  const auto found = chars_.find(c);
  if (found == chars_.end()) {
    const auto d = dictionary_readings(c);
    return d.empty() ? std::string() : d.front();
  }
  // Decision list (Yarowsky 1994): every context feature seen in training votes for its
  // majority reading with the smoothed log-odds of that reading; the strongest vote wins. The
  // character's overall statistics ("*") take part like any feature, so a context only
  // overrides the majority reading when it is more reliable than the majority itself.
  const double kAlpha = alpha_;
  auto vote = [&](const Counts& k, double& score) {
    const auto best = std::max_element(k.by_reading.begin(), k.by_reading.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    score = std::log((best->second + kAlpha) / (k.total - best->second + kAlpha));
    return best->first;
  };
  std::string reading;
  double best_score = -1e300;
  if (const auto all = found->second.find("*"); all != found->second.end())
    reading = vote(all->second, best_score);
  for (const auto& f : features(text, i)) {
    const auto k = found->second.find(f);
    if (k == found->second.end()) continue;
    double s = 0;
    std::string r = vote(k->second, s);
    if (s > best_score) best_score = s, reading = std::move(r);
  }
  if (reading.empty()) {
    const auto d = dictionary_readings(c);
    if (!d.empty()) reading = d.front();
  }
  return reading;
}

std::vector<std::string> to_pinyin(std::u32string_view hanzi) {
  const auto& model = PolyphoneModel::shared();
  std::vector<std::string> out;
  out.reserve(hanzi.size());
  for (std::size_t i = 0; i < hanzi.size(); ++i)
    out.push_back(is_hanzi(hanzi[i]) ? model.reading_at(hanzi, i) : std::string());
  return out;
}

std::string to_pinyin_string(std::string_view utf8) {
  const auto text = decode_utf8(utf8, "<text>", 0);
  std::string out;
  const auto& model = PolyphoneModel::shared();
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (!is_hanzi(text[i])) continue;
    const auto r = model.reading_at(text, i);
    if (r.empty()) continue;
    if (!out.empty()) out += ' ';
    out += r;
  }
  return out;
}

}  // namespace mien::anim
