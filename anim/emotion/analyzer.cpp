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
#include "anim/base/tsv.h"
#include "anim/text/pinyin.h"
#include "anim/text/utf8.h"

namespace mien::anim {

namespace {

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

double read_number(const std::string& col, const std::string& file, int line, const char* what) {
  double v = 0;
  const auto [end, ec] = std::from_chars(col.data(), col.data() + col.size(), v);
  if (ec != std::errc() || end != col.data() + col.size() || !std::isfinite(v))
    throw InputError(file, line,
                     "bad " + std::string(what) + " '" + col + "' (expected a finite number)");
  return v;
}

// An English modifier must be spelt the way analyze() splits and lower-cases words.
bool is_english_word(const std::string& w) {
  return !w.empty() && std::all_of(w.begin(), w.end(),
                                   [](char c) { return (c >= 'a' && c <= 'z') || c == '\''; });
}

}  // namespace

Emotion EmotionAnalysis::dominant() const {
  return static_cast<Emotion>(std::max_element(weights.begin(), weights.end()) - weights.begin());
}

EmotionAnalyzer EmotionAnalyzer::load(const std::filesystem::path& zh_tsv,
                                      const std::filesystem::path& en_tsv,
                                      const std::filesystem::path& modifiers_tsv) {
  EmotionAnalyzer a;
  {
    bool have_tokens = false, have_vocab = false;
    read_tsv(zh_tsv, "Chinese emotion lexicon", 0,
             [&](const std::vector<std::string>& cols, int n) {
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
             });
    if (!have_tokens) throw InputError(zh_tsv.string(), 0, "missing __tokens__ row");
    if (!have_vocab) throw InputError(zh_tsv.string(), 0, "missing __vocab__ row");
  }
  read_tsv(en_tsv, "English emotion lexicon", 0, [&](const std::vector<std::string>& cols, int n) {
    a.en_[cols[0]] = read_row(cols, en_tsv.string(), n);
  });
  a.load_modifiers(modifiers_tsv);
  return a;
}

const EmotionAnalyzer& EmotionAnalyzer::shared() {
  static const EmotionAnalyzer a = load(data_path("anim/emotion/data/zh_emotion_lexicon.tsv"),
                                        data_path("anim/emotion/data/en_emotion_lexicon.tsv"),
                                        data_path("anim/emotion/data/emotion_modifiers.tsv"));
  return a;
}

void EmotionAnalyzer::load_modifiers(const std::filesystem::path& tsv) {
  const std::string file = tsv.string();
  read_tsv(tsv, "emotion modifier words", 0, [&](const std::vector<std::string>& cols, int n) {
    if (cols.size() != 5)
      throw InputError(file, n,
                       "expected 5 tab-separated columns: kind, word, scale, boost, source");
    const std::string& kind = cols[0];
    const std::string& word = cols[1];
    const std::string& scale = cols[2];
    const std::string& boost = cols[3];
    if (cols[4].empty()) throw InputError(file, n, "missing source (why the entry is there)");
    if (word.empty()) throw InputError(file, n, "empty word");
    const bool english =
        kind == "en_negator" || kind == "en_negator_suffix" || kind == "en_intensifier";
    if (!english && kind != "zh_degree")
      throw InputError(file, n,
                       "unknown kind '" + kind + "' (expected en_negator, " +
                           "en_negator_suffix, en_intensifier or zh_degree)");
    if (english && !is_english_word(word))
      throw InputError(file, n,
                       "English word '" + word + "' must be lower-case a-z or apostrophes");
    if (kind != "en_intensifier" && scale != "-")
      throw InputError(file, n, kind + " takes no scale (expected '-', got '" + scale + "')");
    if (kind != "en_intensifier" && kind != "zh_degree" && boost != "-")
      throw InputError(file, n, kind + " takes no boost (expected '-', got '" + boost + "')");
    if ((kind == "en_negator" || kind == "en_intensifier") &&
        (negators_.count(word) || intensifiers_.count(word)))
      throw InputError(file, n, "duplicate English modifier '" + word + "'");
    if (kind == "en_negator") {
      negators_.insert(word);
    } else if (kind == "en_negator_suffix") {
      if (std::find(negator_suffixes_.begin(), negator_suffixes_.end(), word) !=
          negator_suffixes_.end())
        throw InputError(file, n, "duplicate negator suffix '" + word + "'");
      negator_suffixes_.push_back(word);
    } else if (kind == "en_intensifier") {
      Intensifier m;
      m.scale = read_number(scale, file, n, "scale");
      if (!(m.scale > 1)) throw InputError(file, n, "scale '" + scale + "' must be > 1");
      m.boost = read_number(boost, file, n, "boost");
      if (m.boost < 0) throw InputError(file, n, "boost '" + boost + "' must be >= 0");
      intensifiers_[word] = m;
    } else {  // zh_degree
      const std::u32string zh = decode_utf8(word, file, n);
      if (!std::all_of(zh.begin(), zh.end(), is_hanzi))
        throw InputError(file, n, "Chinese degree word '" + word + "' must be Hanzi only");
      for (const auto& d : zh_degree_)
        if (d.word == zh) throw InputError(file, n, "duplicate Chinese degree word '" + word + "'");
      const double b = read_number(boost, file, n, "boost");
      if (b < 0) throw InputError(file, n, "boost '" + boost + "' must be >= 0");
      zh_degree_.push_back({zh, b});
    }
  });
}

bool EmotionAnalyzer::is_negator(const std::string& w) const {
  if (negators_.count(w)) return true;
  for (const auto& suf : negator_suffixes_)
    if (w.size() > suf.size() && w.compare(w.size() - suf.size(), suf.size(), suf) == 0)
      return true;
  return false;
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
      const double llr =
          std::log((e.count[c] + params.alpha) / (zh_tokens_[c] + params.alpha * zh_vocab_)) - bg;
      // Soft threshold: a cue must favour (or disfavour) an emotion by more than tau.
      const double clipped = llr > params.tau    ? llr - params.tau
                             : llr < -params.tau ? llr + params.tau
                                                 : 0.0;
      s[c] += clipped;
    }
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (!is_hanzi(text[i])) continue;
    add_feature(encode_utf8(text[i]));
    if (i + 1 < text.size() && is_hanzi(text[i + 1])) add_feature(encode_utf8(text.substr(i, 2)));
  }
  for (const auto& d : zh_degree_) {
    for (auto p = text.find(d.word); p != std::u32string::npos;
         p = text.find(d.word, p + d.word.size()))
      boost += d.boost;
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
    if (const auto m = intensifiers_.find(w); m != intensifiers_.end()) {
      mult *= m->second.scale;
      boost += m->second.boost;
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
  for (std::size_t c = 0; c < kEmotionCount; ++c)
    z += out.weights[c] = std::exp(params.beta * (s[c] - mx));
  for (double& w : out.weights) w /= z;
  const double mean = std::accumulate(s.begin(), s.end(), 0.0) / kEmotionCount;
  const double lexical = 1.0 - std::exp(-(mx - mean) / params.e0);
  out.intensity = std::clamp(lexical + (lexical > 0.05 ? boost : 0.3 * boost), 0.0, 1.0);
  return out;
}

}  // namespace mien::anim
