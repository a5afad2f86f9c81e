#pragma once
// Splits one script line into runs: Hanzi runs (with numbered pinyin), Latin runs (left as
// text for the speech stage) and pauses (comma-length or sentence end). Digits in a line that
// holds any Hanzi are rewritten as Chinese numerals inside the Hanzi run; in a line without
// Hanzi they stay in the Latin run. Quotes and brackets are dropped silently. Any other
// character (emoji, Cyrillic, ...) is rejected.
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mien::anim {

struct TextModels;  // text_models.h

enum class RunKind { hanzi, latin, pause };
// In the order a merged pause keeps the longer of: "，。" is a sentence end, "。……" an ellipsis.
// `spelled`: an explicit [pause 0.8s] of the script (docs/script.md), its length in TextRun::seconds.
enum class PauseKind { none, comma, sentence_end, ellipsis, spelled };

// A pause the script spells out: `seconds` of silence before the code point at `position`
// (0-based, in the line's text; the text's length for the line's end).
struct ExplicitPause {
  std::size_t position;
  double seconds;
};

struct TextRun {
  RunKind kind = RunKind::hanzi;
  std::string text;  // UTF-8, what is said; Hanzi runs hold digits already rewritten ("3" -> "三"),
                     // Latin runs numbers spelt out (English lines) or initialisms spelt (Chinese: N.B.A)
  std::string written;  // Latin runs: the run as the line writes it, from `column` ("NBA", "$3.50")
  int column = 0;    // 1-based code-point column of the run's first character in the line
  PauseKind pause = PauseKind::none;  // pause runs only
  double seconds = 0.0;  // PauseKind::spelled only: the length the script gave (summed when several meet)
  // Hanzi runs: one numbered syllable per character of `text` (lexical tones; a sentence-final
  // particle that ends a clause takes tone 5, see FinalParticles in pinyin.h).
  std::vector<std::string> pinyin;
  // Hanzi runs, same length as pinyin: the syllables said (spoken_readings in spoken.h: neutral
  // tones, 一/不 sandhi, 3-3 sandhi by prosodic word). The speech stage speaks these.
  std::vector<std::string> spoken;
};

// Segments `utf8_line`, reading its Hanzi with `models`. `pauses` (in position order) become
// spelled pause runs; a spelled pause next to punctuation replaces the punctuation's pause.
// "…", "……" and "..." make an ellipsis pause. Throws InputError(file, line, ...) on invalid UTF-8
// ("invalid UTF-8 at byte N") or on an unsupported character
// ("unsupported character U+XXXX 'c' at column N", N 1-based in code points) or a Hanzi
// without a pinyin reading ("no pinyin reading for U+XXXX 'c' at column N ...").
std::vector<TextRun> segment_line(const TextModels& models, std::string_view utf8_line, const std::string& file, int line,
                                  std::span<const ExplicitPause> pauses = {});

// The measure words after which the number 2 is read 两 (两个, 两本): one Hanzi a row
// (anim/text/data/measure_words.tsv); throws InputError naming the file and line.
std::u32string load_measure_words(const std::filesystem::path& tsv);

// True when text[i] ends a clause: only spaces, quotes, brackets and characters segment_line
// rejects stand between it and the end of `text` or the next comma or sentence-end mark (the
// characters that make a pause run). A Hanzi, Latin letter or digit in between means it does not.
bool ends_clause(std::u32string_view text, std::size_t i);

// Chinese reading of a digit string with an optional ".digits" part: "3" -> "三",
// "15" -> "十五", "105" -> "一百零五", "2024" -> "二千零二十四" (二, never 两), "3.14" -> "三点一四".
// Digit by digit ("007" -> "零零七") for a leading zero or more than 12 integer digits, and
// when `digit_by_digit` is set (years: four digits before 年).
std::u32string chinese_numerals(std::u32string_view digits, bool digit_by_digit = false);

}  // namespace mien::anim
