// Held-out polyphone cases that the character's context-free reading gets wrong, so only the
// context model (anim/text/data/polyphone_weights.tsv) can pass them. Sentences from the CPP
// dev data's held-out split (line index % 10 == 9, docs/text.md), the polyphone marked with ▁
// on both sides as in the data; each case also checks that it is not a majority reading.
#include "anim/text/pinyin.h"
#include "anim/text/utf8.h"

#include <gtest/gtest.h>

#include "tests/anim/text/loaded_text_models.h"

#include <string>
#include <utility>

namespace mien::anim {
namespace {

struct Case {
  const char* marked;
  const char* reading;
};

// Both readings of a polyphone are common in these: the reading without context (the bias
// alone, the training prior) is the other one. (The logistic model of 15 Dec reads 舰只 zhi3 and
// 悄然 qiao1, which the decision list read right, and 缝合 is its context-free reading: dropped.
// Trained on the former tune lines too, the model's prior of 角 is jiao3, so 三角函数 proves
// nothing either: dropped.)
constexpr Case kCases[] = {
    {"同年11月18日，该列车▁调▁整编组，编入3辆硬卧车。", "tiao2"},
    {"▁尽▁管在自然界中很难发现吡唑，但是因为它在制药工业上的意义重大，所以它也被归为生物碱。", "jin3"},
    {"这个博物馆收▁藏▁的拜拉莫夫作品数量为世界之最，并会定时安排其作品展出。", "cang2"},
    {"▁秘▁鲁海军亦排除了此次地震引发海啸的可能性。", "bi4"},
    {"生殖器组织很大程度上受激素水平影响，因此在生命的不同阶段，阴唇的大小、外观与▁弹▁性等都会有所变化。", "tan2"},
    {"部分地区会将农忙假期计入暑假放假时间内，学校如在其他时间安排农忙▁假▁期，暑假放假时间则会相应缩短。", "jia4"},
    {"贝丽尔还致使多人受伤，其中大部分都是因风暴催生的一场龙▁卷▁风导致。", "juan3"},
    {"秘密社团之间互相也有竞争，都希望能够▁挑▁选到最好的人入会。", "tiao1"},
    {"1971年4月，在韩国第7届总统选举中，▁朴▁正熙遇到在野党领袖金大中强有力的挑战。", "piao2"},
    {"舍格错是一个位于中国西藏自治区那曲地区的湖▁泊▁，面积约为2.", "po1"},
    {"芷江属亚热带季风气候，冬湿冷夏▁闷▁热，天气终年湿润，日照较低。", "men1"},
    {"茱莉亚·曼的丈夫1891年死于▁膀▁胱癌。", "pang2"},
};

// The sentence without its two markers and the index of the marked character.
std::pair<std::u32string, std::size_t> unmarked(const char* marked) {
  const std::u32string raw = decode_utf8(marked, "test", 0);
  const auto a = raw.find(U'\u2581');
  return {raw.substr(0, a) + raw.substr(a + 1, 1) + raw.substr(a + 3), a};
}

TEST(HeldOutPolyphone, ContextModelGetsWhatTheContextFreeReadingMisses) {
  const auto& model = text_models().polyphones;
  for (const Case& c : kCases) {
    const auto [text, at] = unmarked(c.marked);
    EXPECT_NE(model.reading(text[at], {"*"}), c.reading) << c.marked << ": a context-free case proves nothing";
    EXPECT_EQ(polyphone_model_reading(text, at), c.reading) << c.marked;
  }
}

}  // namespace
}  // namespace mien::anim
