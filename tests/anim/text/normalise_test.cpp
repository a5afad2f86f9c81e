// Text normalisation in Chinese lines, one test per rule (docs/text.md, "Numbers").
#include <string>

#include <gtest/gtest.h>

#include "tests/anim/text/loaded_text_models.h"

#include "anim/text/segment.h"

using namespace mien::anim;

namespace {

// The Hanzi text of a line as it is read, runs joined.
std::string read_as(const std::string& line) {
  std::string out;
  for (const TextRun& r : segment_line(text_models(), line, "f", 1))
    if (r.kind == RunKind::hanzi) out += r.text;
  return out;
}

}  // namespace

TEST(Normalise, FullWidthDigitsAndSigns) {
  EXPECT_EQ(read_as("我有３个"), "我有三个");
  EXPECT_EQ(read_as("增长５％"), "增长百分之五");
}

TEST(Normalise, Integers) {
  EXPECT_EQ(read_as("共105人"), "共一百零五人");
  EXPECT_EQ(read_as("第10086号"), "第一万零八十六号");
  EXPECT_EQ(read_as("编号007"), "编号零零七");  // a leading zero: digit by digit
}

TEST(Normalise, Decimals) { EXPECT_EQ(read_as("约3.14米"), "约三点一四米"); }

TEST(Normalise, Percentages) { EXPECT_EQ(read_as("涨了12.5%"), "涨了百分之十二点五"); }

TEST(Normalise, Fractions) { EXPECT_EQ(read_as("占3/4"), "占四分之三"); }

TEST(Normalise, Dates) {
  EXPECT_EQ(read_as("2024年3月5日"), "二零二四年三月五日");
  EXPECT_EQ(read_as("生于2024-03-05"), "生于二零二四年三月五日");
  EXPECT_EQ(read_as("生于2024/3/5"), "生于二零二四年三月五日");
}

TEST(Normalise, Times) {
  EXPECT_EQ(read_as("10:30开会"), "十点三十分开会");
  EXPECT_EQ(read_as("9:05开会"), "九点零五分开会");
  EXPECT_EQ(read_as("10:00开会"), "十点开会");
  EXPECT_EQ(read_as("10：30开会"), "十点三十分开会");  // full-width colon
  EXPECT_EQ(read_as("在10:30:15"), "在十点三十分十五秒");
}

TEST(Normalise, YearsDigitByDigit) {
  EXPECT_EQ(read_as("1984年"), "一九八四年");
  EXPECT_EQ(read_as("有1984人"), "有一千九百八十四人");  // not a year: by value
}

TEST(Normalise, PhoneLikeDigitStrings) {
  EXPECT_EQ(read_as("电话13800138000"), "电话幺三八零零幺三八零零零");
  EXPECT_EQ(read_as("拨010-12345678"), "拨零幺零幺二三四五六七八");
  EXPECT_EQ(read_as("拨138-0013-8000"), "拨幺三八零零幺三八零零零");
}

TEST(Normalise, Currency) {
  EXPECT_EQ(read_as("花了¥5"), "花了五元");
  EXPECT_EQ(read_as("花了￥12.5"), "花了十二点五元");
  EXPECT_EQ(read_as("花了$30"), "花了三十美元");
  EXPECT_EQ(read_as("花了€2"), "花了二欧元");
}

TEST(Normalise, LiangBeforeMeasureWords) {
  EXPECT_EQ(read_as("我有2个苹果"), "我有两个苹果");
  EXPECT_EQ(read_as("2本书"), "两本书");
  EXPECT_EQ(read_as("2000人"), "两千人");
  EXPECT_EQ(read_as("2月"), "二月");      // a month, not a count
  EXPECT_EQ(read_as("12个"), "十二个");    // 二 inside a number
}
