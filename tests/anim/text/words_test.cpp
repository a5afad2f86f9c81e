// Word segmentation, phrase readings and the context rules (docs/text.md, "Words").
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/anim/text/loaded_text_models.h"

#include "base/input_error.h"
#include "anim/text/pinyin.h"
#include "anim/text/utf8.h"
#include "anim/text/words.h"

using namespace mien;
using namespace mien::anim;

namespace {

std::vector<std::string> words_of(const std::string& utf8) {
  const std::u32string text = decode_utf8(utf8, "test", 0);
  std::vector<std::string> out;
  for (const Word& w : text_models().lexicon.segment(text)) out.push_back(encode_utf8(text.substr(w.start, w.length)));
  return out;
}

}  // namespace

TEST(Words, SegmentationPrefersFrequentWords) {
  EXPECT_EQ(words_of("我想买雨伞"), (std::vector<std::string>{"我", "想", "买", "雨伞"}));
  EXPECT_EQ(words_of("头发很长"), (std::vector<std::string>{"头发", "很", "长"}));
  // Punctuation and Latin letters belong to no word; each Hanzi stretch is split on its own.
  EXPECT_EQ(words_of("长城，Hello展览馆"), (std::vector<std::string>{"长城", "展览馆"}));
  EXPECT_TRUE(words_of("").empty());
  EXPECT_TRUE(words_of("abc").empty());
}

TEST(Words, UnknownCharactersAreWordsOfTheirOwn) {
  // 兙 is in no dictionary: a one-character word, so the split still covers the stretch.
  EXPECT_EQ(words_of("兙长城"), (std::vector<std::string>{"兙", "长城"}));
  EXPECT_GT(text_models().lexicon.size(), 300000u);
}

TEST(Words, PhraseReadingsFromTheDictionary) {
  EXPECT_EQ(text_models().lexicon.phrase_reading(U"觉得", 1), "de5");
  EXPECT_EQ(text_models().lexicon.phrase_reading(U"还给", 0), "huan2");
  // 一 and 不 keep their citation tones in the lexical layer (Terra writes 一個 yi2 ge4).
  EXPECT_EQ(text_models().lexicon.phrase_reading(U"一个", 0), "yi1");
  EXPECT_EQ(text_models().lexicon.phrase_reading(U"长城", 5), "");
  EXPECT_EQ(text_models().lexicon.phrase_reading(U"不在词典里的词", 0), "");
}

// pinyin-pro's mainland readings with tones, numbered; 一 and 不 in citation tones as with Terra.
TEST(Words, MainlandPhraseReadings) {
  const Lexicon& lexicon = text_models().lexicon;
  EXPECT_EQ(lexicon.mainland_reading(U"鲜明", 0), "xian1");  // in neither Terra nor Luna
  EXPECT_EQ(lexicon.phrase_reading(U"鲜明", 0), "");
  EXPECT_EQ(lexicon.mainland_reading(U"肖像", 0), "xiao4");
  EXPECT_EQ(lexicon.mainland_reading(U"效率", 1), "lv4");      // ü written v
  EXPECT_EQ(lexicon.mainland_reading(U"一下", 0), "yi1");      // pinyin-pro writes yí xià
  EXPECT_EQ(lexicon.mainland_reading(U"一下", 2), "");
  EXPECT_EQ(lexicon.mainland_reading(U"不在词典里的词", 0), "");
}

// The failing readings of issue 8, each now decided by a word or its neighbours.
TEST(Words, IssueEightPolyphones) {
  EXPECT_EQ(to_pinyin_string(text_models(), "快乐"), "kuai4 le4");
  EXPECT_EQ(to_pinyin_string(text_models(), "头发很长"), "tou2 fa5 hen3 chang2");
  EXPECT_EQ(to_pinyin_string(text_models(), "长城"), "chang2 cheng2");
  EXPECT_EQ(to_pinyin_string(text_models(), "跑得很快"), "pao3 de5 hen3 kuai4");
  EXPECT_EQ(to_pinyin_string(text_models(), "觉得"), "jue2 de5");
  EXPECT_EQ(to_pinyin_string(text_models(), "你得去"), "ni3 dei3 qu4");
  EXPECT_EQ(to_pinyin_string(text_models(), "还给"), "huan2 gei3");
  EXPECT_EQ(to_pinyin_string(text_models(), "太差了"), "tai4 cha4 le5");
  // ... while the context model still reads the words it knows.
  EXPECT_EQ(to_pinyin_string(text_models(), "他是校长"), "ta1 shi4 xiao4 zhang3");
  EXPECT_EQ(to_pinyin_string(text_models(), "我得到了"), "wo3 de2 dao4 le5");
  EXPECT_EQ(to_pinyin_string(text_models(), "还有"), "hai2 you3");
}

TEST(ContextReadings, MalformedTableRejected) {
  const auto p = std::filesystem::temp_directory_path() / "mien_bad_context_readings.tsv";
  for (const char* row : {"长\t很\t*\n", "长长\t很\t*\tchang2\n", "长\t很\t*\tchang\n", "长\t*\t*\tchang2\n",
                          "长\tab\t*\tchang2\n", "a\t很\t*\tchang2\n"}) {
    std::ofstream(p) << "# header\n" << row;
    try {
      ContextReadings::load(p);
      FAIL() << "expected InputError for " << row;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2) << row;
    }
  }
  std::ofstream(p) << "长\t很|非常\t*\tchang2\n";
  const ContextReadings rules = ContextReadings::load(p);
  EXPECT_EQ(rules.reading(U"非常长", 2), "chang2");
  EXPECT_EQ(rules.reading(U"校长", 1), "");
  EXPECT_EQ(rules.reading(U"长", 0), "");
  std::filesystem::remove(p);
}
