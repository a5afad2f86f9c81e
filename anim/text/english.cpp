#include "anim/text/english.h"

#include <algorithm>
#include <array>

#include "base/input_error.h"
#include "base/tsv.h"
#include "anim/text/utf8.h"

namespace mien::anim {

namespace {

constexpr std::array<const char32_t*, 20> kOnes = {
    U"zero",    U"one",     U"two",       U"three",    U"four",     U"five",    U"six",
    U"seven",   U"eight",   U"nine",      U"ten",      U"eleven",   U"twelve",  U"thirteen",
    U"fourteen", U"fifteen", U"sixteen",  U"seventeen", U"eighteen", U"nineteen"};
constexpr std::array<const char32_t*, 10> kTens = {U"",      U"",      U"twenty",  U"thirty", U"forty",
                                                   U"fifty", U"sixty", U"seventy", U"eighty", U"ninety"};
constexpr std::array<const char32_t*, 5> kScales = {U"", U"thousand", U"million", U"billion", U"trillion"};
// Digits read by value up to 999 trillion (kScales); a longer string is read digit by digit.
constexpr std::size_t kMaxValueDigits = 15;

bool is_digit(char32_t c) { return c >= U'0' && c <= U'9'; }
bool is_letter(char32_t c) { return (c >= U'a' && c <= U'z') || (c >= U'A' && c <= U'Z'); }
char32_t lower(char32_t c) { return c >= U'A' && c <= U'Z' ? c + (U'a' - U'A') : c; }

std::u32string below_thousand(unsigned n) {  // 0 < n < 1000
  std::u32string s;
  if (n >= 100) {
    s = kOnes[n / 100];
    s += U" hundred";
    n %= 100;
    if (n > 0) s += U' ';
  }
  if (n >= 20) {
    s += kTens[n / 10];
    if (n % 10 > 0) s += std::u32string(U"-") + kOnes[n % 10];
  } else if (n > 0) {
    s += kOnes[n];
  }
  return s;
}

std::u32string digit_by_digit(std::u32string_view digits) {
  std::u32string out;
  for (char32_t d : digits)
    if (is_digit(d)) {
      if (!out.empty()) out += U' ';
      out += kOnes[d - U'0'];
    }
  return out;
}

// The last word of `words` (after its last blank or hyphen) changed by `change`.
template <class Change>
std::u32string with_last_word(std::u32string words, Change&& change) {
  const std::size_t cut = words.find_last_of(U" -") + 1;  // npos + 1 == 0
  return words.substr(0, cut) + change(words.substr(cut));
}

// Decades: "nineties", "sixes", "hundreds".
std::u32string plural(const std::u32string& words) {
  return with_last_word(words, [](const std::u32string& w) {
    if (w.back() == U'y') return w.substr(0, w.size() - 1) + U"ies";
    if (w.back() == U'x') return w + U"es";
    return w + U"s";
  });
}

// A number written with optional thousands commas and an optional decimal part.
struct Amount {
  std::u32string digits;    // the integer digits, commas left out
  std::u32string fraction;  // the digits after the point, or empty
  bool grouped = false;     // written with thousands commas (1,000)
  std::size_t end = 0;
  unsigned long long value() const {
    unsigned long long v = 0;
    for (char32_t d : digits) v = v * 10 + (d - U'0');
    return v;
  }
  bool by_value() const {
    return digits.size() <= kMaxValueDigits && (grouped || digits.size() == 1 || digits[0] != U'0');
  }
};

std::size_t digits_from(std::u32string_view f, std::size_t k) {
  while (k < f.size() && is_digit(f[k])) ++k;
  return k;
}

Amount parse_amount(std::u32string_view f, std::size_t k) {
  Amount a;
  std::size_t e = digits_from(f, k);
  a.digits = f.substr(k, e - k);
  // Thousands groups: a comma and exactly three digits ("1,000,000", not "1,2" or "1, 2").
  if (a.digits.size() <= 3)
    while (e + 3 < f.size() && f[e] == U',' && digits_from(f, e + 1) == e + 4) {
      a.digits += f.substr(e + 1, 3);
      a.grouped = true;
      e += 4;
    }
  if (e + 1 < f.size() && f[e] == U'.' && is_digit(f[e + 1])) {
    const std::size_t fe = digits_from(f, e + 1);
    a.fraction = f.substr(e + 1, fe - e - 1);
    e = fe;
  }
  a.end = e;
  return a;
}

std::u32string amount_words(const Amount& a) {
  std::u32string out = a.by_value() ? english_cardinal(a.value()) : digit_by_digit(a.digits);
  if (!a.fraction.empty()) out += U" point " + digit_by_digit(a.fraction);
  return out;
}

// Four digits from 1100 to 2099, the years english_year reads.
bool is_year(std::u32string_view digits) {
  Amount a;
  a.digits = digits;
  return digits.size() == 4 && a.value() >= 1100 && a.value() <= 2099;
}

// An integer of a range: a year where it looks like one (1990-1995), else by value.
std::u32string group_words(std::u32string_view digits) {
  Amount a;
  a.digits = digits;
  return is_year(digits) ? english_year(static_cast<unsigned>(a.value())) : amount_words(a);
}

struct Currency {
  const char32_t *one, *many, *sub_one, *sub_many;  // no subunit: sub_one is null
};

std::optional<Currency> currency(char32_t c) {
  switch (c) {
    case U'$': return Currency{U"dollar", U"dollars", U"cent", U"cents"};
    case U'€': return Currency{U"euro", U"euros", U"cent", U"cents"};
    case U'£': case U'￡': return Currency{U"pound", U"pounds", U"penny", U"pence"};
    case U'¥': case U'￥': return Currency{U"yen", U"yen", nullptr, nullptr};
    default: return std::nullopt;
  }
}

// "$1.5 million": the scale word after an amount, and the index past it.
std::optional<std::pair<std::u32string, std::size_t>> scale_word(std::u32string_view f, std::size_t k) {
  if (k >= f.size() || f[k] != U' ') return std::nullopt;
  std::size_t e = k + 1;
  while (e < f.size() && is_letter(f[e])) ++e;
  std::u32string word;
  for (std::size_t p = k + 1; p < e; ++p) word.push_back(lower(f[p]));
  for (std::size_t s = 1; s < kScales.size(); ++s)
    if (word == kScales[s]) return std::pair{word, e};
  return std::nullopt;
}

EnglishReading read_currency(std::u32string_view f, std::size_t i, const Currency& c) {
  const Amount a = parse_amount(f, i + 1);
  if (const auto scale = scale_word(f, a.end)) return {amount_words(a) + U" " + scale->first + U" " + c.many, scale->second};
  auto named = [](unsigned long long n, const char32_t* one, const char32_t* many) {
    return english_cardinal(n) + U" " + (n == 1 ? one : many);
  };
  if (a.fraction.size() == 2 && c.sub_one && a.by_value()) {  // $3.50: dollars and cents
    const unsigned long long main = a.value(), sub = (a.fraction[0] - U'0') * 10ULL + (a.fraction[1] - U'0');
    if (sub == 0) return {named(main, c.one, c.many), a.end};
    if (main == 0) return {named(sub, c.sub_one, c.sub_many), a.end};
    return {named(main, c.one, c.many) + U" and " + named(sub, c.sub_one, c.sub_many), a.end};
  }
  const bool one = a.fraction.empty() && a.by_value() && a.value() == 1;
  return {amount_words(a) + U" " + (one ? c.one : c.many), a.end};
}

// The am/pm after a time or an hour ("10:30 pm", "5pm"): at most one blank before it.
std::optional<EnglishReading> time_suffix(std::u32string_view f, std::size_t k, const EnglishAbbreviations& abbreviations) {
  if (k < f.size() && f[k] == U' ') ++k;
  return abbreviations.at(f, k, true);
}

}  // namespace

std::u32string english_cardinal(unsigned long long n) {
  if (n == 0) return kOnes[0];
  std::u32string out;
  for (std::size_t scale = 0; n > 0; ++scale, n /= 1000) {
    const auto part = static_cast<unsigned>(n % 1000);
    if (part == 0) continue;
    std::u32string words = below_thousand(part);
    if (scale > 0) words += U" " + std::u32string(kScales[scale]);
    out = out.empty() ? words : words + U" " + out;
  }
  return out;
}

std::u32string english_ordinal(unsigned long long n) {
  return with_last_word(english_cardinal(n), [](const std::u32string& w) -> std::u32string {
    if (w == U"one") return U"first";
    if (w == U"two") return U"second";
    if (w == U"three") return U"third";
    if (w == U"five") return U"fifth";
    if (w == U"eight") return U"eighth";
    if (w == U"nine") return U"ninth";
    if (w == U"twelve") return U"twelfth";
    if (w.back() == U'y') return w.substr(0, w.size() - 1) + U"ieth";
    return w + U"th";
  });
}

std::u32string english_year(unsigned n) {
  const unsigned century = n / 100, rest = n % 100;
  if (n >= 2000 && n < 2010) return english_cardinal(n);  // two thousand, two thousand five
  if (rest == 0) return english_cardinal(century) + U" hundred";
  if (rest < 10) return english_cardinal(century) + U" oh " + kOnes[rest];
  return english_cardinal(century) + U" " + english_cardinal(rest);
}

EnglishAbbreviations EnglishAbbreviations::load(const std::filesystem::path& tsv) {
  EnglishAbbreviations out;
  const std::string file = tsv.string();
  read_tsv(tsv, "the English abbreviation table", 3, [&](const std::vector<std::string>& cols, int n) {
    Row r;
    r.spelling = decode_utf8(cols[0], file, n);
    r.spoken = decode_utf8(cols[1], file, n);
    if (r.spelling.empty() || !is_letter(r.spelling[0]) ||
        !std::all_of(r.spelling.begin(), r.spelling.end(), [](char32_t c) { return is_letter(c) || c == U'.'; }))
      throw InputError(file, n, "abbreviation '" + cols[0] + "' must be ASCII letters and periods, starting with a letter");
    const bool spoken_ok = !r.spoken.empty() && is_letter(r.spoken.front()) && is_letter(r.spoken.back()) &&
                           r.spoken.find(U"  ") == std::u32string::npos &&
                           std::all_of(r.spoken.begin(), r.spoken.end(), [](char32_t c) {
                             return is_letter(c) || c == U' ' || c == U'\'' || c == U'-';
                           });
    if (!spoken_ok)
      throw InputError(file, n, "spoken form '" + cols[1] + "' must be words of ASCII letters separated by single blanks");
    if (cols[2] == "any") r.context = Context::any;
    else if (cols[2] == "before_capital") r.context = Context::before_capital;
    else if (cols[2] == "before_number") r.context = Context::before_number;
    else if (cols[2] == "after_time") r.context = Context::after_time;
    else throw InputError(file, n, "unknown context '" + cols[2] + "' (any, before_capital, before_number, after_time)");
    for (const Row& o : out.rows_)
      if (o.spelling == r.spelling && o.context == r.context)
        throw InputError(file, n, "duplicate abbreviation '" + cols[0] + "' in context " + cols[2]);
    out.rows_.push_back(std::move(r));
  });
  std::stable_sort(out.rows_.begin(), out.rows_.end(),
                   [](const Row& a, const Row& b) { return a.spelling.size() > b.spelling.size(); });
  return out;
}

std::optional<EnglishReading> EnglishAbbreviations::at(std::u32string_view text, std::size_t i, bool time_suffix) const {
  for (const Row& r : rows_) {
    if ((r.context == Context::after_time) != time_suffix) continue;
    if (text.substr(i, r.spelling.size()) != r.spelling) continue;
    const std::size_t end = i + r.spelling.size();
    if (is_letter(r.spelling.back()) && end < text.size() &&
        (is_letter(fold_full_width(text[end])) || is_digit(fold_full_width(text[end]))))
      continue;
    std::size_t next = end;
    while (next < text.size() && text[next] == U' ') ++next;
    const char32_t c = next < text.size() ? fold_full_width(text[next]) : 0;
    if (r.context == Context::before_capital && !(c >= U'A' && c <= U'Z')) continue;
    if (r.context == Context::before_number && !is_digit(c)) continue;
    return EnglishReading{r.spoken, end};
  }
  return std::nullopt;
}

EnglishReading read_english_number(std::u32string_view text, std::size_t i, const EnglishAbbreviations& abbreviations) {
  std::u32string f;  // folded: full-width digits and signs as ASCII
  for (char32_t c : text) f.push_back(fold_full_width(c));
  if (const auto c = currency(f[i])) return read_currency(f, i, *c);

  const std::size_t e = digits_from(f, i);
  const std::u32string_view digits = std::u32string_view(f).substr(i, e - i);
  // Times: 10:30 -> "ten thirty", 9:05 -> "nine oh five", 10:00 -> "ten o'clock", 14:00 ->
  // "fourteen hundred"; an hour with am/pm (5pm, 10:30 a.m.) takes the table's spoken am/pm.
  if (digits.size() <= 2 && e + 2 < f.size() && f[e] == U':' && digits_from(f, e + 1) == e + 3) {
    const unsigned h = static_cast<unsigned>(parse_amount(f, i).value());
    const unsigned m = (f[e + 1] - U'0') * 10 + (f[e + 2] - U'0');
    if (h <= 24 && m < 60) {
      const auto suffix = time_suffix(f, e + 3, abbreviations);
      std::u32string out = english_cardinal(h);
      if (m > 0) out += m < 10 ? U" oh " + std::u32string(kOnes[m]) : U" " + english_cardinal(m);
      else if (!suffix) out += h >= 1 && h <= 12 ? U" o'clock" : U" hundred";
      if (suffix) return {out + U" " + suffix->words, suffix->end};
      return {out, e + 3};
    }
  }
  if (digits.size() <= 2) {
    const auto h = parse_amount(f, i);
    if (h.fraction.empty() && h.value() >= 1 && h.value() <= 12)
      if (const auto suffix = time_suffix(f, e, abbreviations))
        return {english_cardinal(h.value()) + U" " + suffix->words, suffix->end};
  }
  // Digit groups joined by '-': a telephone number digit by digit (three groups or more, seven
  // digits or more, or a leading zero: 555-0199, 020-7946-0018), else a range (1990-1995, 10-20).
  {
    std::vector<std::u32string_view> groups{digits};
    std::size_t p = e, total = digits.size();
    while (p + 1 < f.size() && f[p] == U'-' && is_digit(f[p + 1])) {
      const std::size_t q = digits_from(f, p + 1);
      groups.push_back(std::u32string_view(f).substr(p + 1, q - p - 1));
      total += q - p - 1;
      p = q;
    }
    const auto range = [&] { return EnglishReading{group_words(groups[0]) + U" to " + group_words(groups[1]), p}; };
    if (groups.size() == 2 && is_year(groups[0]) && is_year(groups[1])) return range();
    if (groups.size() >= 3 || (groups.size() == 2 && (total >= 7 || f[i] == U'0')))
      return {digit_by_digit(std::u32string_view(f).substr(i, p - i)), p};
    if (groups.size() == 2) return range();
  }
  // Ordinals: 1st, 22nd, 3rd, 100th.
  if (digits.size() <= kMaxValueDigits && e + 1 < f.size() && (e + 2 == f.size() || !is_letter(f[e + 2]))) {
    const std::u32string suffix{lower(f[e]), lower(f[e + 1])};
    if (suffix == U"st" || suffix == U"nd" || suffix == U"rd" || suffix == U"th")
      return {english_ordinal(parse_amount(f, i).value()), e + 2};
  }
  const Amount a = parse_amount(f, i);
  if (a.end < f.size() && f[a.end] == U'%') return {amount_words(a) + U" percent", a.end + 1};
  const bool plain = !a.grouped && a.fraction.empty() && a.by_value();
  // A decade: 1990s, 80s.
  const bool decade = a.end < f.size() && f[a.end] == U's' && (a.end + 1 == f.size() || !is_letter(f[a.end + 1]));
  const unsigned long long v = a.value();
  if (plain && is_year(a.digits)) {
    const std::u32string year = english_year(static_cast<unsigned>(v));
    return decade ? EnglishReading{plural(year), a.end + 1} : EnglishReading{year, a.end};
  }
  if (plain && decade && a.digits.size() == 2 && v % 10 == 0 && v >= 10) return {plural(english_cardinal(v)), a.end + 1};
  return {amount_words(a), a.end};
}

bool EnglishAbbreviations::ends_at(std::u32string_view text, std::size_t j) const {
  std::size_t longest = 0;
  for (const Row& r : rows_) longest = std::max(longest, r.spelling.size());
  for (std::size_t start = j + 1 > longest ? j + 1 - longest : 0; start <= j; ++start) {
    if (start > 0 && (is_letter(text[start - 1]) || text[start - 1] == U'.')) continue;  // not a word start
    std::size_t before = start;
    while (before > 0 && text[before - 1] == U' ') --before;
    const bool after_digit = before > 0 && is_digit(fold_full_width(text[before - 1]));
    for (const bool time_suffix : {false, true}) {
      if (time_suffix && !after_digit) continue;
      const auto reading = at(text, start, time_suffix);
      if (reading && reading->end == j + 1) return true;
    }
  }
  return false;
}

bool is_inner_period(std::u32string_view text, std::size_t j, const EnglishAbbreviations& abbreviations) {
  const auto letter_or_digit = [](char32_t c) { return is_letter(fold_full_width(c)) || is_digit(fold_full_width(c)); };
  if (j + 1 < text.size() && letter_or_digit(text[j + 1])) return true;
  const bool initial = j >= 1 && text[j - 1] >= U'A' && text[j - 1] <= U'Z' && (j == 1 || !is_letter(text[j - 2]));
  return initial || abbreviations.ends_at(text, j);
}

AcronymWords AcronymWords::load(const std::filesystem::path& tsv) {
  AcronymWords out;
  read_tsv(tsv, "the acronym table", 2, [&](const std::vector<std::string>& cols, int line_no) {
    const std::u32string word = decode_utf8(cols[0], tsv.string(), line_no);
    if (word.size() < 2 || !std::all_of(word.begin(), word.end(), [](char32_t c) { return c >= U'A' && c <= U'Z'; }))
      throw InputError(tsv.string(), line_no, "an acronym is two or more capitals A-Z, got '" + cols[0] + "'");
    if (cols[1].empty()) throw InputError(tsv.string(), line_no, "empty why");
    if (std::find(out.said_as_words_.begin(), out.said_as_words_.end(), word) != out.said_as_words_.end())
      throw InputError(tsv.string(), line_no, "duplicate acronym '" + cols[0] + "'");
    out.said_as_words_.push_back(word);
  });
  std::sort(out.said_as_words_.begin(), out.said_as_words_.end());
  return out;
}

std::u32string AcronymWords::spell_initialisms(std::u32string_view words) const {
  std::u32string out;
  for (std::size_t i = 0; i < words.size();) {
    const std::size_t end = std::min(words.find(U' ', i), words.size());
    const std::u32string_view word = words.substr(i, end - i);
    const bool initialism = word.size() >= 2 &&
                            std::all_of(word.begin(), word.end(), [](char32_t c) { return c >= U'A' && c <= U'Z'; }) &&
                            !std::binary_search(said_as_words_.begin(), said_as_words_.end(), word);
    if (!out.empty()) out.push_back(U' ');
    for (std::size_t k = 0; k < word.size(); ++k) {
      if (initialism && k > 0) out.push_back(U'.');  // no final period: espeak would end a sentence
      out.push_back(word[k]);
    }
    i = end + 1;
  }
  return out;
}

}  // namespace mien::anim
