#pragma once
// English text normalisation (docs/text.md, "English"): in a line without Hanzi, numbers and
// common abbreviations are spelt out as words before the speech stage, as read_number does for
// digits in a Chinese line, so that espeak-ng speaks and `mien analyze` shows what is said.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mien::anim {

// What a stretch of text is read as: `words` (ASCII, single spaces), and the index in the text
// just past the stretch.
struct EnglishReading {
  std::u32string words;
  std::size_t end = 0;
};

// Abbreviations and their spoken forms (Mr. -> mister, St. -> saint before a name, street
// otherwise). Hand-made table anim/text/data/english_abbreviations.tsv, schema in docs/text.md.
class EnglishAbbreviations {
 public:
  // Where a row applies: anywhere; when the next word starts with a capital letter (Dr. Lee);
  // when the next word is a number (No. 5); right after a time (10:30 pm), read_english_number only.
  enum class Context { any, before_capital, before_number, after_time };

  // Throws InputError(file, line, ...) when the table is malformed.
  static EnglishAbbreviations load(const std::filesystem::path& tsv);

  // The abbreviation spelt at text[i] whose context holds there, the longest first, then in file
  // order; with `time_suffix` only the after_time rows, without it only the others. The caller
  // checks that text[i] starts a word. An abbreviation that ends in a letter must not be followed
  // by a letter or digit.
  std::optional<EnglishReading> at(std::u32string_view text, std::size_t i, bool time_suffix = false) const;

  // True when the '.' at text[j] is the last character of an abbreviation that at() reads from
  // a word start before it (Dr. Lee, e.g., No. 5; an after_time row after a digit: 5 p.m.).
  bool ends_at(std::u32string_view text, std::size_t j) const;

 private:
  struct Row {
    std::u32string spelling, spoken;
    Context context = Context::any;
  };
  std::vector<Row> rows_;  // longest spelling first, then file order
};

// Acronyms said as words (NASA, NATO) in a line with Hanzi; every other word of two or more
// capitals there is an initialism, spelt letter by letter (docs/text.md, "Latin words in a Chinese
// line"). Hand-made table anim/text/data/acronym_words.tsv.
class AcronymWords {
 public:
  // Throws InputError(file, line, ...) for a row that is not two or more ASCII capitals with a
  // non-empty why, or a duplicate.
  static AcronymWords load(const std::filesystem::path& tsv);

  // `words` (a Latin run: ASCII and Latin letters, apostrophes, hyphens, periods, single blanks)
  // with each initialism written as its letters joined by periods (NBA -> N.B.A), which
  // espeak-ng says as letter names with an initialism's stress.
  std::u32string spell_initialisms(std::u32string_view words) const;

 private:
  std::vector<std::u32string> said_as_words_;  // sorted
};

// True when the '.' at text[j] ends no clause or sentence: a decimal point between digits
// ($3.50), a period followed directly by a letter or digit (e.g, www.x.org), the period of an
// abbreviation (abbreviations.ends_at) or of an initial (a capital letter alone at a word start:
// J. K. Rowling, John F. Kennedy).
bool is_inner_period(std::u32string_view text, std::size_t j, const EnglishAbbreviations& abbreviations);

// 23 -> "twenty-three", 1005 -> "one thousand five", 1200000 -> "one million two hundred
// thousand" (American: no "and"); n below 10^15.
std::u32string english_cardinal(unsigned long long n);
// 1 -> "first", 22 -> "twenty-second", 100 -> "one hundredth".
std::u32string english_ordinal(unsigned long long n);
// A year from 1100 to 2099: 1984 -> "nineteen eighty-four", 1905 -> "nineteen oh five",
// 1900 -> "nineteen hundred", 2005 -> "two thousand five", 2024 -> "twenty twenty-four".
std::u32string english_year(unsigned n);

// Reads the number that starts at text[i] (an ASCII or full-width digit, or a currency sign
// $ £ € ¥ before one) in a line without Hanzi. The rules, first match wins (docs/text.md,
// "English"): currency amounts, times H:MM and an hour with am/pm, digit groups joined by '-'
// (phone numbers digit by digit, else a range "A to B"), ordinals 1st 2nd 3rd 4th, percentages,
// decimals, integers with or without thousands commas, four-digit years, decades (1990s), and
// digit by digit for a leading zero or more than 15 digits.
EnglishReading read_english_number(std::u32string_view text, std::size_t i, const EnglishAbbreviations& abbreviations);

}  // namespace mien::anim
