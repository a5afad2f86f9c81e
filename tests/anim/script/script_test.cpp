#include "anim/script/script.h"

#include "base/input_error.h"

#include <gtest/gtest.h>

namespace mien::anim {
namespace {

std::string error_of(const std::string& bytes, const std::string& path = "scenes/x.script") {
  try {
    parse_script(bytes, path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Script, LinesBeforeAShotBelongToTheFileStem) {
  const Script s = parse_script("# a comment\n\n晚上好\nHello there.\n", "dir/greeting.script");
  EXPECT_EQ(s.shot, "greeting");
  ASSERT_EQ(s.lines.size(), 2u);
  EXPECT_EQ(s.lines[0].text, "晚上好");
  EXPECT_EQ(s.lines[1].line_number, 4);
  EXPECT_FALSE(s.lines[1].tag);
}

TEST(Script, ShotHeaderAndTagsAreParsedAndNormalised) {
  const Script s = parse_script("[shot a]\n{anger=0.6 sadness=0.2 intensity=0.5}  No!\nYes.\n", "x.script");
  EXPECT_EQ(s.shot, "a");
  const auto& tag = s.lines[0].tag;
  ASSERT_TRUE(tag);
  EXPECT_DOUBLE_EQ((*tag->weights)[static_cast<int>(Emotion::anger)], 0.75);
  EXPECT_DOUBLE_EQ((*tag->weights)[static_cast<int>(Emotion::sadness)], 0.25);
  EXPECT_DOUBLE_EQ(*tag->intensity, 0.5);
  EXPECT_EQ(s.lines[0].text, "No!");
  EXPECT_FALSE(s.lines[1].tag);
}

TEST(Script, TagWeightsOutsideUnitRangeAreRejected) {
  EXPECT_EQ(error_of("{anger=3} x\n"),
            "scenes/x.script:1: tag value for 'anger' must be a number in [0, 1], got '3'");
}

TEST(Script, BadInputNamesFileAndLine) {
  EXPECT_EQ(error_of(""), "scenes/x.script: script has no dialogue lines");
  EXPECT_EQ(error_of("# only\n\n"), "scenes/x.script: script has no dialogue lines");
  EXPECT_EQ(error_of("ok\n\xff\xfe\n"), "scenes/x.script:2: invalid UTF-8 at byte 1");
  EXPECT_EQ(error_of("{joy=1} x\n"),
            "scenes/x.script:1: unknown tag field 'joy' (expected happiness, anger, sadness, fear, surprise or intensity)");
  EXPECT_EQ(error_of("{anger=0.5 x\n"), "scenes/x.script:1: emotion tag opened with '{' is not closed");
  EXPECT_EQ(error_of("[shot a]\n[shot b]\nx\n"),
            "scenes/x.script:2: a script is one shot: '[shot NAME]' only once, before the dialogue");
  EXPECT_EQ(error_of("x\n[shot b]\n"),
            "scenes/x.script:2: a script is one shot: '[shot NAME]' only once, before the dialogue");
  EXPECT_EQ(error_of("[shot a/b]\nx\n"), "scenes/x.script:1: shot name 'a/b' must be 1 to 200 letters, digits, '_' or '-'");
  // A name too long for the file names made from it; the limit itself is fine.
  EXPECT_NE(error_of("[shot " + std::string(201, 'a') + "]\nx\n").find(":1: shot name 'aaa"), std::string::npos);
  EXPECT_EQ(error_of("[shot " + std::string(200, 'a') + "]\nx\n"), "");
  EXPECT_EQ(error_of("{anger=0.5 anger=0.7} x\n"), "scenes/x.script:1: tag field 'anger' given twice");
  EXPECT_EQ(error_of("{intensity=0.5 anger=1 intensity=0.7} x\n"), "scenes/x.script:1: tag field 'intensity' given twice");
  // One line is spoken in one piece, so its length is bounded.
  EXPECT_EQ(error_of("ok\n" + std::string(10001, 'a') + "\n"),
            "scenes/x.script:2: line is longer than 10000 characters; split it into several lines");
  EXPECT_EQ(error_of(std::string(10000, 'a') + "\n"), "");
  EXPECT_EQ(error_of("[scene a]\nx\n"), "scenes/x.script:1: malformed shot header, expected '[shot NAME]'");
  EXPECT_EQ(error_of("{anger=0} x\n"), "scenes/x.script:1: emotion tag needs at least one weight above 0");
}

TEST(Script, MissingFileIsAnInputError) {
  try {
    load_script("/nonexistent/none.script");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/none.script: cannot open script file");
  }
}

}  // namespace

TEST(Script, IntensityAloneKeepsTheAnalysersWeights) {
  const Script s = parse_script("{intensity=0} 这个服务真是太差了！\n", "x.script");
  ASSERT_TRUE(s.lines[0].tag.has_value());
  EXPECT_FALSE(s.lines[0].tag->weights.has_value());
  EXPECT_DOUBLE_EQ(*s.lines[0].tag->intensity, 0.0);
  EXPECT_EQ(s.lines[0].text, "这个服务真是太差了！");
  EXPECT_EQ(error_of("{} x\n"), "scenes/x.script:1: emotion tag is empty (give weights or an intensity)");
}

TEST(Script, PauseTagsLeaveTheTextAndKeepTheirPlaceAndLength) {
  const Script s = parse_script("{anger=1} 你好 [pause 0.8s] 我很好[pause 250ms]\n[pause 1.5s]\n[pause 2s]\nYes [pause 0.5s] no.\n[pause 3s]\n",
                                "x.script");
  ASSERT_EQ(s.lines.size(), 2u);
  EXPECT_EQ(s.lines[0].text, "你好 我很好");
  ASSERT_EQ(s.lines[0].pauses.size(), 2u);
  EXPECT_EQ(s.lines[0].pauses[0].position, 3u);  // before 我, in code points
  EXPECT_DOUBLE_EQ(s.lines[0].pauses[0].seconds, 0.8);
  EXPECT_EQ(s.lines[0].pauses[1].position, 6u);  // the line's end
  EXPECT_DOUBLE_EQ(s.lines[0].pauses[1].seconds, 0.25);
  EXPECT_DOUBLE_EQ(s.lines[0].pause_before, 0.0);
  // Pause lines between dialogue add up before the next line; after the last, to the tail.
  EXPECT_EQ(s.lines[1].text, "Yes no.");
  EXPECT_DOUBLE_EQ(s.lines[1].pause_before, 3.5);
  EXPECT_EQ(s.lines[1].pauses[0].position, 4u);
  EXPECT_DOUBLE_EQ(s.tail_pause, 3.0);
}

TEST(Script, MalformedPausesAreOneLineErrors) {
  const std::string expected = "', expected [pause SECONDSs] or [pause MILLISECONDSms], above 0 and at most 60 s";
  EXPECT_EQ(error_of("x [pause 0.8] y\n"), "scenes/x.script:1: malformed pause '[pause 0.8]" + expected);
  EXPECT_EQ(error_of("ok\nx [pause] y\n"), "scenes/x.script:2: malformed pause '[pause]" + expected);
  EXPECT_EQ(error_of("[pause -1s]\nx\n"), "scenes/x.script:1: malformed pause '[pause -1s]" + expected);
  EXPECT_EQ(error_of("x [pause 0s]\n"), "scenes/x.script:1: malformed pause '[pause 0s]" + expected);
  EXPECT_EQ(error_of("x [pause 61s]\n"), "scenes/x.script:1: malformed pause '[pause 61s]" + expected);
  EXPECT_EQ(error_of("x [pause nans]\n"), "scenes/x.script:1: malformed pause '[pause nans]" + expected);
  EXPECT_EQ(error_of("x [pause 1 s]\n"), "scenes/x.script:1: malformed pause '[pause 1 s]" + expected);
  EXPECT_EQ(error_of("x [pauses 1s]\n"), "scenes/x.script:1: malformed pause '[pauses 1s]" + expected);
  EXPECT_EQ(error_of("x [pause 1s\n"), "scenes/x.script:1: pause tag '[pause' is not closed with ']'");
  EXPECT_EQ(error_of("{anger=1} [pause 1s]\n"), "scenes/x.script:1: emotion tag without dialogue text");
  EXPECT_EQ(error_of("x [pause 60s]\n"), "");
}

TEST(Script, MidLineEmotionTagsKeepTheirPlace) {
  const Script s = parse_script("{happiness=1} I was fine {sadness=1 intensity=0.4} until [pause 1s] you {intensity=1} came.\n"
                                "[pause 0.5s] {anger=1} 你好\n",
                                "x.script");
  ASSERT_EQ(s.lines.size(), 2u);
  const ScriptLine& first = s.lines[0];
  EXPECT_EQ(first.text, "I was fine until you came.");
  ASSERT_TRUE(first.tag);
  ASSERT_EQ(first.emotion_tags.size(), 2u);
  EXPECT_EQ(first.emotion_tags[0].position, 11u);  // before "until", in code points
  EXPECT_DOUBLE_EQ((*first.emotion_tags[0].tag.weights)[static_cast<int>(Emotion::sadness)], 1.0);
  EXPECT_DOUBLE_EQ(*first.emotion_tags[0].tag.intensity, 0.4);
  EXPECT_EQ(first.emotion_tags[1].position, 21u);  // before "came"
  EXPECT_FALSE(first.emotion_tags[1].tag.weights);
  ASSERT_EQ(first.pauses.size(), 1u);
  EXPECT_EQ(first.pauses[0].position, 17u);
  // A tag before the first word of a line without one (after a [pause]) is the line's.
  EXPECT_TRUE(s.lines[1].emotion_tags.empty());
  ASSERT_TRUE(s.lines[1].tag);
  EXPECT_DOUBLE_EQ((*s.lines[1].tag->weights)[static_cast<int>(Emotion::anger)], 1.0);
  EXPECT_EQ(s.lines[1].text, "你好");
}

TEST(Script, MalformedMidLineEmotionTagsAreOneLineErrors) {
  EXPECT_EQ(error_of("ok {sadness=1 then\n"), "scenes/x.script:1: emotion tag opened with '{' is not closed");
  EXPECT_EQ(error_of("x\nok {sad=1} then\n"),
            "scenes/x.script:2: unknown tag field 'sad' (expected happiness, anger, sadness, fear, surprise or intensity)");
  EXPECT_EQ(error_of("ok then {sadness=1}\n"), "scenes/x.script:1: emotion tag with no dialogue after it");
  EXPECT_EQ(error_of("ok {}\n"), "scenes/x.script:1: emotion tag is empty (give weights or an intensity)");
  EXPECT_EQ(error_of("ok {sadness=1} then\n"), "");
}

TEST(Script, GazeTagsAndLinesKeepWhereTheyStand) {
  const Script s = parse_script("[target lamp -0.3 0.2 1.5]\n[gaze left]\n"
                                "I look at you [gaze camera] and then [gaze lamp] there\n"
                                "[pause 1s]\n[gaze 0.1 -0.2 2]\nYes [gaze up]\n[gaze down]\n",
                                "x.script");
  ASSERT_TRUE(s.opening_gaze);
  EXPECT_EQ(s.opening_gaze->kind, GazeTarget::Kind::left);
  ASSERT_EQ(s.lines.size(), 2u);
  const ScriptLine& first = s.lines[0];
  EXPECT_EQ(first.text, "I look at you and then there");
  ASSERT_EQ(first.gazes.size(), 3u);
  EXPECT_EQ(first.gazes[0].position, 14u);  // before "and"
  EXPECT_EQ(first.gazes[0].target.kind, GazeTarget::Kind::camera);
  EXPECT_EQ(first.gazes[1].position, 23u);  // before "there"
  EXPECT_EQ(first.gazes[1].target.kind, GazeTarget::Kind::point);
  EXPECT_EQ(first.gazes[1].target.point, (std::array<double, 3>{-0.3, 0.2, 1.5}));
  // A [gaze] line applies from the end of the line before it, after the [pause] lines between.
  EXPECT_EQ(first.gazes[2].position, 28u);
  EXPECT_DOUBLE_EQ(first.gazes[2].delay, 1.0);
  EXPECT_EQ(first.gazes[2].target.point, (std::array<double, 3>{0.1, -0.2, 2.0}));
  EXPECT_DOUBLE_EQ(s.lines[1].pause_before, 1.0);
  ASSERT_EQ(s.lines[1].gazes.size(), 2u);
  EXPECT_EQ(s.lines[1].gazes[0].position, 3u);  // after the last word: the line's end
  EXPECT_EQ(s.lines[1].gazes[0].target.kind, GazeTarget::Kind::up);
  EXPECT_EQ(s.lines[1].gazes[1].target.kind, GazeTarget::Kind::down);
}

TEST(Script, MalformedGazeTagsAreOneLineErrors) {
  const std::string expected =
      "', expected [gaze camera], [gaze left|right|up|down], [gaze NAME] or [gaze X Y Z] (metres from between the eyes, Z > 0 in front)";
  EXPECT_EQ(error_of("x [gaze] y\n"), "scenes/x.script:1: malformed gaze '[gaze]" + expected);
  EXPECT_EQ(error_of("ok\n[gaze 1 2]\n"), "scenes/x.script:2: malformed gaze '[gaze 1 2]" + expected);
  EXPECT_EQ(error_of("x [gaze 0 0 -1] y\n"), "scenes/x.script:1: malformed gaze '[gaze 0 0 -1]" + expected);
  EXPECT_EQ(error_of("x [gaze 0 nan 1] y\n"), "scenes/x.script:1: malformed gaze '[gaze 0 nan 1]" + expected);
  EXPECT_EQ(error_of("x [gaze lamp] y\n"),
            "scenes/x.script:1: unknown gaze target 'lamp' (expected camera, left, right, up, down, X Y Z or a name from an "
            "earlier [target NAME X Y Z])");
  EXPECT_EQ(error_of("x [gaze left y\n"), "scenes/x.script:1: gaze tag '[gaze' is not closed with ']'");
  EXPECT_EQ(error_of("[gazes left] y\n"), "scenes/x.script:1: unknown tag '[gazes left]'");
  const std::string target =
      "', expected [target NAME X Y Z] on a line of its own: NAME letters, digits, '_' or '-' (not camera, left, right, up or "
      "down), X Y Z metres from between the eyes, Z > 0 in front";
  EXPECT_EQ(error_of("[target camera 0 0 1]\nx\n"), "scenes/x.script:1: malformed target '[target camera 0 0 1]" + target);
  EXPECT_EQ(error_of("[target lamp 0 0]\nx\n"), "scenes/x.script:1: malformed target '[target lamp 0 0]" + target);
  EXPECT_EQ(error_of("[target lamp 0 0 1] x\n"), "scenes/x.script:1: malformed target '[target lamp 0 0 1] x" + target);
  EXPECT_EQ(error_of("[target lamp 0 0 1]\n[target lamp 1 0 1]\nx\n"), "scenes/x.script:2: gaze target 'lamp' is named twice");
  EXPECT_EQ(error_of("[target lamp 0 0 1]\nx [gaze lamp] y\n"), "");
}

TEST(Script, LinesWithoutNamesAreOneUnnamedSpeaker) {
  const Script s = parse_script("Well, then: go.\n10:30 is late.\n你好\n", "x.script");
  ASSERT_EQ(s.speakers, std::vector<std::string>{""});
  EXPECT_EQ(s.face, "");
  EXPECT_EQ(s.lines[0].text, "Well, then: go.");  // "Well, then" has a space: no name
  EXPECT_EQ(s.lines[1].text, "10:30 is late.");   // a name starts with a letter
  EXPECT_TRUE(s.cast.empty());
}

TEST(Script, DialogueNamesSpeakersAndTheCastGivesVoices) {
  const Script s = parse_script(
      "[shot talk]\n"
      "[cast LI variant=f3 pitch=70 rate=160]\n"
      "[cast Ann voice=en-gb-scotland]\n"
      "Ann: {anger=1} How dare you!\n"
      "LI：你好 [pause 0.5s] 再见\n"
      "小明: 我也来了\n"
      "[face LI]\n"
      "Ann: Fine.\n",
      "x.script");
  ASSERT_EQ(s.lines.size(), 4u);
  EXPECT_EQ(s.lines[0].speaker, "Ann");
  EXPECT_EQ(s.lines[0].text, "How dare you!");
  ASSERT_TRUE(s.lines[0].tag);
  EXPECT_EQ(s.lines[1].speaker, "LI");  // a full-width colon too
  EXPECT_EQ(s.lines[1].text, "你好 再见");
  EXPECT_EQ(s.lines[1].pauses.at(0).position, 3u);
  EXPECT_EQ(s.lines[2].speaker, "小明");
  EXPECT_EQ(s.speakers, (std::vector<std::string>{"Ann", "LI", "小明"}));
  EXPECT_EQ(s.face, "LI");
  EXPECT_EQ(s.face_line, 7);
  ASSERT_EQ(s.cast.size(), 2u);
  const CastEntry* li = s.cast_entry("LI");
  ASSERT_TRUE(li);
  EXPECT_EQ(li->line_number, 2);
  EXPECT_EQ(*li->variant, "f3");
  EXPECT_EQ(*li->pitch, 70);
  EXPECT_EQ(*li->rate, 160);
  EXPECT_FALSE(li->voice);
  EXPECT_EQ(*s.cast_entry("Ann")->voice, "en-gb-scotland");
  EXPECT_FALSE(s.cast_entry("小明"));
  // Without [face] the face is the first line's speaker.
  EXPECT_EQ(parse_script("B: x\nA: y\n", "x.script").face, "B");
}

TEST(Script, MalformedCastAndUnknownSpeakersAreOneLineErrors) {
  EXPECT_EQ(error_of("[cast A pitch=101]\nA: x\n"), "scenes/x.script:1: cast field 'pitch' must be a whole number from 0 to 100, got '101'");
  EXPECT_EQ(error_of("[cast A rate=79]\nA: x\n"), "scenes/x.script:1: cast field 'rate' must be a whole number from 80 to 450, got '79'");
  EXPECT_EQ(error_of("[cast A pitch=5.5]\nA: x\n"), "scenes/x.script:1: cast field 'pitch' must be a whole number from 0 to 100, got '5.5'");
  EXPECT_EQ(error_of("[cast A pitch=]\nA: x\n"), "scenes/x.script:1: cast field 'pitch' must be a whole number from 0 to 100, got ''");
  EXPECT_EQ(error_of("[cast A tone=3]\nA: x\n"), "scenes/x.script:1: unknown cast field 'tone' (expected voice, variant, pitch or rate)");
  EXPECT_EQ(error_of("[cast A pitch]\nA: x\n"), "scenes/x.script:1: cast field 'pitch' is not NAME=VALUE");
  EXPECT_EQ(error_of("[cast A pitch=1 pitch=2]\nA: x\n"), "scenes/x.script:1: cast field 'pitch' given twice");
  EXPECT_EQ(error_of("[cast A variant=../f3]\nA: x\n"),
            "scenes/x.script:1: cast field 'variant' must be an espeak-ng name (letters, digits, '-' or '_'), got '../f3'");
  EXPECT_EQ(error_of("[cast]\nA: x\n"), "scenes/x.script:1: malformed cast entry, expected '[cast NAME voice=V variant=V pitch=P rate=R]'");
  EXPECT_EQ(error_of("[cast A pitch=1\nA: x\n"), "scenes/x.script:1: malformed cast entry, expected '[cast NAME voice=V variant=V pitch=P rate=R]'");
  EXPECT_EQ(error_of("[cast a,b]\nA: x\n"), "scenes/x.script:1: cast name 'a,b' must be 1 to 32 letters, digits, '_' or '-', starting with a letter");
  EXPECT_EQ(error_of("[cast A]\n[cast A pitch=3]\nA: x\n"), "scenes/x.script:2: cast entry for 'A' given twice");
  EXPECT_EQ(error_of("A: x\n[cast A]\n"), "scenes/x.script:2: cast entries come before the dialogue");
  EXPECT_EQ(error_of("[cast B]\nA: x\n"), "scenes/x.script:1: cast entry for unknown speaker 'B': no line begins 'B: '");
  EXPECT_EQ(error_of("[face B]\nA: x\n"), "scenes/x.script:1: face of unknown speaker 'B': no line begins 'B: '");
  EXPECT_EQ(error_of("[face A]\n[face A]\nA: x\n"), "scenes/x.script:2: a shot has one face: '[face NAME]' only once");
  EXPECT_EQ(error_of("[face]\nA: x\n"), "scenes/x.script:1: malformed face tag, expected '[face NAME]', NAME 1 to 32 letters, digits, '_' or '-', starting with a letter");
  EXPECT_EQ(error_of("A: x\nno name\n"),
            "scenes/x.script:2: line names no speaker, but line 1 is A's: in a dialogue every line begins 'NAME: '");
  EXPECT_EQ(error_of("A:   \n"), "scenes/x.script:1: speaker 'A' without dialogue text");
  EXPECT_EQ(error_of("A: {anger=1}\n"), "scenes/x.script:1: emotion tag without dialogue text");
}

}  // namespace mien::anim
