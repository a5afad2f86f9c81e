#include "anim/emotion/analyzer.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <tuple>
#include <vector>

#include "anim/base/data_path.h"
#include "anim/base/input_error.h"
#include "anim/text/pinyin.h"
#include "anim/text/utf8.h"

namespace mien::anim {

namespace {

std::vector<std::string> split_tabs(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string col;
  while (std::getline(ss, col, '\t')) out.push_back(col);
  return out;
}

std::array<double, kEmotionCount> read_row(const std::vector<std::string>& cols,
                                           const std::string& file, int line) {
  if (cols.size() != 1 + kEmotionCount)
    throw InputError(file, line, "expected a key and 5 tab-separated numbers");
  std::array<double, kEmotionCount> v{};
  for (std::size_t e = 0; e < kEmotionCount; ++e) {
    // from_chars: no locale, no leading blanks; NaN and infinities are rejected below.
    const std::string& col = cols[e + 1];
    const auto [end, ec] = std::from_chars(col.data(), col.data() + col.size(), v[e]);
    if (ec != std::errc() || end != col.data() + col.size() || !std::isfinite(v[e]) || v[e] < 0)
      throw InputError(file, line, "bad number '" + col + "' (expected a finite number >= 0)");
  }
  return v;
}

// Words that flip the next three words, and words that strengthen the next one.
bool is_negator(const std::string& w) {
  static const char* const kNeg[] = {"not", "no", "never", "nothing", "without", "hardly",
                                     "cannot", "nor", "neither", "barely"};
  for (const char* n : kNeg)
    if (w == n) return true;
  return w.size() > 3 && w.compare(w.size() - 3, 3, "n't") == 0;
}
double intensifier(const std::string& w) {
  static const std::pair<const char*, double> kInt[] = {
      {"very", 1.5}, {"so", 1.5}, {"really", 1.5}, {"too", 1.4}, {"extremely", 2.0},
      {"incredibly", 2.0}, {"totally", 1.6}, {"absolutely", 1.8}, {"utterly", 1.8},
      {"truly", 1.5}, {"super", 1.6}, {"quite", 1.2}, {"such", 1.3}, {"deeply", 1.6},
      {"terribly", 1.8}, {"awfully", 1.6}, {"most", 1.4}, {"completely", 1.6}};
  for (const auto& [k, m] : kInt)
    if (w == k) return m;
  return 1.0;
}

// Chinese degree adverbs that raise intensity (not lexicon entries).
constexpr std::u32string_view kZhIntensifiers[] = {U"太", U"非常", U"真是", U"简直", U"特别",
                                                    U"超级", U"极其", U"十分", U"无比", U"实在",
                                                    U"好好", U"最"};

}  // namespace

Emotion EmotionAnalysis::dominant() const {
  return static_cast<Emotion>(std::max_element(weights.begin(), weights.end()) - weights.begin());
}

EmotionAnalyzer EmotionAnalyzer::load(const std::filesystem::path& zh_tsv,
                                      const std::filesystem::path& en_tsv) {
  EmotionAnalyzer a;
  {
    std::ifstream in(zh_tsv);
    if (!in) throw InputError(zh_tsv.string(), 0, "cannot read Chinese emotion lexicon");
    std::string line;
    int n = 0;
    bool have_tokens = false, have_vocab = false;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty() || line[0] == '#') continue;
      const auto cols = split_tabs(line);
      const auto v = read_row(cols, zh_tsv.string(), n);
      if (cols[0] == "__tokens__") {
        a.zh_tokens_ = v, have_tokens = true;
      } else if (cols[0] == "__vocab__") {
        a.zh_vocab_ = std::max(1.0, v[0]), have_vocab = true;
      } else {
        ZhEntry& e = a.zh_[cols[0]];
        e.count = v;
        e.total = std::accumulate(v.begin(), v.end(), 0.0);
      }
    }
    if (!have_tokens) throw InputError(zh_tsv.string(), 0, "missing __tokens__ row");
    if (!have_vocab) throw InputError(zh_tsv.string(), 0, "missing __vocab__ row");
  }
  {
    std::ifstream in(en_tsv);
    if (!in) throw InputError(en_tsv.string(), 0, "cannot read English emotion lexicon");
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty() || line[0] == '#') continue;
      const auto cols = split_tabs(line);
      a.en_[cols.empty() ? "" : cols[0]] = read_row(cols, en_tsv.string(), n);
    }
  }
  return a;
}

const EmotionAnalyzer& EmotionAnalyzer::shared() {
  static const EmotionAnalyzer a = load(data_path("anim/emotion/data/zh_emotion_lexicon.tsv"),
                                        data_path("anim/emotion/data/en_emotion_lexicon.tsv"));
  return a;
}

EmotionAnalysis EmotionAnalyzer::analyze(std::string_view utf8, const std::string& file,
                                         int line) const {
  const std::u32string text = decode_utf8(utf8, file, line);
  EmotionAnalysis out;
  auto& s = out.evidence;
  double boost = 0;  // intensity from punctuation and degree words

  // --- Chinese: unigrams and bigrams of consecutive Hanzi.
  const double all_tokens = std::accumulate(zh_tokens_.begin(), zh_tokens_.end(), 0.0);
  auto add_feature = [&](const std::string& f) {
    const auto it = zh_.find(f);
    if (it == zh_.end()) return;
    const ZhEntry& e = it->second;
    const double bg = std::log((e.total + kEmotionCount * params.alpha) /
                               (all_tokens + kEmotionCount * params.alpha * zh_vocab_));
    for (std::size_t c = 0; c < kEmotionCount; ++c) {
      const double llr = std::log((e.count[c] + params.alpha) /
                                  (zh_tokens_[c] + params.alpha * zh_vocab_)) - bg;
      // Soft threshold: a cue must favour (or disfavour) an emotion by more than tau.
      const double clipped = llr > params.tau ? llr - params.tau
                             : llr < -params.tau ? llr + params.tau : 0.0;
      s[c] += clipped;
    }
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (!is_hanzi(text[i])) continue;
    add_feature(encode_utf8(text[i]));
    if (i + 1 < text.size() && is_hanzi(text[i + 1]))
      add_feature(encode_utf8(text.substr(i, 2)));
  }
  for (auto w : kZhIntensifiers) {
    for (auto p = text.find(w); p != std::u32string::npos; p = text.find(w, p + w.size()))
      boost += 0.08;
  }

  // --- English: lower-cased words (letters and apostrophes).
  std::vector<std::string> words;
  std::string cur;
  int caps_words = 0;
  bool cur_caps = true;
  auto flush = [&] {
    if (cur.empty()) return;
    if (cur_caps && cur.size() > 1) ++caps_words;
    std::transform(cur.begin(), cur.end(), cur.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    words.push_back(cur);
    cur.clear();
    cur_caps = true;
  };
  for (char32_t c : text) {
    const char32_t f = c == U'’' ? U'\'' : c;
    if ((f >= U'a' && f <= U'z') || (f >= U'A' && f <= U'Z') || (f == U'\'' && !cur.empty())) {
      if (f >= U'a' && f <= U'z') cur_caps = false;
      cur.push_back(static_cast<char>(f));
    } else {
      flush();
    }
  }
  flush();
  int negate_left = 0;
  double mult = 1.0;
  for (const auto& w : words) {
    if (is_negator(w)) {
      negate_left = 3;
      continue;
    }
    if (const double m = intensifier(w); m != 1.0) {
      mult *= m;
      boost += 0.08;
      continue;
    }
    const auto it = en_.find(w);
    if (it != en_.end()) {
      auto v = it->second;
      if (negate_left > 0) {
        // "not happy" leans sad; "not angry/sad/afraid" is weak mild relief.
        const auto [h, a, sd, f, su] = std::tuple(v[0], v[1], v[2], v[3], v[4]);
        v = {0.3 * (a + sd + f), 0.2 * h, 0.6 * h, 0.0, 0.3 * su};
        negate_left = 0;
      }
      for (std::size_t c = 0; c < kEmotionCount; ++c) s[c] += params.english_scale * mult * v[c];
    }
    mult = 1.0;
    if (negate_left > 0) --negate_left;
  }
  if (caps_words > 0) boost += 0.1;

  int bangs = 0;
  for (char32_t c : text) bangs += c == U'!' || c == U'！';
  boost += 0.1 * std::min(bangs, 3);

  // --- Weights: softmax of the evidence; no evidence gives uniform weights.
  const double mx = *std::max_element(s.begin(), s.end());
  double z = 0;
  for (std::size_t c = 0; c < kEmotionCount; ++c) z += out.weights[c] = std::exp(params.beta * (s[c] - mx));
  for (double& w : out.weights) w /= z;
  const double mean = std::accumulate(s.begin(), s.end(), 0.0) / kEmotionCount;
  const double lexical = 1.0 - std::exp(-(mx - mean) / params.e0);
  out.intensity = std::clamp(lexical + (lexical > 0.05 ? boost : 0.3 * boost), 0.0, 1.0);
  return out;
}

}  // namespace mien::anim
