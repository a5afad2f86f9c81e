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

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/tsv.h"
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

std::optional<Emotion> EmotionAnalysis::dominant() const {
  std::array<std::size_t, kEmotionCount> order{};
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weights[a] > weights[b]; });
  // A tie is no single emotion; 1e-9 absorbs the rounding of a softmax of equal evidence.
  if (weights[order[0]] - weights[order[1]] < 1e-9) return std::nullopt;
  if (neutral >= 0.5) return std::nullopt;  // more neutral than emotional
  return static_cast<Emotion>(order[0]);
}

EmotionAnalyzer EmotionAnalyzer::load(const std::filesystem::path& zh_tsv,
                                      const std::filesystem::path& en_tsv,
                                      const std::filesystem::path& modifiers_tsv,
                                      const std::filesystem::path& symbols_tsv,
                                      const std::filesystem::path& classifier_tsv) {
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
  a.load_symbols(symbols_tsv.empty() ? data_path("anim/emotion/data/emotion_symbols.tsv") : symbols_tsv);
  if (!classifier_tsv.empty()) a.load_classifier(classifier_tsv);
  a.abbreviations_ = EnglishAbbreviations::load(data_path("anim/text/data/english_abbreviations.tsv"));
  return a;
}

void EmotionAnalyzer::load_classifier(const std::filesystem::path& tsv) {
  const std::string file = tsv.string();
  bool have_bias = false;
  read_tsv(tsv, "emotion classifier", 2 + kEmotionCount, [&](const std::vector<std::string>& cols, int n) {
    std::array<double, kEmotionCount> v{};
    for (std::size_t e = 0; e < kEmotionCount; ++e) v[e] = read_number(cols[2 + e], file, n, "weight");
    const std::string& kind = cols[0];
    if (kind == "bias") {
      if (have_bias) throw InputError(file, n, "duplicate bias row");
      classifier_bias_ = v, have_bias = true;
      return;
    }
    if (kind != "gram" && kind != "negated")
      throw InputError(file, n, "unknown kind '" + kind + "' (expected bias, gram or negated)");
    const std::size_t length = decode_utf8(cols[1], file, n).size();
    if (length < 1 || length > 3) throw InputError(file, n, "n-gram '" + cols[1] + "' must be 1 to 3 code points");
    if (!classifier_.emplace((kind == "gram" ? "g:" : "n:") + cols[1], v).second)
      throw InputError(file, n, "duplicate " + kind + " row '" + cols[1] + "'");
  });
  if (!have_bias) throw InputError(file, 0, "missing bias row");
  if (classifier_.empty()) throw InputError(file, 0, "no n-gram rows");
}

void EmotionAnalyzer::load_symbols(const std::filesystem::path& tsv) {
  bool have_rhetorical = false;
  read_tsv(tsv, "emotion symbols", 0, [&](const std::vector<std::string>& cols, int n) {
    const auto v = read_row(cols, tsv.string(), n);
    if (cols[0] == "__rhetorical__") {
      rhetorical_ = v, have_rhetorical = true;
      return;
    }
    const std::u32string key = decode_utf8(cols[0], tsv.string(), n);
    if (key.empty()) throw InputError(tsv.string(), n, "empty symbol");
    for (const auto& [k, w] : symbols_)
      if (k == key) throw InputError(tsv.string(), n, "duplicate symbol '" + cols[0] + "'");
    symbols_.emplace_back(key, v);
  });
  if (!have_rhetorical) throw InputError(tsv.string(), 0, "missing __rhetorical__ row");
}

EmotionAnalyzer EmotionAnalyzer::load_default() {
  return load(data_path("anim/emotion/data/zh_emotion_lexicon.tsv"), data_path("anim/emotion/data/en_emotion_lexicon.tsv"),
              data_path("anim/emotion/data/emotion_modifiers.tsv"), data_path("anim/emotion/data/emotion_symbols.tsv"),
              data_path("anim/emotion/data/zh_emotion_classifier.tsv"));
}

EmotionAnalyzer EmotionAnalyzer::load_default_lexicon() {
  return load(data_path("anim/emotion/data/zh_emotion_lexicon.tsv"), data_path("anim/emotion/data/en_emotion_lexicon.tsv"),
              data_path("anim/emotion/data/emotion_modifiers.tsv"), data_path("anim/emotion/data/emotion_symbols.tsv"));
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
    if (kind == "zh_negator" || kind == "contrast" || kind == "rhetorical") {
      if (scale != "-" || boost != "-") throw InputError(file, n, kind + " takes no scale or boost (expected '-')");
      std::u32string w = decode_utf8(word, file, n);
      const bool hanzi = std::all_of(w.begin(), w.end(), is_hanzi);
      const bool latin = std::all_of(word.begin(), word.end(), [](char c) { return (c >= 'a' && c <= 'z') || c == ' ' || c == '\''; });
      if (kind == "zh_negator" ? !(hanzi && w.size() == 1) : !(hanzi || latin))
        throw InputError(file, n, kind + " '" + word + "' must be " + (kind == "zh_negator" ? "one Hanzi" : "Hanzi or lower-case English"));
      if (kind == "zh_negator") zh_negators_ += w;
      else (kind == "contrast" ? contrast_words_ : rhetorical_words_).push_back(std::move(w));
      return;
    }
    const bool english =
        kind == "en_negator" || kind == "en_negator_suffix" || kind == "en_intensifier";
    if (!english && kind != "zh_degree")
      throw InputError(file, n,
                       "unknown kind '" + kind + "' (expected en_negator, en_negator_suffix, " +
                           "en_intensifier, zh_degree, zh_negator, contrast or rhetorical)");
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

namespace {

// Negated cues (not happy, 不开心): happiness leans sad, anger/sadness/fear become weak relief,
// surprise fades. Only the cue's positive evidence is turned.
std::array<double, kEmotionCount> negated(const std::array<double, kEmotionCount>& raw) {
  std::array<double, kEmotionCount> v{};
  for (std::size_t e = 0; e < kEmotionCount; ++e) v[e] = std::max(raw[e], 0.0);
  const auto [h, a, sd, f, su] = std::tuple(v[0], v[1], v[2], v[3], v[4]);
  return {0.3 * (a + sd + f), 0.2 * h, 0.6 * h, 0.0, 0.3 * su};
}

bool is_clause_mark(char32_t c) {
  return std::u32string_view(U"，,。.！!？?；;…~～\n").find(c) != std::u32string_view::npos;
}

std::u32string lower_ascii(std::u32string_view s) {
  std::u32string out(s);
  for (char32_t& c : out)
    if (c >= U'A' && c <= U'Z') c += U'a' - U'A';
  return out;
}

// Occurrences of `key` in `text` that do not overlap.
int count_of(std::u32string_view text, std::u32string_view key) {
  int n = 0;
  for (auto p = text.find(key); p != std::u32string_view::npos; p = text.find(key, p + key.size())) ++n;
  return n;
}

// True when `key` occurs in `text`; an English key must stand as whole words.
bool has_word(std::u32string_view text, std::u32string_view key) {
  const bool latin = key[0] < 0x80;
  for (auto p = text.find(key); p != std::u32string_view::npos; p = text.find(key, p + 1)) {
    if (!latin) return true;
    const auto letter = [](char32_t c) { return (c >= U'a' && c <= U'z') || c == U'\''; };
    const bool left = p == 0 || !letter(text[p - 1]);
    const bool right = p + key.size() == text.size() || !letter(text[p + key.size()]);
    if (left && right) return true;
  }
  return false;
}

}  // namespace

std::vector<bool> EmotionAnalyzer::negation_scope(std::u32string_view text) const {
  std::vector<bool> in_scope(text.size(), false);
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (zh_negators_.find(text[i]) == std::u32string::npos) continue;
    for (std::size_t k = i + 1, n = 0; k < text.size() && is_hanzi(text[k]) && n < static_cast<std::size_t>(params.zh_negation_scope); ++k, ++n)
      in_scope[k] = true;
  }
  return in_scope;
}

std::vector<std::string> EmotionAnalyzer::clause_features(std::u32string_view clause) const {
  // "^" and "$" mark the clause's ends (a clause-initial 我 is not a medial one); ASCII letters
  // are lower-cased and white space is one blank, so that a key never holds a tab.
  std::u32string text = U"^" + lower_ascii(clause) + U"$";
  for (char32_t& c : text)
    if (c == U'\t' || c == U'\n' || c == U'\r' || c == U'\u3000') c = U' ';
  const std::vector<bool> in_scope = negation_scope(text);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < text.size(); ++i)
    for (std::size_t n = 1; n <= 3 && i + n <= text.size(); ++n) {
      const std::u32string_view view = std::u32string_view(text).substr(i, n);
      if (std::none_of(view.begin(), view.end(), is_hanzi)) continue;
      const std::string gram = encode_utf8(std::u32string(view));
      out.push_back("g:" + gram);
      if (in_scope[i]) out.push_back("n:" + gram);
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());  // presence, not counts
  return out;
}

void EmotionAnalyzer::score_clause(std::u32string_view text, std::array<double, kEmotionCount>& s,
                                   std::array<double, kEmotionCount>& zh, double& zh_cues,
                                   std::array<double, kEmotionCount>& classifier_sum, double& classifier_cues,
                                   double& boost) const {
  // --- Chinese: unigrams and bigrams of consecutive Hanzi; those within zh_negation_scope
  // Hanzi after a negator (not the negator's own, which were learned) are negated.
  const std::vector<bool> in_scope = negation_scope(text);
  const double all_tokens = std::accumulate(zh_tokens_.begin(), zh_tokens_.end(), 0.0);
  std::array<double, kEmotionCount> negated_cues{};
  auto add_feature = [&](const std::string& f, bool negate) {
    const auto it = zh_.find(f);
    if (it == zh_.end()) return;
    const ZhEntry& e = it->second;
    ++zh_cues;
    const double bg = std::log((e.total + kEmotionCount * params.alpha) /
                               (all_tokens + kEmotionCount * params.alpha * zh_vocab_));
    auto& target = negate ? negated_cues : s;
    for (std::size_t c = 0; c < kEmotionCount; ++c) {
      const double llr =
          std::log((e.count[c] + params.alpha) / (zh_tokens_[c] + params.alpha * zh_vocab_)) - bg;
      // Soft threshold: a cue must favour (or disfavour) an emotion by more than tau.
      const double clipped = llr > params.tau    ? llr - params.tau
                             : llr < -params.tau ? llr + params.tau
                                                 : 0.0;
      target[c] += clipped;
    }
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (!is_hanzi(text[i])) continue;
    add_feature(encode_utf8(text[i]), in_scope[i]);
    if (i + 1 < text.size() && is_hanzi(text[i + 1])) add_feature(encode_utf8(text.substr(i, 2)), in_scope[i]);
  }
  // In Chinese a negated negative cue stays negative far more often than it turns to relief
  // (没人理解我, 不想活了): only the happiness of a negated cue turns (不开心).
  std::array<double, kEmotionCount> turned = negated_cues;
  if (negated_cues[0] > 0) {
    const double h = negated_cues[0];
    turned[0] = 0, turned[1] += 0.2 * h, turned[2] += 0.6 * h;
  }
  for (std::size_t c = 0; c < kEmotionCount; ++c) s[c] += turned[c];
  for (std::size_t c = 0; c < kEmotionCount; ++c) zh[c] += s[c];
  // The trained classifier: the weights of the clause's known features, summed (analyze scales
  // them as in training, mien_emotion_classifier_train).
  if (has_classifier())
    for (const std::string& f : clause_features(text))
      if (const auto it = classifier_.find(f); it != classifier_.end()) {
        ++classifier_cues;
        for (std::size_t c = 0; c < kEmotionCount; ++c) classifier_sum[c] += it->second[c];
      }
  for (const auto& d : zh_degree_) boost += d.boost * count_of(text, d.word);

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
        v = negated(v);
        negate_left = 0;
      }
      for (std::size_t c = 0; c < kEmotionCount; ++c) s[c] += params.english_scale * mult * v[c];
    }
    mult = 1.0;
    if (negate_left > 0) --negate_left;
  }
  if (caps_words > 0) boost += 0.1;

  // --- Emoji, emoticons, repeated punctuation; rhetorical questions.
  const std::u32string lower = lower_ascii(text);
  for (const auto& [key, v] : symbols_)
    if (const int n = count_of(text, key); n > 0)
      for (std::size_t c = 0; c < kEmotionCount; ++c) s[c] += params.english_scale * n * v[c];
  for (const auto& r : rhetorical_words_)
    if (has_word(lower, r)) {
      for (std::size_t c = 0; c < kEmotionCount; ++c) s[c] += params.english_scale * rhetorical_[c];
      break;
    }

  int bangs = 0;
  for (char32_t c : text) bangs += c == U'!' || c == U'！';
  boost += 0.1 * std::min(bangs, 3);
}

void EmotionAnalyzer::finish(const std::array<double, kEmotionCount>& s, const std::array<double, kEmotionCount>& zh,
                             double zh_cues, double boost,
                             const std::optional<std::array<double, kEmotionCount>>& classifier_logits,
                             EmotionWeights& weights, double& neutral, double& intensity) const {
  // Softmax of the evidence plus the classifier's logits (its biases included), the Chinese
  // lexicon's part of the evidence kept at lexicon_share; no evidence gives uniform weights. The neutral share and the intensity stay the lexicon's: the
  // classifier, trained on emotional posts only, cannot tell neutral text (docs/emotion.md).
  std::array<double, kEmotionCount> logit{};
  for (std::size_t c = 0; c < kEmotionCount; ++c)
    logit[c] = classifier_logits ? params.beta * (s[c] - (1 - params.lexicon_share) * zh[c]) + (*classifier_logits)[c]
                                : params.beta * s[c];
  const double top = *std::max_element(logit.begin(), logit.end());
  double z = 0;
  for (std::size_t c = 0; c < kEmotionCount; ++c) z += weights[c] = std::exp(logit[c] - top);
  const double mx = *std::max_element(s.begin(), s.end());
  for (double& w : weights) w /= z;
  const double mean = std::accumulate(s.begin(), s.end(), 0.0) / kEmotionCount;
  // The Chinese lexicon's cues never cancel out on neutral text: their spread grows like a random
  // walk, so up to zh_noise * sqrt(cues) of it is no evidence of an emotion.
  const double zh_spread = *std::max_element(zh.begin(), zh.end()) - std::accumulate(zh.begin(), zh.end(), 0.0) / kEmotionCount;
  const double noise = params.zh_noise * std::sqrt(zh_cues);
  // Degree words, exclamation marks and capitals say that a line is emotional even where the
  // lexicons do not say which emotion: they count as emphasis_evidence per unit of boost.
  neutral = std::exp(-(std::max(0.0, mx - mean - std::min(zh_spread, noise)) + params.emphasis_evidence * boost) /
                     params.neutral_scale);
  const double lexical = 1.0 - std::exp(-(mx - mean) / params.e0);
  intensity = (1 - neutral) * std::clamp(lexical + (lexical > 0.05 ? boost : 0.3 * boost), 0.0, 1.0);
}

std::optional<std::array<double, kEmotionCount>> EmotionAnalyzer::classifier_logits(
    const std::array<double, kEmotionCount>& sum, double cues) const {
  if (!has_classifier() || cues <= 0) return std::nullopt;
  // A text's known features at 1 / sqrt(their number), as in training; a line's are its
  // clauses', weighted (contrast), over the whole line's number.
  std::array<double, kEmotionCount> z = classifier_bias_;
  for (std::size_t c = 0; c < kEmotionCount; ++c) z[c] += sum[c] / std::sqrt(cues);
  return z;
}

std::vector<ClauseEmotion> EmotionAnalyzer::split_clauses(std::u32string_view text) const {
  // Clauses: text up to and with a run of clause punctuation; a decimal point, an abbreviation's
  // or an initial's period is none ($3.50, Dr. Lee, J. K. Rowling).
  const auto mark = [&](std::size_t j) {
    return is_clause_mark(text[j]) && !(text[j] == U'.' && is_inner_period(text, j, abbreviations_));
  };
  std::vector<ClauseEmotion> clauses;
  for (std::size_t i = 0; i < text.size();) {
    std::size_t j = i;
    while (j < text.size() && !mark(j)) ++j;
    while (j < text.size() && mark(j)) ++j;
    ClauseEmotion c;
    c.begin = i, c.end = j;
    const std::u32string lower = lower_ascii(text.substr(i, j - i));
    if (std::any_of(contrast_words_.begin(), contrast_words_.end(), [&](const auto& w) { return has_word(lower, w); })) {
      for (ClauseEmotion& before : clauses) before.weight = std::min(before.weight, params.before_contrast);
      c.weight = params.contrast;
    }
    clauses.push_back(c);
    i = j;
  }
  return clauses;
}

EmotionAnalysis EmotionAnalyzer::analyze(std::string_view utf8, const std::string& file,
                                         int line) const {
  const std::u32string text = decode_utf8(utf8, file, line);
  EmotionAnalysis out;
  out.clauses = split_clauses(text);
  double boost = 0;
  for (ClauseEmotion& c : out.clauses) {
    const std::u32string_view clause = std::u32string_view(text).substr(c.begin, c.end - c.begin);
    double clause_boost = 0;
    score_clause(clause, c.evidence, c.zh_evidence, c.zh_cues, c.classifier_sum, c.classifier_cues, clause_boost);
    boost += clause_boost;
    finish(c.evidence, c.zh_evidence, c.zh_cues, clause_boost, classifier_logits(c.classifier_sum, c.classifier_cues),
           c.weights, c.neutral, c.intensity);
  }
  std::array<double, kEmotionCount> zh{}, classifier_sum{};
  double zh_cues = 0, classifier_cues = 0;
  for (const ClauseEmotion& c : out.clauses) {
    zh_cues += c.weight * c.weight * c.zh_cues;  // a weighted sum's variance
    classifier_cues += c.classifier_cues;
    for (std::size_t e = 0; e < kEmotionCount; ++e) {
      out.evidence[e] += c.weight * c.evidence[e], zh[e] += c.weight * c.zh_evidence[e];
      classifier_sum[e] += c.weight * c.classifier_sum[e];
    }
  }
  finish(out.evidence, zh, zh_cues, boost, classifier_logits(classifier_sum, classifier_cues), out.weights, out.neutral,
         out.intensity);
  return out;
}

}  // namespace mien::anim
