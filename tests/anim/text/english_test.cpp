// English text normalisation in lines without Hanzi, one test per rule (docs/text.md, "English").
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/anim/text/loaded_text_models.h"

#include "anim/text/english.h"
#include "anim/text/segment.h"
#include "anim/text/utf8.h"
#include "base/input_error.h"

using namespace mien;
using namespace mien::anim;

namespace {

// The line as it is said: Latin runs' text, "/" for a pause.
std::string said(const std::string& line) {
  std::string out;
  for (const TextRun& r : segment_line(text_models(), line, "f", 1)) {
    if (!out.empty()) out += ' ';
    out += r.kind == RunKind::pause ? "/" : r.text;
  }
  return out;
}

std::string utf8(const std::u32string& s) { return encode_utf8(s); }

}  // namespace

TEST(English, Cardinals) {
  EXPECT_EQ(utf8(english_cardinal(0)), "zero");
  EXPECT_EQ(utf8(english_cardinal(13)), "thirteen");
  EXPECT_EQ(utf8(english_cardinal(40)), "forty");
  EXPECT_EQ(utf8(english_cardinal(105)), "one hundred five");
  EXPECT_EQ(utf8(english_cardinal(1200345)), "one million two hundred thousand three hundred forty-five");
  EXPECT_EQ(said("I have 23 cats."), "I have twenty-three cats /");
  EXPECT_EQ(said("About 1,000,000 people"), "About one million people");
  EXPECT_EQ(said("1, 2, 3"), "one / two / three");  // a comma and a blank is a list, not a thousands group
}

TEST(English, LeadingZeroOrVeryLongDigitByDigit) {
  EXPECT_EQ(said("Agent 007"), "Agent zero zero seven");
  EXPECT_EQ(said("Code 1234567890123456"), "Code one two three four five six seven eight nine zero one two three four five six");
}

TEST(English, Decimals) {
  EXPECT_EQ(said("Pi is 3.14."), "Pi is three point one four /");
  EXPECT_EQ(said("It is 0.5 m"), "It is zero point five m");
}

TEST(English, Ordinals) {
  EXPECT_EQ(said("the 1st, 2nd, 3rd and 4th"), "the first / second / third and fourth");
  EXPECT_EQ(said("her 21st and 112th"), "her twenty-first and one hundred twelfth");
  EXPECT_EQ(said("the 20TH time"), "the twentieth time");
  EXPECT_EQ(said("page 5th"), "page fifth");
}

TEST(English, Years) {
  EXPECT_EQ(said("In 1984 we met"), "In nineteen eighty-four we met");
  EXPECT_EQ(said("1905, 1900, 2000, 2005, 2010, 2024"),
            "nineteen oh five / nineteen hundred / two thousand / two thousand five / twenty ten / twenty twenty-four");
  EXPECT_EQ(said("Only 3000 left"), "Only three thousand left");  // outside 1100-2099: a count
  EXPECT_EQ(said("Over 1,500 people"), "Over one thousand five hundred people");  // a comma: a count
}

TEST(English, Decades) {
  EXPECT_EQ(said("the 1990s and the 80s"), "the nineteen nineties and the eighties");
  EXPECT_EQ(said("the 1900s"), "the nineteen hundreds");
}

TEST(English, Percentages) {
  EXPECT_EQ(said("up 12.5% today"), "up twelve point five percent today");
  EXPECT_EQ(said("up ５０％"), "up fifty percent");  // full-width forms
}

TEST(English, Currency) {
  EXPECT_EQ(said("It costs $3.50"), "It costs three dollars and fifty cents");
  EXPECT_EQ(said("$1 or $0.99"), "one dollar or ninety-nine cents");
  EXPECT_EQ(said("$20.00"), "twenty dollars");
  EXPECT_EQ(said("£2.01, €20, ¥100"), "two pounds and one penny / twenty euros / one hundred yen");
  EXPECT_EQ(said("$1.5 million"), "one point five million dollars");
  EXPECT_EQ(said("$3.5"), "three point five dollars");
  EXPECT_EQ(said("$1,250"), "one thousand two hundred fifty dollars");
  EXPECT_EQ(said("a $ sign"), "a $ sign");  // a sign without an amount is left to the speech stage
}

TEST(English, Times) {
  EXPECT_EQ(said("at 10:30"), "at ten thirty");
  EXPECT_EQ(said("at 9:05"), "at nine oh five");
  EXPECT_EQ(said("at 10:00"), "at ten o'clock");
  EXPECT_EQ(said("at 14:00"), "at fourteen hundred");
  EXPECT_EQ(said("at 10:30 pm"), "at ten thirty pee em");
  EXPECT_EQ(said("at 5am sharp"), "at five ay em sharp");
  EXPECT_EQ(said("at 7 a.m."), "at seven ay em /");  // the period of a.m. ends the line's sentence
  EXPECT_EQ(said("at 5 amazing"), "at five amazing");  // am only as a word of its own
}

TEST(English, PhoneNumbersAndRanges) {
  EXPECT_EQ(said("Call 555-0199"), "Call five five five zero one nine nine");
  EXPECT_EQ(said("Call 020-7946-0018"), "Call zero two zero seven nine four six zero zero one eight");
  EXPECT_EQ(said("from 1990-1995"), "from nineteen ninety to nineteen ninety-five");
  EXPECT_EQ(said("pages 10-20"), "pages ten to twenty");
}

TEST(English, TitlesBeforeANameDoNotEndTheSentence) {
  EXPECT_EQ(said("Mr. Smith and Mrs. Jones met Ms. Lee."), "mister Smith and missus Jones met miz Lee /");
  EXPECT_EQ(said("Prof. Chen saw Dr. Lee."), "professor Chen saw doctor Lee /");
}

TEST(English, AbbreviationsThatHangOnTheirContext) {
  EXPECT_EQ(said("St. Paul lived on Baker St. here"), "saint Paul lived on Baker street here");
  EXPECT_EQ(said("I live on Mulholland Dr."), "I live on Mulholland drive /");
  EXPECT_EQ(said("No. 5 please"), "number five please");
  EXPECT_EQ(said("No. Never."), "No / Never /");  // not before a number: the word no
}

TEST(English, RunningTextAbbreviations) {
  EXPECT_EQ(said("fruit, e.g. apples, i.e. food"), "fruit / for example apples / that is food");
  EXPECT_EQ(said("apples, pears, etc."), "apples / pears / et cetera /");
  EXPECT_EQ(said("cats vs. dogs, Jan. 5"), "cats versus dogs / January five");
  EXPECT_EQ(said("Drive to Mrs"), "Drive to Mrs");  // no period, or a longer word: not the abbreviation
}

// Which periods end no clause (is_inner_period): a decimal point, a period before a letter or
// digit, an abbreviation's in its context, an initial's.
TEST(English, InnerPeriods) {
  const auto& ab = text_models().english_abbreviations;
  auto inner = [&](std::u32string_view text) { return is_inner_period(text, text.find(U'.'), ab); };
  EXPECT_TRUE(inner(U"$3.50"));
  EXPECT_TRUE(inner(U"www.example"));
  EXPECT_TRUE(inner(U"Dr. Lee"));
  EXPECT_TRUE(inner(U"on Mulholland Dr. at night"));  // drive: still the abbreviation's period
  EXPECT_TRUE(inner(U"at 5 p.m. Then"));
  EXPECT_TRUE(inner(U"No. 5"));
  EXPECT_TRUE(inner(U"J. K."));
  EXPECT_TRUE(inner(U"John F. Kennedy"));
  EXPECT_FALSE(inner(U"It is 5. Then"));
  EXPECT_FALSE(inner(U"No. Never"));   // "No." is an abbreviation before a number only
  EXPECT_FALSE(inner(U"I am. So"));    // "am" is an abbreviation only after a time
  EXPECT_FALSE(inner(U"Plan AB. Go"));  // two capitals are no initial
  EXPECT_FALSE(inner(U"the end."));
}

TEST(English, ChineseLinesKeepTheirOwnRules) {
  // In a line with Hanzi, digits are Chinese numerals and Latin words stay as written.
  std::string hanzi;
  for (const TextRun& r : segment_line(text_models(), "我有3个Dr.", "f", 1))
    if (r.kind != RunKind::pause) hanzi += r.text + "|";
  EXPECT_EQ(hanzi, "我有三个|Dr|");
}

TEST(English, WholeLineAndColumns) {
  const auto runs = segment_line(text_models(), "It costs $3.50, Dr. Lee.", "f", 1);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].text, "It costs three dollars and fifty cents");
  EXPECT_EQ(runs[0].column, 1);
  EXPECT_EQ(runs[1].pause, PauseKind::comma);
  EXPECT_EQ(runs[2].text, "doctor Lee");
  EXPECT_EQ(runs[2].column, 17);  // the column of "Dr." in the line as written
  EXPECT_EQ(runs[3].pause, PauseKind::sentence_end);
}

TEST(English, MalformedAbbreviationTableRejected) {
  const auto p = std::filesystem::temp_directory_path() / "mien_bad_english_abbreviations.tsv";
  for (const char* row : {"Mr.\tmister\n", "Mr.\tmister\tsometimes\n", "3rd\tthird\tany\n", ".x\tx\tany\n", "Mr.\t\tany\n",
                          "Mr.\tmister  x\tany\n", "Mr.\tmister.\tany\n"}) {
    std::ofstream(p) << "# header\n" << row;
    try {
      EnglishAbbreviations::load(p);
      FAIL() << "expected InputError for " << row;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2) << row;
    }
  }
  std::ofstream(p) << "Dr.\tdoctor\tbefore_capital\nDr.\tdoctors\tbefore_capital\n";
  EXPECT_THROW(EnglishAbbreviations::load(p), InputError);
  std::filesystem::remove(p);
}

// Latin words in a line with Hanzi (docs/text.md, "Latin words in a Chinese line"): a Latin run
// of their own, said by the English voice; an initialism spelt letter by letter (N.B.A, which
// espeak-ng says as letter names), an acronym of acronym_words.tsv and every other word as written.
TEST(LatinInChinese, InitialismsAreSpeltOtherWordsStayAsWritten) {
  EXPECT_EQ(said("他得了NBA冠军"), "他得了 N.B.A 冠军");
  EXPECT_EQ(said("我用iPhone拍了一张照片"), "我用 iPhone 拍了一张照片");
  EXPECT_EQ(said("今天的meeting取消了"), "今天的 meeting 取消了");
  EXPECT_EQ(said("我在NASA工作"), "我在 NASA 工作");
  EXPECT_EQ(said("我们去KTV唱歌，他是VIP客户"), "我们去 K.T.V 唱歌 / 他是 V.I.P 客户");
  EXPECT_EQ(said("他看NBA Finals和WiFi"), "他看 N.B.A Finals 和 WiFi");
  EXPECT_EQ(said("我考了A"), "我考了 A");  // one letter: espeak says its name
  // An English line keeps its capitals for espeak's own reading.
  EXPECT_EQ(said("The NBA game is on."), "The NBA game is on /");
  // The run keeps the span as written, at its column.
  const std::vector<TextRun> runs = segment_line(text_models(), "他得了“NBA”冠军", "f", 1);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[1].kind, RunKind::latin);
  EXPECT_EQ(runs[1].written, "NBA");
  EXPECT_EQ(runs[1].text, "N.B.A");
  EXPECT_EQ(runs[1].column, 5);
}

TEST(LatinInChinese, MalformedAcronymTableRejected) {
  const auto p = std::filesystem::temp_directory_path() / "mien_bad_acronym_words.tsv";
  for (const char* row : {"NASA\n", "Nasa\tsaid as a word\n", "N\tsaid as a word\n", "NA SA\tx\n", "NASA\t\n",
                          "NASA\ta\nNASA\tb\n"}) {
    std::ofstream(p) << "# header\n" << row;
    try {
      AcronymWords::load(p);
      FAIL() << "expected InputError for " << row;
    } catch (const InputError& e) {
      EXPECT_GE(e.line(), 2) << row;
    }
  }
  std::ofstream(p) << "NASA\tsaid as a word\n";
  EXPECT_EQ(encode_utf8(AcronymWords::load(p).spell_initialisms(U"NASA VIP iPhone")), "NASA V.I.P iPhone");
  std::filesystem::remove(p);
}
