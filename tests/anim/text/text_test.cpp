#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/anim/text/loaded_text_models.h"

#include "base/data_path.h"
#include "base/input_error.h"
#include "anim/base/pinyin_syllable.h"
#include "anim/text/pinyin.h"
#include "anim/text/segment.h"
#include "anim/text/utf8.h"

using namespace mien;
using namespace mien::anim;

namespace {

std::string error_of(const std::string& line) {
  try {
    segment_line(text_models(), line, "script.txt", 7);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "script.txt");
    EXPECT_EQ(e.line(), 7);
    return e.what();
  }
  return "";
}

// Reading of the character between the two U+2581 markers (CPP data format).
std::string marked_reading(const std::string& marked) {
  const std::u32string raw = decode_utf8(marked, "test", 0);
  const auto a = raw.find(U'\u2581');
  const std::u32string s = raw.substr(0, a) + raw.substr(a + 1, 1) + raw.substr(a + 3);
  return lexical_readings(text_models(), s)[a];
}

}  // namespace

TEST(Pinyin, WanShangHao) { EXPECT_EQ(to_pinyin_string(text_models(), "晚上好"), "wan3 shang4 hao3"); }

TEST(Pinyin, UmlautAsVAndNeutralTone) {
  EXPECT_EQ(dictionary_readings(U'绿').front(), "lv4");
  EXPECT_EQ(dictionary_readings(U'女').front(), "nv3");
  EXPECT_EQ(dictionary_readings(U'了').front(), "le5");
  EXPECT_EQ(to_pinyin_string(text_models(), "绿色的"), "lv4 se4 de5");
}

TEST(Pinyin, GeneratedTableCoversCommonAndExtensionCharacters) {
  EXPECT_EQ(dictionary_readings(U'中').front(), "zhong1");
  EXPECT_GE(dictionary_readings(U'行').size(), 4u);  // xing2, hang2, heng2, hang4, ...
  EXPECT_TRUE(dictionary_readings(U'a').empty());
  EXPECT_FALSE(dictionary_readings(U'\U00020000').empty());
  EXPECT_EQ(tone_of("hao3"), 3);
  EXPECT_EQ(tone_of("hao"), 0);
}

// Every character of the CJK Unified Ideographs block as first encoded (U+4E00-U+9FA5, the
// 20,902 of GB 13000) either reads as a syllable the speech stage accepts or is rejected by
// name; CPP's "nu:3" for 女 (also 率 lu:4, 疟 nu:e4) once reached the speech stage.
TEST(Pinyin, EveryCjkCharacterReadsAsASpeakableSyllableOrIsNamed) {
  // The shipped polyphone table loads, so every reading in it is a numbered syllable.
  EXPECT_NO_THROW(PolyphoneModel::load(data_path("anim/text/data/polyphone_weights.tsv")));
  int unreadable = 0;
  for (char32_t c = 0x4E00; c <= 0x9FA5; ++c) {
    const std::string hanzi = encode_utf8(c);
    if (!has_reading(text_models().polyphones, c)) {
      EXPECT_NE(error_of(hanzi).find("no pinyin reading for " + codepoint_name(c)), std::string::npos) << hanzi;
      ++unreadable;
      continue;
    }
    const auto runs = segment_line(text_models(), hanzi, "f", 1);
    ASSERT_EQ(runs.size(), 1u) << hanzi;
    ASSERT_EQ(runs[0].pinyin.size(), 1u) << hanzi;
    EXPECT_TRUE(is_numbered_pinyin_syllable(runs[0].pinyin[0])) << hanzi << " " << runs[0].pinyin[0];
  }
  EXPECT_LE(unreadable, 10);  // 兙兡嗧桛烪瓧瓰瓱瓼甅 with Debian 12's go-pinyin
  EXPECT_EQ(to_pinyin_string(text_models(), "女人"), "nv3 ren2");
  EXPECT_EQ(to_pinyin_string(text_models(), "效率"), "xiao4 lv4");
  EXPECT_EQ(to_pinyin_string(text_models(), "疟疾"), "nve4 ji2");
}

// Sentences from the held-out test split (line index % 10 == 9) of the CPP dev data.
TEST(Polyphone, HeldOutCases) {
  EXPECT_EQ(marked_reading("当时菲律宾是亚洲排名第二▁的▁清洁和管理良好的国家。"), "de5");
  EXPECT_EQ(marked_reading("比利时在马术项目上共获▁得▁五个席位，所有席位都是凭借世界或欧洲排名获得的。"), "de2");
  EXPECT_EQ(marked_reading("对于诗文鉴赏，李冶认为诗文的气质重于文采，▁重▁在骨格。"), "zhong4");
  EXPECT_EQ(marked_reading("任何可能与钡直接接触的物体▁都▁应该先接地处理。"), "dou1");
  EXPECT_EQ(marked_reading("目前客运：办理旅客乘降；▁行▁李、包裹托运；货运：办理整车货物发到。"), "xing2");
  EXPECT_EQ(marked_reading("1941年，前岛升出任蒙疆联合自治政府总务次▁长▁。"), "zhang3");
  EXPECT_EQ(marked_reading("后来一月有余，蓟子训抱▁着▁孩子回来。"), "zhe5");
  EXPECT_EQ(marked_reading("▁还▁担任中国民主建国会第六届、七届、八届中央委员会副主席。"), "hai2");
}

TEST(Polyphone, ContextBeatsFirstReading) {
  // 乐 is le4 first in the dictionary; 音乐 needs yue4 (seen in training as R1/L1 context).
  EXPECT_EQ(dictionary_readings(U'乐').front(), "le4");
  EXPECT_EQ(to_pinyin_string(text_models(), "音乐"), "yin1 yue4");
  EXPECT_EQ(to_pinyin_string(text_models(), "快乐"), "kuai4 le4");
  EXPECT_EQ(to_pinyin_string(text_models(), "他是校长"), "ta1 shi4 xiao4 zhang3");
  EXPECT_EQ(to_pinyin_string(text_models(), "银行"), "yin2 hang2");
}

// The committed weights (docs/text.md, "Polyphones"), loaded from the file: words whose reading
// only pinyin-pro's phrase readings give (鲜明, 肖像), and 种植, whose zhong4 no train sentence of
// 种 has (a reading the train sentences lack, named by all three dictionaries).
TEST(Polyphone, TheCommittedWeightsReadTheDocumentedSentences) {
  TextModels models = text_models();
  models.polyphones = PolyphoneModel::load(data_path("anim/text/data/polyphone_weights.tsv"));
  EXPECT_EQ(models.polyphones.reading(U'种', {"*"}), "zhong3");
  EXPECT_EQ(to_pinyin_string(models, "农民在山坡上种植茶树。"), "nong2 min2 zai4 shan1 po1 shang4 zhong4 zhi2 cha2 shu4");
  EXPECT_EQ(to_pinyin(models, U"这幅画的色彩非常鲜明。")[8], "xian1");
  EXPECT_EQ(to_pinyin(models, U"他为祖父画了一幅肖像。")[8], "xiao4");
}

TEST(Polyphone, MalformedTableRejected) {
  const auto p = std::filesystem::temp_directory_path() / "mien_bad_polyphone.tsv";
  std::ofstream(p) << "# header\n长\tL1:校\tzhang3\n";  // no weight
  try {
    PolyphoneModel::load(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  // A weight with trailing junk, a reading without a tone, an empty feature, a weight that is
  // not finite, a key that is not one Hanzi ... and CPP's spelling of ü, which the speech stage
  // cannot speak.
  for (const char* row : {"长\tL1:校\tzhang3\t3x\n", "长\tL1:校\tzhang\t3\n", "长\t\tzhang3\t3\n",
                          "长\tL1:校\tzhang3\tnan\n", "ab\t*\tzhang3\t1\n", "女\tL1:^\tnu:3\t2\n"}) {
    std::ofstream(p) << "# header\n" << row;
    try {
      PolyphoneModel::load(p);
      FAIL() << "expected InputError for " << row;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2) << row;
    }
  }
  std::filesystem::remove(p);
}

// The reading is the one whose weights over the features sum highest; a tie goes to the
// reading the file names first; a character the model does not know has no model reading.
TEST(Polyphone, ReadingHasTheHighestSumOfWeights) {
  const auto p = std::filesystem::temp_directory_path() / "mien_polyphone_weights.tsv";
  std::ofstream(p) << "# test\n长\t*\tzhang3\t0.5\n长\t*\tchang2\t-0.5\n长\tL1:很\tchang2\t2\n"
                      "长\tPR:chang2\tchang2\t0.5\n长\tPR:chang2\tzhang3\t1.5\n";
  const PolyphoneModel m = PolyphoneModel::load(p);
  std::filesystem::remove(p);
  EXPECT_EQ(m.reading(U'长', {"*"}), "zhang3");
  EXPECT_EQ(m.reading(U'长', {"*", "L1:很"}), "chang2");               // 0.5 against 1.5
  EXPECT_EQ(m.reading(U'长', {"*", "L1:很", "PR:chang2"}), "zhang3");  // 2 against 2: the first
  EXPECT_EQ(m.reading(U'长', {"*", "L1:unseen"}), "zhang3");
  EXPECT_EQ(m.reading(U'行', {"*"}), "");
  EXPECT_TRUE(m.knows(U'长'));
  EXPECT_FALSE(m.knows(U'行'));
}

// The features name the neighbours, the words around the character and the phrase readings of
// the longest listed phrase inside its word.
TEST(Polyphone, FeaturesOfTheContextAndTheWords) {
  const auto& m = text_models();
  const std::u32string text = U"他的头发很长。";
  const auto words = m.lexicon.segment(text);  // 他 / 的 / 头发 / 很 / 长
  ASSERT_EQ(words.size(), 5u);
  const auto f = PolyphoneModel::features(m.lexicon, text, words, 2, 3);  // 发 of 头发
  for (const char* want : {"*", "L1:头", "R1:很", "L2:的头", "R2:很长", "LR:头|很", "C-2:的", "C+2:长", "C-3:他",
                           "C+3:。", "W:头发/1", "WL:的", "WR:很"})
    EXPECT_NE(std::find(f.begin(), f.end(), want), f.end()) << want;
  // Terra's two entries 頭髮 and 頭發 disagree on 发: no phrase reading.
  EXPECT_TRUE(std::none_of(f.begin(), f.end(), [](const std::string& x) { return x.rfind("PR:", 0) == 0; }));
  // 恐吓信 is a word that neither dictionary lists; 恐吓 inside it is.
  const std::u32string letter = U"他写了恐吓信。";
  const auto words_of_letter = m.lexicon.segment(letter);
  ASSERT_EQ(words_of_letter.size(), 4u);  // 他 / 写 / 了 / 恐吓信
  const auto h = PolyphoneModel::features(m.lexicon, letter, words_of_letter, 3, 4);
  for (const char* want : {"W:恐吓信/1", "PR:he4", "PT:he"})
    EXPECT_NE(std::find(h.begin(), h.end(), want), h.end()) << want;
  // The line's edges and the character beside a word that is not a word.
  const std::u32string edge = U"长，";
  const auto g = PolyphoneModel::features(m.lexicon, edge, m.lexicon.segment(edge), 0, 0);
  for (const char* want : {"L1:^", "L2:^^", "R1:，", "R2:，$", "WL:^", "WR:，"})
    EXPECT_NE(std::find(g.begin(), g.end(), want), g.end()) << want;
}

// The cases, and words that Luna's mainland phrase readings decide (直角: Terra does
// not list it, and CPP's 角 is mostly jue2 in 角色).
TEST(Polyphone, WordsDecideTheReading) {
  EXPECT_EQ(to_pinyin_string(text_models(), "快乐"), "kuai4 le4");
  EXPECT_EQ(to_pinyin_string(text_models(), "长城"), "chang2 cheng2");
  EXPECT_EQ(to_pinyin_string(text_models(), "头发很长"), "tou2 fa5 hen3 chang2");
  EXPECT_EQ(to_pinyin_string(text_models(), "觉得"), "jue2 de5");
  EXPECT_EQ(to_pinyin_string(text_models(), "直角"), "zhi2 jiao3");
  EXPECT_EQ(to_pinyin_string(text_models(), "效率"), "xiao4 lv4");
}

// Sentence-final modal particles take the neutral tone at the end of a clause.
TEST(FinalParticles, ClauseFinalParticlesAreNeutral) {
  const auto runs = segment_line(text_models(), "今天的一天真是美好啊，我度过了一个充实而有趣的周末", "f", 1);
  ASSERT_EQ(runs.size(), 3u);
  ASSERT_EQ(runs[0].pinyin.size(), 10u);
  EXPECT_EQ(runs[0].pinyin[9], "a5");
  EXPECT_EQ(to_pinyin_string(text_models(), "今天的一天真是美好啊，"), "jin1 tian1 de5 yi1 tian1 zhen1 shi4 mei3 hao3 a5");
  EXPECT_EQ(segment_line(text_models(), "你好吗？", "f", 1)[0].pinyin.back(), "ma5");
  EXPECT_EQ(segment_line(text_models(), "走吧", "f", 1)[0].pinyin.back(), "ba5");            // end of line
  EXPECT_EQ(segment_line(text_models(), "我吃了。", "f", 1)[0].pinyin.back(), "le5");
  EXPECT_EQ(segment_line(text_models(), "他说“好呀”。", "f", 1)[0].pinyin.back(), "ya5");   // quote before the stop
  EXPECT_EQ(segment_line(text_models(), "好啦 ! ", "f", 1)[0].pinyin.back(), "la5");
  for (char32_t particle : std::u32string_view(U"啊呢吗吧呀啦嘛哦哈了")) {
    const std::u32string s = std::u32string(U"好") + particle;
    EXPECT_EQ(tone_of(text_models().final_particles.clause_final_reading(s, 1)), 5) << encode_utf8(particle);
  }
  EXPECT_EQ(to_pinyin(text_models(), U"好啊").back(), "a5");
}

TEST(FinalParticles, OnlyAtClauseEndAfterAHanziAndNotInWords) {
  const FinalParticles& fp = text_models().final_particles;
  // Not at the end of a clause: the context model decides.
  const std::u32string mid = U"好啊好";
  EXPECT_FALSE(ends_clause(mid, 1));
  EXPECT_EQ(segment_line(text_models(), "好啊好", "f", 1)[0].pinyin[1], polyphone_model_reading(mid, 1));
  EXPECT_FALSE(ends_clause(U"好啊OK", 1));
  EXPECT_FALSE(ends_clause(U"好啊 3", 1));
  EXPECT_TRUE(ends_clause(U"好啊 ”，再", 1));
  EXPECT_TRUE(ends_clause(U"好啊", 1));
  // A lone particle is an interjection; words and potential complements keep their reading.
  EXPECT_EQ(fp.clause_final_reading(U"啊", 0), "");
  EXPECT_EQ(fp.clause_final_reading(U"“啊", 1), "");
  EXPECT_EQ(fp.clause_final_reading(U"受不了", 2), "");
  EXPECT_EQ(fp.clause_final_reading(U"吃得了", 2), "");
  EXPECT_EQ(fp.clause_final_reading(U"酒吧", 1), "");
  EXPECT_EQ(fp.clause_final_reading(U"哈哈", 1), "");
  EXPECT_EQ(fp.clause_final_reading(U"好了", 1), "le5");
  EXPECT_EQ(fp.clause_final_reading(U"好的", 1), "");
  const std::u32string bar = U"我去酒吧。";
  EXPECT_EQ(segment_line(text_models(), "我去酒吧。", "f", 1)[0].pinyin[3], polyphone_model_reading(bar, 3));
  const std::u32string lone = U"啊！";
  EXPECT_EQ(segment_line(text_models(), "啊！", "f", 1)[0].pinyin[0], polyphone_model_reading(lone, 0));
}

TEST(FinalParticles, MalformedTableRejectedWithLine) {
  const auto p = std::filesystem::temp_directory_path() / "mien_bad_particles.tsv";
  for (const char* row : {"啊\ta4\t-\n", "啊\ta5\n", "ab\ta5\t-\n", "啊\ta5\tx\n", "啊\ta5\t-\n啊\ta5\t-\n"}) {
    std::ofstream(p) << "# header\n" << row;
    try {
      FinalParticles::load(p);
      FAIL() << "expected InputError for " << row;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_GE(e.line(), 2) << row;
    }
  }
  std::filesystem::remove(p);
}

TEST(Utf8, InvalidBytesRejectedWithOffset) {
  EXPECT_NE(error_of("ab\xFF" "cd").find("invalid UTF-8 at byte 3"), std::string::npos);
  EXPECT_NE(error_of("你\xE5\xA5").find("invalid UTF-8 at byte 4"), std::string::npos);  // truncated
  EXPECT_NE(error_of("\xC0\xAF").find("invalid UTF-8 at byte 1"), std::string::npos);    // overlong
  EXPECT_NE(error_of("x\xED\xA0\x80").find("invalid UTF-8 at byte 2"), std::string::npos);  // surrogate
  EXPECT_EQ(error_of("晚上好").size(), 0u);
  EXPECT_EQ(encode_utf8(decode_utf8("a晚😀", "f", 1)), "a晚😀");
}

TEST(Segment, UnknownCharactersNamedWithColumn) {
  const std::string symbol = error_of("你好☃");
  EXPECT_NE(symbol.find("U+2603"), std::string::npos) << symbol;
  EXPECT_NE(symbol.find("column 3"), std::string::npos) << symbol;
  EXPECT_EQ(symbol.rfind("script.txt:7: ", 0), 0u) << symbol;
  // Emoji are not spoken (the emotion analysis reads them), so they are dropped, not rejected.
  const auto runs = segment_line(text_models(), "你好😀❤️", "f", 1);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].text, "你好");
  const std::string cyr = error_of("hi привет");
  EXPECT_NE(cyr.find("U+043F"), std::string::npos) << cyr;
  EXPECT_NE(cyr.find("column 4"), std::string::npos) << cyr;
}

TEST(Segment, HanziWithoutAReadingNamedWithColumn) {
  // 兙 and 兡 (units of weight) are in no pinyin table; they used to be spoken as silence.
  for (const char* rare : {"你兙", "你兡"}) {
    const std::string e = error_of(rare);
    EXPECT_EQ(e.rfind("script.txt:7: no pinyin reading for U+51", 0), 0u) << e;
    EXPECT_NE(e.find("column 2"), std::string::npos) << e;
  }
}

TEST(Segment, RunsAndPauses) {
  const auto runs = segment_line(text_models(), "你好，Hello world! 再见。", "f", 1);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].kind, RunKind::hanzi);
  EXPECT_EQ(runs[0].text, "你好");
  EXPECT_EQ(runs[0].column, 1);
  EXPECT_EQ(runs[0].pinyin, (std::vector<std::string>{"ni3", "hao3"}));
  EXPECT_EQ(runs[1].kind, RunKind::pause);
  EXPECT_EQ(runs[1].pause, PauseKind::comma);
  EXPECT_EQ(runs[2].kind, RunKind::latin);
  EXPECT_EQ(runs[2].text, "Hello world");
  EXPECT_EQ(runs[2].column, 4);
  EXPECT_EQ(runs[3].pause, PauseKind::sentence_end);
  EXPECT_EQ(runs[4].text, "再见");
  EXPECT_EQ(runs[4].column, 17);
  EXPECT_EQ(runs[5].pause, PauseKind::sentence_end);
}

TEST(Segment, EllipsesAndSpelledPauses) {
  const auto runs = segment_line(text_models(), "我……不知道... Well, no", "f", 1);
  ASSERT_EQ(runs.size(), 7u);
  EXPECT_EQ(runs[1].pause, PauseKind::ellipsis);  // one pause for both …
  EXPECT_EQ(runs[2].text, "不知道");
  EXPECT_EQ(runs[3].pause, PauseKind::ellipsis);
  EXPECT_EQ(runs[4].text, "Well");
  EXPECT_EQ(runs[5].pause, PauseKind::comma);
  // A spelled pause replaces the punctuation beside it; spelled pauses that meet add up; one in
  // a word splits it; one at the end is kept.
  const std::vector<ExplicitPause> pauses = {{2, 0.5}, {3, 0.25}, {3, 0.25}, {6, 1.0}, {8, 2.0}};
  const auto spelled = segment_line(text_models(), "你好，我很好ok", "f", 1, pauses);
  ASSERT_EQ(spelled.size(), 6u);
  EXPECT_EQ(spelled[1].pause, PauseKind::spelled);
  EXPECT_DOUBLE_EQ(spelled[1].seconds, 1.0);
  EXPECT_EQ(spelled[2].text, "我很好");
  EXPECT_EQ(spelled[3].pause, PauseKind::spelled);
  EXPECT_DOUBLE_EQ(spelled[3].seconds, 1.0);
  EXPECT_EQ(spelled[4].text, "ok");
  EXPECT_EQ(spelled[5].kind, RunKind::pause);
  EXPECT_DOUBLE_EQ(spelled[5].seconds, 2.0);
}

TEST(Segment, AsciiPunctuationQuotesAndApostrophes) {
  const auto runs = segment_line(text_models(), "\"I don't know,\" she said.", "f", 1);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].text, "I don't know");
  EXPECT_EQ(runs[1].pause, PauseKind::comma);
  EXPECT_EQ(runs[2].text, "she said");
  EXPECT_EQ(runs[3].pause, PauseKind::sentence_end);
}

TEST(Segment, ThirdToneSandhiSpokenLexicalToneKept) {
  const auto runs = segment_line(text_models(), "你好", "f", 1);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].pinyin, (std::vector<std::string>{"ni3", "hao3"}));
  EXPECT_EQ(runs[0].spoken, (std::vector<std::string>{"ni2", "hao3"}));
}

TEST(Numbers, DigitsInChineseReadAsNumerals) {
  const auto runs = segment_line(text_models(), "我有3个苹果", "f", 1);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].text, "我有三个苹果");
  EXPECT_EQ(runs[0].pinyin[2], "san1");
  EXPECT_EQ(segment_line(text_models(), "2024年", "f", 1)[0].text, "二零二四年");
  EXPECT_EQ(segment_line(text_models(), "增长5%", "f", 1)[0].text, "增长百分之五");
  // Without Hanzi the digits are spelt out in English in the Latin run (english_test.cpp).
  EXPECT_EQ(segment_line(text_models(), "I have 3 cats.", "f", 1)[0].text, "I have three cats");
}

TEST(Numbers, ChineseNumerals) {
  EXPECT_EQ(chinese_numerals(U"0"), U"零");
  EXPECT_EQ(chinese_numerals(U"10"), U"十");
  EXPECT_EQ(chinese_numerals(U"15"), U"十五");
  EXPECT_EQ(chinese_numerals(U"105"), U"一百零五");
  EXPECT_EQ(chinese_numerals(U"2024"), U"二千零二十四");
  EXPECT_EQ(chinese_numerals(U"10086"), U"一万零八十六");
  EXPECT_EQ(chinese_numerals(U"100000"), U"十万");
  EXPECT_EQ(chinese_numerals(U"120000000"), U"一亿二千万");
  EXPECT_EQ(chinese_numerals(U"3.14"), U"三点一四");
  EXPECT_EQ(chinese_numerals(U"007"), U"零零七");
}
