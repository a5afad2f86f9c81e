// A dialogue (docs/timeline.md, "Dialogue"): the shot's face speaks its own lines and listens to
// the others', which are heard in the sound while its lips rest and it reacts.
#include "base/data_path.h"
#include "base/input_error.h"
#include "anim/timeline/timeline.h"

#include <gtest/gtest.h>

#include "tests/anim/built_in_characters.h"
#include "tests/anim/speech/median_f0.h"
#include "tests/anim/timeline/loaded_timeline_models.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mien::anim {
namespace {

const char* kDialogue =
    "[shot talk]\n"
    "[cast MEI variant=f3 pitch=70]\n"
    "[cast TOM pitch=30 rate=160]\n"
    "MEI: {happiness=1 intensity=0.8} 今天的天气真好，我们出去走走吧！\n"
    "TOM: {anger=1 intensity=1} No, I have far too much work to do today.\n"
    "MEI: 那好吧。\n";

Timeline plan(const std::optional<std::string>& face = std::nullopt) {
  TimelineSettings settings;
  settings.face = face;
  return plan_timeline(timeline_models(), parse_script(kDialogue, "talk.script"), settings);
}

const Timeline& on_mei() {
  static const Timeline t = plan();
  return t;
}

double rms(const Utterance& u, double from, double to) {
  const auto a = static_cast<std::size_t>(from * u.sample_rate), b = static_cast<std::size_t>(to * u.sample_rate);
  double sum = 0;
  for (std::size_t i = a; i < b; ++i) sum += (u.samples[i] / 32768.0) * (u.samples[i] / 32768.0);
  return std::sqrt(sum / static_cast<double>(b - a));
}

TEST(Dialogue, TheFaceIsTheFirstSpeakerAndEachLineKeepsItsSpeaker) {
  const Timeline& t = on_mei();
  EXPECT_EQ(t.face, "MEI");
  ASSERT_EQ(t.lines.size(), 3u);
  EXPECT_EQ(t.lines[0].speaker, "MEI");
  EXPECT_EQ(t.lines[1].speaker, "TOM");
  EXPECT_EQ(t.lines[2].speaker, "MEI");
}

TEST(Dialogue, EachSpeakerIsHeardInTheirCastVoice) {
  const Timeline& t = on_mei();
  std::vector<double> f0;
  for (const TimedLine& l : t.lines) {
    const auto spoken = std::count_if(t.audio.phonemes.begin(), t.audio.phonemes.end(), [&](const PhonemeTiming& p) {
      return p.start >= l.start && p.start < l.end && !is_pause_symbol(p.symbol);
    });
    f0.push_back(test::median_f0(t.audio, l.start, l.end));
    std::printf("%s (line %d): median F0 %.1f Hz, %.1f phonemes a second\n", l.speaker.c_str(), l.line_number, f0.back(),
                static_cast<double>(spoken) / (l.end - l.start));
  }
  // MEI's f3 variant at pitch 70 is far above TOM's default voice at pitch 30.
  EXPECT_GT(f0[0], 1.5 * f0[1]);
  EXPECT_GT(f0[2], 1.5 * f0[1]);
}

TEST(Dialogue, AnotherSpeakersLineIsHeardWhileTheLipsRest) {
  const Timeline& t = on_mei();
  const TimedLine& tom = t.lines[1];
  // The sound holds every line, TOM's too, and lasts the timeline's duration.
  EXPECT_EQ(t.audio.samples.size(), static_cast<std::size_t>(std::llround(t.duration * t.audio.sample_rate)));
  EXPECT_GT(rms(t.audio, tom.start, tom.end), 0.02);
  EXPECT_GT(rms(t.audio, t.lines[0].start, t.lines[0].end), 0.02);

  const FaceAnimator animator(test::built_in(true), load_expression_rig(data_path("anim/expression/data/expression_rig.json")));
  const double rest_gap = animator.lip_gap(animator.pose(t.frames.front()));  // the lead-in: lips at rest
  double own_max = 0;
  int listening = 0;
  for (const FrameState& f : t.frames) {
    if (f.t >= t.lines[0].start && f.t < t.lines[0].end) own_max = std::max(own_max, f.speech_weight);
    if (f.t < tom.start || f.t >= tom.end) continue;
    ++listening;
    EXPECT_EQ(f.speech_weight, 0.0) << f.t;  // eq. 17 gives the lips no weight
    EXPECT_NEAR(animator.lip_gap(animator.pose(f)), rest_gap, 1e-3) << f.t;
  }
  EXPECT_GT(listening, 48);  // TOM speaks over two seconds
  EXPECT_GT(own_max, 0.5);   // MEI's own line moves her lips
}

TEST(Dialogue, TheFacesPhonemesAreItsOwnLines) {
  const Timeline& t = on_mei();
  const std::vector<PhonemeTiming> own = face_phonemes(t);
  ASSERT_EQ(own.size(), t.audio.phonemes.size());
  int mei = 0;
  for (std::size_t i = 0; i < own.size(); ++i) {
    const bool toms = own[i].start >= t.lines[1].start && own[i].start < t.lines[1].end;
    EXPECT_EQ(own[i].symbol, toms ? "_" : t.audio.phonemes[i].symbol);
    mei += !toms && !is_pause_symbol(own[i].symbol);
  }
  EXPECT_GT(mei, 20);
}

TEST(Dialogue, TheListenerReactsWithAFaintCopyOfTheSpeakersEmotion) {
  const Timeline& t = on_mei();
  const TimedLine& tom = t.lines[1];
  const FrameState& mid = t.frames.at(static_cast<std::size_t>(std::lround((tom.start + tom.end) / 2 * t.fps)));
  EXPECT_NEAR(mid.intensity, TimelineSettings{}.listener_reaction * tom.intensity, 1e-9);
  EXPECT_NEAR(mid.emotion[static_cast<std::size_t>(Emotion::anger)], 1.0, 1e-9);
  // It begins as TOM's line does, not before: she cannot know what he will say.
  const auto frame_at = [&](double seconds) { return t.frames.at(static_cast<std::size_t>(std::floor(seconds * t.fps))); };
  EXPECT_EQ(frame_at(tom.start).emotion[static_cast<std::size_t>(Emotion::anger)], 0.0);
  EXPECT_GT(frame_at(tom.start + 0.2).emotion[static_cast<std::size_t>(Emotion::anger)], 0.1);
  // Her own line shows her own emotion at its full intensity.
  const TimedLine& mei = t.lines[0];
  EXPECT_NEAR(t.frames.at(static_cast<std::size_t>(std::lround((mei.start + mei.end) / 2 * t.fps))).intensity, 0.8, 1e-9);
}

TEST(Dialogue, BlinksAndGazeGoOnWhileListening) {
  const Timeline& t = on_mei();
  const TimedLine& tom = t.lines[1];
  double low_yaw = 1, high_yaw = -1;
  for (const FrameState& f : t.frames)
    if (f.t >= tom.start && f.t < tom.end) low_yaw = std::min(low_yaw, f.gaze_yaw), high_yaw = std::max(high_yaw, f.gaze_yaw);
  EXPECT_GT(high_yaw - low_yaw, 1e-4);  // saccades around the camera
  EXPECT_TRUE(std::any_of(t.frames.begin(), t.frames.end(), [](const FrameState& f) { return f.blink > 0.5; }));
}

TEST(Dialogue, TheOtherSpeakersShotSpeaksHisLinesOverTheSameSound) {
  const Timeline& mei = on_mei();
  const Timeline tom = plan("TOM");
  EXPECT_EQ(tom.face, "TOM");
  EXPECT_EQ(tom.audio.samples, mei.audio.samples);
  const TimedLine& line = tom.lines[1];
  double largest = 0;
  for (const FrameState& f : tom.frames)
    if (f.t >= line.start && f.t < line.end) largest = std::max(largest, f.speech_weight);
  EXPECT_GT(largest, 0.5);
  for (const FrameState& f : tom.frames)
    if (f.t >= tom.lines[0].start && f.t < tom.lines[0].end) EXPECT_EQ(f.speech_weight, 0.0) << f.t;
}

TEST(Dialogue, AFaceThatSpeaksNoLineIsAnInputError) {
  try {
    plan("ANN");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "talk.script: no line is spoken by 'ANN', the face asked for");
  }
}

TEST(Dialogue, ACastVoiceEspeakLacksNamesItsEntry) {
  const auto error = [](const std::string& script) {
    try {
      plan_timeline(timeline_models(), parse_script(script, "v.script"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("[cast A variant=nosuch]\nA: hi\n"),
            "v.script:1: cast entry for 'A': espeak-ng has no voice variant 'nosuch' (espeak-ng-data/voices/!v)");
  EXPECT_EQ(error("[cast A]\n[cast B voice=xx-nosuch]\nA: hi\nB: ho\n"), "v.script:2: cast entry for 'B': espeak-ng has no voice 'xx-nosuch'");
}

}  // namespace
}  // namespace mien::anim
