#include "anim/text/segment.h"

#include <algorithm>
#include <limits>

#include "base/input_error.h"
#include "base/tsv.h"
#include "anim/text/english.h"
#include "anim/text/pinyin.h"
#include "anim/text/spoken.h"
#include "anim/text/text_models.h"
#include "anim/text/utf8.h"

namespace mien::anim {

namespace {

constexpr char32_t kDigit[] = U"零一二三四五六七八九";

enum class Cls { hanzi, latin, digit, currency, space, comma, stop, silent, unknown };

Cls classify(char32_t raw) {
  // CJK punctuation is classified before folding so that "，" and "," both land here.
  if (is_hanzi(raw)) return Cls::hanzi;
  switch (raw) {
    case U'，': case U'、': case U'；': case U'：': case U'…': case U'—': case U'～':
      return Cls::comma;
    case U'。': case U'！': case U'？': case U'｡':
      return Cls::stop;
    case U'“': case U'”': case U'‘': case U'’': case U'（': case U'）': case U'《': case U'》':
    case U'〈': case U'〉': case U'「': case U'」': case U'『': case U'』': case U'【':
    case U'】': case U'·': case U'・': case U'•': case U'〔': case U'〕':
      return Cls::silent;
    case 0x3000: case 0x00A0:
      return Cls::space;
    case U'¥': case U'￥': case U'€': case U'£':
      return Cls::currency;
    case 0xFE0F: case 0x200D:  // emoji presentation selector, zero-width joiner (inside emoji)
      return Cls::silent;
    default:
      break;
  }
  // Emoji and pictographs are not spoken; the emotion analysis reads them.
  if ((raw >= 0x1F000 && raw <= 0x1FAFF) || raw == 0x2764) return Cls::silent;
  const char32_t c = fold_full_width(raw);
  if ((c >= U'a' && c <= U'z') || (c >= U'A' && c <= U'Z')) return Cls::latin;
  // Latin-1 Supplement and Latin Extended-A/B letters (café, naïve), not × and ÷.
  if (c >= 0xC0 && c <= 0x24F && c != 0xD7 && c != 0xF7) return Cls::latin;
  if (c >= U'0' && c <= U'9') return Cls::digit;
  if (c == U'$') return Cls::currency;
  if (c == U' ' || c == U'\t' || c == U'\r' || c == U'\n') return Cls::space;
  switch (c) {
    case U',': case U';': case U':': case U'~':
      return Cls::comma;
    case U'.': case U'!': case U'?':
      return Cls::stop;
    case U'"': case U'(': case U')': case U'[': case U']': case U'{': case U'}': case U'<':
    case U'>': case U'*': case U'/': case U'_': case U'#': case U'\'': case U'-': case U'`':
    case U'%':
      return Cls::silent;
    default:
      return Cls::unknown;
  }
}

std::u32string section(unsigned long n) {  // 0 < n < 10000
  static constexpr char32_t kUnit[] = {0, U'十', U'百', U'千'};
  std::u32string s;
  bool zero = false;
  unsigned long p = 1000;
  for (int pos = 3; pos >= 0; --pos, p /= 10) {
    const unsigned long d = n / p % 10;
    if (d == 0) {
      if (!s.empty()) zero = true;
      continue;
    }
    if (zero) s.push_back(U'零'), zero = false;
    s.push_back(kDigit[d]);
    if (pos > 0) s.push_back(kUnit[pos]);
  }
  return s;
}

// The unit a currency sign before an amount is read as (¥5 -> 五元, $5 -> 五美元).
std::u32string currency_unit(char32_t sign) {
  switch (fold_full_width(sign)) {
    case U'$': return U"美元";
    case U'€': return U"欧元";
    case U'£': return U"英镑";
    default: return U"元";  // ¥ and ￥
  }
}

bool is_ascii_digit(char32_t c) { return c >= U'0' && c <= U'9'; }

// Reads the number that starts at text[i] (a digit) in a Chinese line; `end` is set past what it
// read. The rules, in order (docs/text.md, "Numbers"): dates YYYY-MM-DD and YYYY/MM/DD, times
// H:MM[:SS], phone-like strings (digit groups joined by '-', or 11 digits starting with 1) digit
// by digit with 1 read 幺, fractions A/B, then integers and decimals by value with % read
// 百分之, a four-digit year before 年 digit by digit, and 2 before a measure word read 两.
std::u32string read_number(std::u32string_view raw, std::size_t i, std::size_t& end, const std::u32string& measure_words) {
  std::u32string f;  // folded: full-width digits and signs as ASCII
  for (char32_t c : raw) f.push_back(fold_full_width(c));
  auto digits_from = [&](std::size_t k) {
    std::size_t e = k;
    while (e < f.size() && is_ascii_digit(f[e])) ++e;
    return e;
  };
  auto value = [&](std::size_t a, std::size_t b) {
    unsigned long v = 0;
    for (std::size_t k = a; k < b; ++k) v = v * 10 + (f[k] - U'0');
    return v;
  };
  // A month, day, hour or minute: by value, leading zeros not read (03 -> 三).
  auto by_value = [&](std::size_t a, std::size_t b) {
    while (a + 1 < b && f[a] == U'0') ++a;
    return chinese_numerals(std::u32string_view(f).substr(a, b - a));
  };
  const std::size_t j = digits_from(i);

  // Dates: 2024-03-05, 2024/3/5.
  if (j - i == 4 && j < f.size() && (f[j] == U'-' || f[j] == U'/')) {
    const std::size_t m_end = digits_from(j + 1);
    if (m_end > j + 1 && m_end - j - 1 <= 2 && m_end < f.size() && f[m_end] == f[j]) {
      const std::size_t d_end = digits_from(m_end + 1);
      const unsigned long month = value(j + 1, m_end), day = value(m_end + 1, d_end);
      if (d_end > m_end + 1 && d_end - m_end - 1 <= 2 && month >= 1 && month <= 12 && day >= 1 && day <= 31) {
        end = d_end;
        return chinese_numerals(std::u32string_view(f).substr(i, 4), true) + U"年" + by_value(j + 1, m_end) + U"月" +
               by_value(m_end + 1, d_end) + U"日";
      }
    }
  }
  // Times: 10:30 -> 十点三十分, 9:05 -> 九点零五分, 10:00 -> 十点, 10:30:15 -> ...十五秒.
  if (j - i <= 2 && j < f.size() && f[j] == U':' && digits_from(j + 1) == j + 3) {
    const unsigned long h = value(i, j), m = value(j + 1, j + 3);
    if (h <= 24 && m < 60) {
      auto two_digits = [&](std::size_t a, const char32_t* unit) {
        std::u32string out = by_value(a, a + 2);
        if (f[a] == U'0') out.insert(out.begin(), U'零');
        return out + unit;
      };
      std::u32string out = by_value(i, j) + U"点";
      if (m > 0) out += two_digits(j + 1, U"分");
      end = j + 3;
      if (end < f.size() && f[end] == U':' && digits_from(end + 1) == end + 3 && value(end + 1, end + 3) < 60) {
        if (value(end + 1, end + 3) > 0) out += (m == 0 ? U"零分" : U"") + two_digits(end + 1, U"秒");
        end += 3;
      }
      return out;
    }
  }
  // Phone-like strings: digit groups joined by '-' whose first group starts with 0 (010-8888)
  // or that are three or more (138-0013-8000), and 11 digits starting with 1 (a mobile number);
  // digit by digit, 1 said yao1 as in telephone numbers.
  std::size_t phone_end = j;
  int groups = 1;
  while (phone_end + 1 < f.size() && f[phone_end] == U'-' && is_ascii_digit(f[phone_end + 1]))
    phone_end = digits_from(phone_end + 1), ++groups;
  if ((groups > 1 && (f[i] == U'0' || groups >= 3)) || (groups == 1 && j - i == 11 && f[i] == U'1')) {
    std::u32string out;
    for (std::size_t k = i; k < phone_end; ++k)
      if (is_ascii_digit(f[k])) out.push_back(f[k] == U'1' ? U'幺' : chinese_numerals(std::u32string(1, f[k]))[0]);
    end = phone_end;
    return out;
  }
  // Fractions: 3/4 -> 四分之三.
  if (j < f.size() && f[j] == U'/' && digits_from(j + 1) > j + 1) {
    const std::size_t d_end = digits_from(j + 1);
    end = d_end;
    return by_value(j + 1, d_end) + U"分之" + by_value(i, j);
  }
  // Integers and decimals.
  end = j;
  if (j + 1 < f.size() && f[j] == U'.' && is_ascii_digit(f[j + 1])) end = digits_from(j + 1);
  const bool year = j - i == 4 && end == j && j < f.size() && f[j] == U'年';
  std::u32string out = chinese_numerals(std::u32string_view(f).substr(i, end - i), year);
  if (end < f.size() && f[end] == U'%') return ++end, U"百分之" + out;
  // 两 for the number 2 before a measure word (两个), and for a leading 2 of thousands and up (两千).
  if (out == U"二" && end < f.size() && measure_words.find(f[end]) != std::u32string::npos) return U"两";
  if (!year && out.size() >= 2 && out[0] == U'二' && (out[1] == U'千' || out[1] == U'万' || out[1] == U'亿')) out[0] = U'两';
  return out;
}

}  // namespace

std::u32string load_measure_words(const std::filesystem::path& tsv) {
  std::u32string out;
  read_tsv(tsv, "the measure word table", 1, [&](const std::vector<std::string>& cols, int line_no) {
    const auto c = decode_utf8(cols[0], tsv.string(), line_no);
    if (c.size() != 1 || !is_hanzi(c[0])) throw InputError(tsv.string(), line_no, "expected one Hanzi");
    out += c;
  });
  return out;
}

bool ends_clause(std::u32string_view text, std::size_t i) {
  for (std::size_t k = i + 1; k < text.size(); ++k) {
    switch (classify(text[k])) {
      case Cls::comma: case Cls::stop: return true;
      case Cls::space: case Cls::silent: case Cls::unknown: continue;
      case Cls::hanzi: case Cls::latin: case Cls::digit: case Cls::currency: return false;
    }
  }
  return true;
}

std::u32string chinese_numerals(std::u32string_view digits, bool digit_by_digit) {
  const auto dot = digits.find(U'.');
  const std::u32string_view whole = digits.substr(0, dot);
  std::u32string out;
  auto each = [&](std::u32string_view ds) {
    for (char32_t d : ds) out.push_back(kDigit[d - U'0']);
  };
  if (digit_by_digit || whole.size() > 12 || (whole.size() > 1 && whole[0] == U'0')) {
    each(whole);
  } else {
    unsigned long long v = 0;
    for (char32_t d : whole) v = v * 10 + (d - U'0');
    if (v == 0) {
      out.push_back(U'零');
    } else {
      const unsigned long groups[] = {static_cast<unsigned long>(v / 100000000ULL),
                                      static_cast<unsigned long>(v / 10000 % 10000),
                                      static_cast<unsigned long>(v % 10000)};
      const char32_t units[] = {U'亿', U'万', 0};
      bool need_zero = false;
      for (int g = 0; g < 3; ++g) {
        if (groups[g] == 0) {
          if (!out.empty()) need_zero = true;
          continue;
        }
        if (!out.empty() && (groups[g] < 1000 || need_zero)) out.push_back(U'零');
        out += section(groups[g]);
        if (units[g]) out.push_back(units[g]);
        need_zero = false;
      }
      if (out.size() >= 2 && out[0] == U'一' && out[1] == U'十') out.erase(0, 1);
    }
  }
  if (dot != std::u32string_view::npos && dot + 1 < digits.size()) {
    out.push_back(U'点');
    each(digits.substr(dot + 1));
  }
  return out;
}

std::vector<TextRun> segment_line(const TextModels& models, std::string_view utf8_line, const std::string& file, int line,
                                  std::span<const ExplicitPause> pauses) {
  const std::u32string text = decode_utf8(utf8_line, file, line);
  std::vector<Cls> cls(text.size());
  bool chinese_line = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    cls[i] = classify(text[i]);
    if (cls[i] == Cls::unknown)
      throw InputError(file, line,
                       "unsupported character " + codepoint_name(text[i]) + " '" +
                           encode_utf8(text[i]) + "' at column " + std::to_string(i + 1));
    if (cls[i] == Cls::hanzi) {
      // Spoken as silence otherwise: the text would lose a syllable without a word.
      if (!has_reading(models.polyphones, text[i]))
        throw InputError(file, line,
                         "no pinyin reading for " + codepoint_name(text[i]) + " '" + encode_utf8(text[i]) +
                             "' at column " + std::to_string(i + 1) + " (the pinyin tables have none)");
      chinese_line = true;
    }
  }

  // Hanzi runs are built in `context` (the line with digits rewritten), so that polyphones at
  // a run's edge still see the punctuation beside them, as in training.
  std::u32string context;
  struct Pending {
    std::size_t start;  // index into context
    std::size_t length;
  };
  std::vector<TextRun> runs;
  std::vector<Pending> hanzi_spans;  // parallel to the Hanzi entries in runs
  std::vector<std::size_t> hanzi_run_index;
  std::u32string latin;  // the open Latin run, if any
  int latin_column = 0;
  std::size_t latin_end = 0;  // index in `text` just past the open Latin run's last character
  bool latin_space = false;

  auto close_latin = [&] {
    if (latin.empty()) return;
    TextRun r;
    r.kind = RunKind::latin;
    // In a Chinese line an initialism is spelt out (NBA -> N.B.A); an English line's capitals
    // stay as written (espeak's own reading of them is what English lines have always had).
    r.text = encode_utf8(chinese_line ? models.acronym_words.spell_initialisms(latin) : latin);
    const std::size_t first = static_cast<std::size_t>(latin_column - 1);
    r.written = encode_utf8(std::u32string_view(text).substr(first, latin_end - first));
    r.column = latin_column;
    runs.push_back(std::move(r));
    latin.clear();
    latin_space = false;
  };
  auto hanzi_append = [&](std::u32string_view chars, int column) {
    const bool open = !runs.empty() && runs.back().kind == RunKind::hanzi && latin.empty();
    if (!open) {
      TextRun r;
      r.kind = RunKind::hanzi;
      r.column = column;
      runs.push_back(std::move(r));
      hanzi_spans.push_back({context.size(), 0});
      hanzi_run_index.push_back(runs.size() - 1);
    }
    context += chars;
    hanzi_spans.back().length += chars.size();
  };
  auto pause = [&](PauseKind kind, int column, double seconds = 0.0) {
    close_latin();
    if (!runs.empty() && runs.back().kind == RunKind::pause) {
      // "！？" or "，。": one pause, the longer kind wins; a spelled length replaces the
      // punctuation's, and spelled lengths that meet add up.
      TextRun& last = runs.back();
      if (kind == PauseKind::spelled) last.seconds = (last.pause == PauseKind::spelled ? last.seconds : 0.0) + seconds;
      if (kind > last.pause) last.pause = kind;
      return;
    }
    TextRun r;
    r.kind = RunKind::pause;
    r.pause = kind;
    r.seconds = seconds;
    r.column = column;
    runs.push_back(std::move(r));
  };
  // English lines: a number or an abbreviation spelt out (english.h) ending at text[end - 1],
  // words of their own in the Latin run. A period that ends it at the line's end also ends the
  // sentence (etc.); elsewhere it does not (Dr. Lee).
  auto latin_words = [&](const EnglishReading& reading, int column) {
    if (latin.empty()) latin_column = column;
    else latin.push_back(U' ');
    latin += reading.words;
    latin_end = reading.end;
    context += reading.words;
    latin_space = true;  // what follows is another word (5km)
    if (text[reading.end - 1] == U'.' &&
        std::all_of(text.begin() + static_cast<long>(reading.end), text.end(),
                    [](char32_t c) { return classify(c) == Cls::space || classify(c) == Cls::silent; }))
      pause(PauseKind::sentence_end, static_cast<int>(reading.end));
  };
  std::size_t next_pause = 0;
  auto spelled_pauses_before = [&](std::size_t position) {
    for (; next_pause < pauses.size() && pauses[next_pause].position <= position; ++next_pause)
      pause(PauseKind::spelled, static_cast<int>(position) + 1, pauses[next_pause].seconds);
  };

  for (std::size_t i = 0; i < text.size(); ++i) {
    spelled_pauses_before(i);
    const int column = static_cast<int>(i) + 1;
    const char32_t c = fold_full_width(text[i]);
    switch (cls[i]) {
      case Cls::hanzi:
        close_latin();
        hanzi_append(std::u32string_view(&text[i], 1), column);
        continue;
      case Cls::digit:
        if (chinese_line) {
          std::size_t end = i;
          const std::u32string numerals = read_number(text, i, end, models.measure_words);
          close_latin();
          hanzi_append(numerals, column);
          i = end - 1;
          continue;
        }
        {
          const EnglishReading reading = read_english_number(text, i, models.english_abbreviations);
          latin_words(reading, column);
          i = reading.end - 1;
          continue;
        }
      case Cls::currency:
        if (chinese_line && i + 1 < text.size() && cls[i + 1] == Cls::digit) {
          std::size_t end = i + 1;
          const std::u32string numerals = read_number(text, i + 1, end, models.measure_words) + currency_unit(text[i]);
          close_latin();
          hanzi_append(numerals, column);
          i = end - 1;
          continue;
        }
        if (chinese_line) break;  // a symbol without an amount is not read
        if (i + 1 < text.size() && cls[i + 1] == Cls::digit) {
          const EnglishReading reading = read_english_number(text, i, models.english_abbreviations);
          latin_words(reading, column);
          i = reading.end - 1;
          continue;
        }
        [[fallthrough]];
      case Cls::latin:
        // An abbreviation at the start of a word of an English line (Mr., e.g.).
        if (!chinese_line && (i == 0 || (cls[i - 1] != Cls::latin && cls[i - 1] != Cls::digit && text[i - 1] != U'\'' &&
                                         text[i - 1] != U'’')))
          if (const auto reading = models.english_abbreviations.at(text, i)) {
            latin_words(*reading, column);
            i = reading->end - 1;
            continue;
          }
        if (latin.empty()) latin_column = column;
        else if (latin_space) latin.push_back(U' ');
        latin_space = false;
        latin.push_back(c);
        latin_end = i + 1;
        context.push_back(c);
        continue;
      case Cls::space:
        if (!latin.empty()) latin_space = true;
        continue;
      case Cls::silent:
        // An apostrophe inside a Latin word (don't) belongs to the word.
        if ((c == U'\'' || text[i] == U'’' || c == U'-') && !latin.empty() && !latin_space &&
            i + 1 < text.size() && cls[i + 1] == Cls::latin) {
          latin.push_back(c == U'-' ? U'-' : U'\'');
          latin_end = i + 1;
        } else if (!latin.empty()) {
          latin_space = true;
        }
        continue;
      case Cls::comma:
        pause(text[i] == U'…' ? PauseKind::ellipsis : PauseKind::comma, column);
        context.push_back(text[i]);
        continue;
      case Cls::stop:
        // "3.5" in a Latin line, or an abbreviation's dot inside a word, is not a sentence end.
        if (c == U'.' && !latin.empty() && !latin_space && i + 1 < text.size() &&
            (cls[i + 1] == Cls::digit || cls[i + 1] == Cls::latin)) {
          latin.push_back(U'.');
          latin_end = i + 1;
          continue;
        }
        // "..." (three dots or more) trails off: an ellipsis, one pause.
        if (c == U'.' && i + 2 < text.size() && text[i + 1] == U'.' && text[i + 2] == U'.') {
          pause(PauseKind::ellipsis, column);
          while (i + 1 < text.size() && text[i + 1] == U'.') context.push_back(text[i++]);
        } else {
          pause(PauseKind::sentence_end, column);
        }
        context.push_back(text[i]);
        continue;
      case Cls::unknown:
        break;
    }
  }
  spelled_pauses_before(std::numeric_limits<std::size_t>::max());  // at the end, or past it
  close_latin();

  const std::vector<Word> words = models.lexicon.segment(context);
  const std::vector<std::string> readings = lexical_readings(models, context, words);
  const std::vector<std::string> spoken = spoken_readings(models.neutral_tone_words, context, words, readings);
  for (std::size_t h = 0; h < hanzi_spans.size(); ++h) {
    TextRun& r = runs[hanzi_run_index[h]];
    const auto [start, length] = hanzi_spans[h];
    r.text = encode_utf8(std::u32string_view(context).substr(start, length));
    r.pinyin.assign(readings.begin() + static_cast<long>(start), readings.begin() + static_cast<long>(start + length));
    r.spoken.assign(spoken.begin() + static_cast<long>(start), spoken.begin() + static_cast<long>(start + length));
  }
  return runs;
}

}  // namespace mien::anim
