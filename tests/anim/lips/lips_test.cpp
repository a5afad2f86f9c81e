#include "base/input_error.h"
#include "anim/lips/lip_track.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "base/data_path.h"
#include "base/read_file.h"

using namespace mien;
using namespace mien::anim;
using Lang = SpeechSegment::Language;

namespace {

const LipShapeTable& table() {
  static const LipShapeTable t = LipShapeTable::load_default();
  return t;
}

void expect_shape(const LipShape& got, double open, double rad) {
  EXPECT_DOUBLE_EQ(got.mouth_open, open);
  EXPECT_DOUBLE_EQ(got.mouth_rad, rad);
}

PhonemeTiming ph(const char* symbol, double start, double end, const char* language = "mandarin") {
  return {symbol, language, start, end};
}

// Every pinyin syllable (415, toneless base forms) and English text with every English vowel
// and consonant class: what the table must cover.
const char* kSyllables = "a ai an ang ao ba bai ban bang bao bei ben beng bi bian biao bie bin bing bo bu ca cai can cang cao ce cei cen ceng cha chai chan chang chao che chei chen cheng chi chong chou chu chua chuai chuan chuang chui chun chuo ci cong cou cu cuan cui cun cuo da dai dan dang dao de dei den deng di dia dian diao die ding diu dong dou du duan dui dun duo e ei en eng er fa fan fang fei fen feng fo fou fu ga gai gan gang gao ge gei gen geng gong gou gu gua guai guan guang gui gun guo ha hai han hang hao he hei hen heng hong hou hu hua huai huan huang hui hun huo ji jia jian jiang jiao jie jin jing jiong jiu ju juan jue jun ka kai kan kang kao ke kei ken keng kong kou ku kua kuai kuan kuang kui kun kuo la lai lan lang lao le lei len leng li lian liang liao lie lin ling liu long lou lu luan lun luo lv lve ma mai man mang mao me mei men meng mi mian miao mie min ming miu mo mou mu na nai nan nang nao ne nei nen neng ni nian niang niao nie nin ning niu nong nou nu nuan nun nuo nv nve o ou pa pai pan pang pao pei pen peng pi pian piao pie pin ping po pu qi qia qian qiang qiao qie qin qing qiong qiu qu quan que qun ran rang rao re ren reng ri rong rou ru rua ruan rui run ruo sa sai san sang sao se sei sen seng sha shai shan shang shao she shei shen sheng shi shong shou shu shua shuai shuan shuang shui shun shuo si song sou su suan sui sun suo ta tai tan tang tao te tei teng ti tian tiao tie ting tiu tong tou tu tuan tui tun tuo wa wai wan wang wei wen weng wo wu xi xia xian xiang xiao xie xin xing xiong xiu xu xuan xue xun ya yan yang yao ye yi yin ying yo yong you yu yuan yue yun za zai zan zang zao ze zei zen zeng zha zhai zhan zhang zhao zhe zhei zhen zheng zhi zhong zhou zhu zhua zhuai zhuan zhuang zhui zhun zhuo zi zong zou zu zuan zui zun zuo";

// English test text beyond the pangrams: dialect sounds (loch, which, bird, word) and the labelled
// English lines of the emotion evaluation (docs/emotion.md), 220 ordinary sentences.
std::vector<std::string> english_test_lines() {
  std::vector<std::string> lines = {"The loch at Auchtermuchty, a wee bairn. Which witch? Bath, path, dance, hurry, worry, water, better."};
  std::istringstream tsv(read_file(data_path("anim/emotion/eval/en_emotion_lines.tsv")));
  for (std::string row; std::getline(tsv, row);)
    if (!row.empty() && row[0] != '#') lines.push_back(row.substr(row.find('\t') + 1));
  return lines;
}

std::vector<SpeechSegment> coverage_sentences() {
  std::vector<SpeechSegment> s;
  s.push_back({Lang::mandarin, "jin1 tian1 de5 yi1 tian1 zhen1 shi4 mei3 hao3 a5 , wo3 du4 guo4 le5 yi2 ge4 chong1 shi2 er2 you3 qu4 de5 zhou1 mo4", 0.2});
  s.push_back({Lang::mandarin, "wan3 shang4 hao3 . ni3 hao3 ma5 ? lü4 nü3 lüe4", 0.2});
  std::istringstream in(kSyllables);
  std::string syllable, line;
  int n = 0, tone = 0;
  while (in >> syllable) {
    line += (line.empty() ? "" : " ") + syllable + std::to_string(1 + tone++ % 5);
    if (++n % 12 == 0) s.push_back({Lang::mandarin, line, 0.0}), line.clear();
  }
  if (!line.empty()) s.push_back({Lang::mandarin, line, 0.0});
  for (const char* e : {"Today was a truly wonderful day. I spent a fulfilling and interesting weekend.",
                        "The quick brown fox jumps over the lazy dog.",
                        "She sells sea shells; judge the measure of the vision, beige garage.",
                        "Why do you think the boy enjoys the oily toy? How now brown cow.",
                        "Hear here, their hair is fair. Poor tour, pure cure. Father calls the dogs.",
                        "Bird, word, heard, nurse. Rhythm, button, bottle, little, kitten, fire, hour, car, door.",
                        "Thank you very much! It costs $3.50 at 10:30, really? Yes, Dr. Smith."})
    s.push_back({Lang::english, e, 0.2});
  return s;
}

}  // namespace

TEST(LipShapeTable, PaperTable2ValuesAreVerbatim) {
  const LipPhoneme& a = table().phoneme("a");
  expect_shape(a.front, 0.55, 0.65);
  expect_shape(a.rear, 0.44, 0.43);
  const LipPhoneme& b = table().phoneme("b");
  expect_shape(b.front, 0.12, 0.21);
  expect_shape(b.rear, 0.20, 0.38);
  const LipPhoneme& c = table().phoneme("c");
  expect_shape(c.front, 0.24, 0.36);
  expect_shape(c.rear, 0.19, 0.42);
  for (const auto& [key, p] : table().phonemes())
    EXPECT_EQ(p.source, key == "a" || key == "b" || key == "c" ? "Table 2" : "derived") << key;
  // espeak's readings of pinyin a, b, c point at them.
  EXPECT_EQ(table().lookup("mandarin", "A").key, "a");
  EXPECT_EQ(table().lookup("mandarin", "p").key, "b");
  EXPECT_EQ(table().lookup("mandarin", "tsh").key, "c");
  expect_shape(table().rest(), 0.0, 0.30);
}

TEST(LipShapeTable, CoversEveryPhonemeEspeakEmitsForTheTestSentences) {
  const Utterance u = Speaker::shared().speak(coverage_sentences());
  std::set<std::string> missing, seen;
  for (const PhonemeTiming& p : u.phonemes) {
    if (is_pause_symbol(p.symbol)) continue;
    seen.insert(p.language + ":" + p.symbol);
    if (!table().knows(p.language, p.symbol)) missing.insert(p.language + ":" + p.symbol);
  }
  EXPECT_TRUE(missing.empty()) << [&] {
    std::string s;
    for (const std::string& m : missing) s += m + " ";
    return s;
  }();
  EXPECT_GT(seen.size(), 90u);  // both inventories were exercised
  EXPECT_NO_THROW(LipTrack(u.phonemes, table()));
}

// Every English voice of espeak-ng 1.51 (espeak-ng-data/lang/gmw/en*; `en` is British English):
// a cast entry may name any of them (docs/speech.md, "Voices"), and each voice's dialect has
// phonemes of its own (en-029's dental t[, en-gb-scotland's IR VR aI2 w#, en-gb-x-rp's @5).
TEST(LipShapeTable, CoversEveryPhonemeEachEnglishVoiceEmits) {
  const std::vector<std::string> lines = english_test_lines();
  ASSERT_GT(lines.size(), 200u);
  for (const char* voice_name : {"en-us", "en", "en-029", "en-gb-scotland", "en-gb-x-gbclan", "en-gb-x-gbcwmd",
                                 "en-gb-x-rp", "en-us-nyc"}) {
    SpeechVoice voice;
    voice.english = voice_name;
    std::vector<SpeechSegment> segments;
    for (const std::string& line : lines) segments.push_back({Lang::english, line, 0.0, voice});
    for (const SpeechSegment& s : coverage_sentences())
      if (s.language == Lang::english) segments.push_back({Lang::english, s.text, 0.0, voice});
    const Utterance u = Speaker::shared().speak(segments);
    std::set<std::string> missing, seen;
    for (const PhonemeTiming& p : u.phonemes) {
      if (is_pause_symbol(p.symbol)) continue;
      seen.insert(p.symbol);
      if (!table().knows(p.language, p.symbol)) missing.insert(p.symbol);
    }
    std::string list;
    for (const std::string& m : missing) list += m + " ";
    EXPECT_TRUE(missing.empty()) << voice_name << ": no lip shape for " << list;
    EXPECT_GT(seen.size(), 55u) << voice_name;  // the voice's inventory was exercised
    EXPECT_NO_THROW(LipTrack(u.phonemes, table())) << voice_name;
  }
  // The dialect phonemes take the lip shape of the sound they stand for (docs/lips.md).
  EXPECT_EQ(table().lookup("english", "x").key, table().lookup("mandarin", "X").key);  // [x] in both
  EXPECT_EQ(table().lookup("english", "w#").key, table().lookup("english", "w").key);
  EXPECT_EQ(table().lookup("english", "aI2").key, table().lookup("english", "aI").key);
}

TEST(LipShapeTable, UnknownPhonemeIsAnErrorNamingIt) {
  try {
    LipTrack track({ph("A", 0.0, 0.1), ph("Qx", 0.1, 0.2)}, table());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'Qx'"), std::string::npos) << what;
    EXPECT_NE(what.find("mandarin"), std::string::npos) << what;
    EXPECT_NE(what.find("lip_shapes.json"), std::string::npos) << what;
  }
  EXPECT_THROW(table().lookup("klingon", "A"), InputError);
}

TEST(LipTrackPaper, HitsKeyframesExactlyAndIsLinearBetween) {
  // One isolated phoneme: Table 2's a front at its start, rear at its end.
  const LipTrack track({ph("A", 0.4, 0.6)}, table(), {}, LipMode::paper);
  expect_shape(track.sample(0.4), 0.55, 0.65);
  expect_shape(track.sample(0.6), 0.44, 0.43);
  for (const LipKeyframe& k : track.keyframes()) {
    const LipShape s = track.sample(k.time);
    EXPECT_DOUBLE_EQ(s.mouth_open, k.shape.mouth_open);
    EXPECT_DOUBLE_EQ(s.mouth_rad, k.shape.mouth_rad);
  }
  // Eq. 16 between them: result = start + (end - start) * u.
  for (double u : {0.1, 0.25, 0.5, 0.9}) {
    const LipShape s = track.sample(0.4 + 0.2 * u);
    EXPECT_NEAR(s.mouth_open, 0.55 + (0.44 - 0.55) * u, 1e-12);
    EXPECT_NEAR(s.mouth_rad, 0.65 + (0.43 - 0.65) * u, 1e-12);
  }
  const auto& k = track.keyframes();
  for (std::size_t i = 1; i < k.size(); ++i) EXPECT_GT(k[i].time, k[i - 1].time);
}

TEST(LipTrackPaper, SharedBoundaryIsTheMeanSoTheMouthNeverJumps) {
  const LipTrack track({ph("A", 0.0, 0.2), ph("p", 0.2, 0.4)}, table(), {}, LipMode::paper);
  const LipShape s = track.sample(0.2);
  EXPECT_DOUBLE_EQ(s.mouth_open, (0.44 + 0.12) / 2);  // a's rear with b's front
  EXPECT_DOUBLE_EQ(s.mouth_rad, (0.43 + 0.21) / 2);
  expect_shape(track.sample(0.4), 0.20, 0.38);        // b's rear, at the edge of silence
}

TEST(LipTrackPaper, SilenceClosesTheMouth) {
  const LipTrack track({ph("A", 0.5, 0.7), ph("_", 0.7, 1.3), ph("A", 1.3, 1.5)}, table(), {}, LipMode::paper);
  for (double t : {0.0, 0.3, 0.8, 1.0, 1.2, 2.0, 10.0}) expect_shape(track.sample(t), 0.0, 0.30);
  EXPECT_GT(track.sample(0.75).mouth_open, 0.0);  // closing ramp
  // An espeak word boundary (12 ms "_|") does not close it.
  const LipTrack words({ph("A", 0.0, 0.2), ph("_|", 0.2, 0.212), ph("A", 0.212, 0.4)}, table(), {}, LipMode::paper);
  EXPECT_GT(words.sample(0.206).mouth_open, 0.4);
  // Nothing spoken: closed throughout.
  const LipTrack none({}, table(), {}, LipMode::paper);
  expect_shape(none.sample(1.0), 0.0, 0.30);
}

TEST(LipTrackPaper, SampleFramesAreSamplesAtFrameTimes) {
  const Utterance u = Speaker::shared().speak({{Lang::mandarin, "wan3 shang4 hao3", 0.3}});
  const LipTrack track(u.phonemes, table(), {}, LipMode::paper);
  const std::vector<LipShape> frames = track.sample_frames(24.0, 40);
  ASSERT_EQ(frames.size(), 40u);
  double most_open = 0;
  for (int f = 0; f < 40; ++f) {
    const LipShape s = track.sample(f / 24.0);
    EXPECT_EQ(frames[f].mouth_open, s.mouth_open);
    EXPECT_EQ(frames[f].mouth_rad, s.mouth_rad);
    EXPECT_GE(s.mouth_open, 0.0);
    EXPECT_LE(s.mouth_open, 1.0);
    most_open = std::max(most_open, s.mouth_open);
  }
  EXPECT_GT(most_open, 0.3);
  expect_shape(frames.back(), 0.0, 0.30);  // after the utterance: closed
}

TEST(LipTrackPaper, NanTimeGivesTheFirstShapeNotACrash) {
  const LipTrack track({ph("A", 0.4, 0.6)}, table(), {}, LipMode::paper);
  const LipShape s = track.sample(std::nan(""));
  EXPECT_DOUBLE_EQ(s.mouth_open, track.keyframes().front().shape.mouth_open);
  EXPECT_DOUBLE_EQ(s.mouth_rad, track.keyframes().front().shape.mouth_rad);
}

TEST(LipShapeTable, MalformedTablesAreInputErrorsNamingTheFile) {
  const std::string shipped = read_file(data_path("anim/lips/data/lip_shapes.json"));
  const auto file = std::filesystem::temp_directory_path() / "mien_bad_lip_shapes.json";
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = shipped;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
  };
  for (const std::string& text :
       {replaced("\"pause_prefix\": \"_\"", "\"pause_prefix\": \"#\""),
        replaced("\"voice\": \"cmn-latn-pinyin\"", "\"voice\": \"cmn\""),
        replaced("\"source\": \"Table 2\"", "\"source\": 2"), std::string("[1, 2]"),
        replaced("\"mandarin\": {", "\"klingon\": {"),
        replaced("\"default_group\": \"vowel\"", "\"default_group\": \"none\""),
        replaced("\"keys\": [\n     \"b\"", "\"keys\": [\n     \"qq\""),
        replaced("\"hold_aperture\": 0.0", "\"hold_aperture\": -1"),
        replaced("\"lower_lip_to_teeth\": true", "\"lower_lip_to_teeth\": 3"),
        replaced("\"ramp\": 0.06", "\"ramp\": -1"),
        replaced("\"tip_raised\": {\n   \"keys\": [\n    \"d\"", "\"tip_raised\": {\n   \"keys\": [\n    \"qq\"")}) {
    std::ofstream(file) << text;
    try {
      LipShapeTable::load(file);
      ADD_FAILURE() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file.string()) << e.what();
    }
  }
  std::ofstream(file) << shipped;
  EXPECT_NO_THROW(LipShapeTable::load(file));
  std::filesystem::remove(file);
}

// The default mode: Cohen & Massaro's dominance functions with held closures (docs/lips.md).
TEST(LipTrackCoarticulation, IsTheDefault) {
  EXPECT_EQ(LipTrack({ph("A", 0.4, 0.6)}, table()).mode(), LipMode::coarticulation);
}

TEST(LipTrackCoarticulation, BilabialsCloseFullyEvenWhenShorterThanAFrame) {
  // a - b - a with a 25 ms b (espeak times some that short): shut for 60 ms about its middle.
  for (const char* b : {"p", "ph", "m"}) {
    const LipTrack track({ph("A", 0.2, 0.4), ph(b, 0.4, 0.425), ph("A", 0.425, 0.6)}, table());
    for (double t = 0.3825; t <= 0.4425; t += 0.005) {
      const LipShape s = track.sample(t);
      EXPECT_EQ(s.mouth_open, 0.0) << b << " at " << t;
      EXPECT_EQ(s.hold, 1.0) << b << " at " << t;
    }
    EXPECT_GT(track.sample(0.3).mouth_open, 0.3) << b;  // the vowels stay open
    EXPECT_GT(track.sample(0.52).mouth_open, 0.3) << b;
  }
}

TEST(LipTrackCoarticulation, LabiodentalsHoldASmallOpening) {
  const LipTrack track({ph("A", 0.2, 0.4), ph("f", 0.4, 0.5), ph("A", 0.5, 0.7)}, table(), {}, LipMode::coarticulation);
  EXPECT_NEAR(track.sample(0.45).mouth_open, table().phoneme("f").group.hold_aperture, 1e-12);
  EXPECT_GT(table().phoneme("f").group.hold_aperture, 0.0);
  EXPECT_LT(table().phoneme("f").group.hold_aperture, table().phoneme("f").front.mouth_open);
}

TEST(LipTrackCoarticulation, LabiodentalsDrawTheLowerLipToTheTeethAndNoOtherConsonantDoes) {
  const auto track = [](const char* consonant, LipMode mode = LipMode::coarticulation) {
    return LipTrack({ph("A", 0.2, 0.4), ph(consonant, 0.4, 0.5), ph("A", 0.5, 0.7)}, table(), {}, mode);
  };
  EXPECT_EQ(track("f").sample(0.45).teeth, 1.0);
  EXPECT_EQ(track("f").sample(0.3).teeth, 0.0);           // the vowels: more than the ramp away
  EXPECT_GT(track("f").sample(0.38).teeth, 0.0);          // easing in over hold_ramp
  EXPECT_LT(track("f").sample(0.38).teeth, 1.0);
  EXPECT_EQ(LipTrack({ph("f", 0.4, 0.5, "english")}, table()).sample(0.45).teeth, 1.0);
  EXPECT_EQ(LipTrack({ph("v", 0.4, 0.5, "english")}, table()).sample(0.45).teeth, 1.0);
  for (const char* other : {"p", "s", "th", "t", "m"}) EXPECT_EQ(track(other).sample(0.45).teeth, 0.0) << other;
  EXPECT_EQ(track("f", LipMode::paper).sample(0.45).teeth, 0.0);  // the paper's lips: Table 2's shapes only
}

TEST(LipTrack, TheTongueTipRisesForLTDNAndTheTongueLiesLowForOpenVowels) {
  for (LipMode mode : {LipMode::coarticulation, LipMode::paper}) {
    for (const char* alveolar : {"t", "th", "n", "l"}) {
      const LipTrack track({ph("A", 0.2, 0.4), ph(alveolar, 0.4, 0.45), ph("A", 0.45, 0.8)}, table(), {}, mode);
      EXPECT_EQ(track.sample(0.425).tongue_tip, 1.0) << alveolar;
      EXPECT_EQ(track.sample(0.425).tongue_low, 0.0) << alveolar;  // the raised tip wins
      EXPECT_EQ(track.sample(0.65).tongue_tip, 0.0) << alveolar;
      EXPECT_EQ(track.sample(0.65).tongue_low, 1.0) << alveolar;   // inside the open vowel
      EXPECT_GT(track.sample(0.47).tongue_tip, 0.0) << alveolar;   // eases out over the ramp
      EXPECT_LT(track.sample(0.47).tongue_tip, 1.0) << alveolar;
    }
    for (const char* english : {"d", "t", "n", "l", "@L"})
      EXPECT_EQ(LipTrack({ph(english, 0.4, 0.5, "english")}, table(), {}, mode).sample(0.45).tongue_tip, 1.0) << english;
    // Neither gesture for a bilabial between close vowels, nor in silence.
    const LipTrack other({ph("i", 0.2, 0.4), ph("p", 0.4, 0.45), ph("i", 0.45, 0.6)}, table(), {}, mode);
    for (double t : {0.3, 0.425, 0.5, 1.5}) {
      EXPECT_EQ(other.sample(t).tongue_tip, 0.0) << t;
      EXPECT_EQ(other.sample(t).tongue_low, 0.0) << t;
    }
  }
}

TEST(LipTrackCoarticulation, ConsonantsLeanIntoTheirVowels) {
  // t between two open vowels stays more open than t's own shape; beside i it stays less open.
  const LipTrack open({ph("A", 0.2, 0.4), ph("t", 0.4, 0.46), ph("A", 0.46, 0.66)}, table());
  const LipTrack close({ph("i", 0.2, 0.4), ph("t", 0.4, 0.46), ph("i", 0.46, 0.66)}, table());
  const double own = table().phoneme("d").front.mouth_open;
  EXPECT_GT(open.sample(0.43).mouth_open, own + 0.1);
  EXPECT_LT(close.sample(0.43).mouth_open, open.sample(0.43).mouth_open - 0.1);
  // Continuous: no jump between 1 ms samples anywhere.
  for (double t = 0.1; t < 0.8; t += 0.001)
    EXPECT_LT(std::abs(open.sample(t + 0.001).mouth_open - open.sample(t).mouth_open), 0.02) << t;
}

TEST(LipTrackCoarticulation, RoundingStartsAheadOfTheRoundedVowel) {
  // s s s u against s s s i: the lips round during the consonants before u, 150 ms ahead.
  const auto track = [](const char* vowel) {
    return LipTrack({ph("A", 0.0, 0.2), ph("s", 0.2, 0.3), ph("t", 0.3, 0.35), ph(vowel, 0.35, 0.55)}, table());
  };
  const LipTrack u = track("u"), i = track("i");
  EXPECT_LT(u.sample(0.25).mouth_rad, i.sample(0.25).mouth_rad - 0.1);
  EXPECT_LT(u.sample(0.25).mouth_rad, table().phoneme("s").front.mouth_rad - 0.1);
}

TEST(LipTrackCoarticulation, PausesHoldTheRestShape) {
  const LipTrack track({ph("A", 0.5, 0.7), ph("_", 0.7, 1.3), ph("A", 1.3, 1.5)}, table());
  const LipShape rest = table().rest();
  for (double t : {0.0, 0.3, 0.8, 1.0, 1.2, 2.0, 10.0}) {
    EXPECT_NEAR(track.sample(t).mouth_open, rest.mouth_open, 1e-12) << t;
    EXPECT_EQ(track.sample(t).hold, 1.0) << t;
  }
  EXPECT_GT(track.sample(0.72).mouth_open, 0.1);  // closing over close_ramp
  EXPECT_LT(track.sample(0.72).hold, 1.0);
  // An espeak word boundary (12 ms "_|") does not close it; nothing spoken is closed throughout.
  EXPECT_GT(LipTrack({ph("A", 0.0, 0.2), ph("_|", 0.2, 0.212), ph("A", 0.212, 0.4)}, table()).sample(0.206).mouth_open, 0.3);
  EXPECT_NEAR(LipTrack({}, table()).sample(1.0).mouth_open, rest.mouth_open, 1e-12);
  EXPECT_NEAR(LipTrack({}, table()).sample(std::nan("")).mouth_open, rest.mouth_open, 1e-12);
}

TEST(LipShapeTable, EveryPhonemeHasACoarticulationGroup) {
  EXPECT_EQ(table().phoneme("b").group.name, "bilabial");
  EXPECT_EQ(table().phoneme("m").group.name, "bilabial");
  EXPECT_EQ(table().phoneme("f").group.name, "labiodental");
  EXPECT_EQ(table().phoneme("u").group.name, "rounded");
  EXPECT_EQ(table().phoneme("s").group.name, "consonant");
  EXPECT_EQ(table().phoneme("a").group.name, "vowel");
  EXPECT_TRUE(table().silence().holds);
}
