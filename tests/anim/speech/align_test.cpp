#include "anim/speech/align.h"

#include "base/input_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace mien::anim {
namespace {

using Lang = SpeechSegment::Language;

struct Line {
  Lang language;
  std::string text;
};

// The paper's sentences (sec. 3.3), the demo's and a few more, in both voices.
const std::vector<Line>& lines() {
  static const std::vector<Line> l = {
      {Lang::mandarin, "jin1 tian1 de5 yi4 tian1 zhen1 shi4 mei3 hao3 a5"},
      {Lang::mandarin, "wo3 du4 guo4 le5 yi2 ge4 chong1 shi2 er2 you3 qu4 de5 zhou1 mo4"},
      {Lang::mandarin, "zhe4 ge4 fu2 wu4 zhen1 shi4 tai4 cha4 le5"},
      {Lang::mandarin, "wan3 shang4 hao3"},
      {Lang::english, "Today was a truly wonderful day."},
      {Lang::english, "I spent a fulfilling and interesting weekend."},
      {Lang::english, "What a wonderful surprise, I never expected to see you here!"},
      {Lang::english, "How dare you walk in here and lie to my face!"},
  };
  return l;
}

Utterance speak(const Line& line, SpeechVoice voice = {}) {
  return Speaker::shared().speak({{line.language, line.text, 0.0, voice}});
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double x = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(x);
  return k + 1 < v.size() ? v[k] + (x - static_cast<double>(k)) * (v[k + 1] - v[k]) : v[k];
}

// The actor's take: 0.8 times the rate (140 of 175 words a minute) and a higher pitch.
SpeechVoice slower_higher() {
  SpeechVoice voice;
  voice.rate = 140;
  voice.pitch = 70;
  return voice;
}

// The test: espeak at 0.8 times the rate and another pitch stands in for an actor; the
// default rendition is aligned onto it, and its phoneme starts must land on the slow one's.
TEST(Alignment, SlowerHigherRenditionGetsItsOwnPhonemeBoundaries) {
  std::vector<double> errors;
  for (const Line& line : lines()) {
    const Utterance rendition = speak(line), actor = speak(line, slower_higher());
    ASSERT_EQ(rendition.phonemes.size(), actor.phonemes.size()) << line.text;
    const Alignment alignment(rendition, actor, "actor.wav");
    EXPECT_TRUE(alignment.warnings().empty()) << line.text << ": " << alignment.warnings().front();
    std::vector<double> line_errors;
    for (std::size_t k = 0; k < rendition.phonemes.size(); ++k) {
      ASSERT_EQ(rendition.phonemes[k].symbol, actor.phonemes[k].symbol) << line.text;
      line_errors.push_back(std::abs(alignment.to_recording(rendition.phonemes[k].start) - actor.phonemes[k].start));
    }
    std::printf("%-70s ratio %.2f distance %.2f median %5.1f ms p95 %5.1f ms max %5.1f ms\n", line.text.c_str(),
                alignment.speech_ratio(), alignment.mean_distance(), 1000 * quantile(line_errors, 0.5),
                1000 * quantile(line_errors, 0.95), 1000 * quantile(line_errors, 1.0));
    errors.insert(errors.end(), line_errors.begin(), line_errors.end());
  }
  std::printf("all %zu boundaries: median %.1f ms, p95 %.1f ms\n", errors.size(), 1000 * quantile(errors, 0.5),
              1000 * quantile(errors, 0.95));
  EXPECT_LE(quantile(errors, 0.5), 0.020);
  EXPECT_LE(quantile(errors, 0.95), 0.050);
}

TEST(Alignment, MovedPhonemesCoverTheRecordingInOrder) {
  const Utterance rendition = speak(lines()[0]), actor = speak(lines()[0], slower_higher());
  Utterance padded = actor;  // half a second of silence before the actor speaks
  padded.samples.insert(padded.samples.begin(), static_cast<std::size_t>(actor.sample_rate / 2), int16_t{0});
  const double duration = static_cast<double>(padded.samples.size()) / padded.sample_rate;
  const std::vector<PhonemeTiming> moved = Alignment(rendition, padded, "a.wav").phonemes(rendition.phonemes, duration);
  ASSERT_EQ(moved.size(), rendition.phonemes.size() + 1);
  EXPECT_EQ(moved.front().symbol, "_");  // the silence, then the text's phonemes where the actor says them
  EXPECT_DOUBLE_EQ(moved.front().start, 0.0);
  for (std::size_t k = 0; k < actor.phonemes.size(); ++k) {
    EXPECT_EQ(moved[k + 1].symbol, actor.phonemes[k].symbol);
    EXPECT_NEAR(moved[k + 1].start, 0.5 + actor.phonemes[k].start, 0.05) << k;
  }
  EXPECT_DOUBLE_EQ(moved.back().end, duration);
  for (std::size_t k = 1; k < moved.size(); ++k) {
    EXPECT_LT(moved[k].start, moved[k].end);
    EXPECT_DOUBLE_EQ(moved[k].start, moved[k - 1].end);
  }
}

std::string error_of(const Utterance& rendition, const Utterance& recording) {
  try {
    Alignment(rendition, recording, "take.wav");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Alignment, SilenceOrAnotherTextIsAnErrorOrAWarningNeverACrash) {
  const Utterance rendition = speak(lines()[4]);
  Utterance silence = rendition;
  std::fill(silence.samples.begin(), silence.samples.end(), int16_t{0});
  EXPECT_EQ(error_of(rendition, silence).rfind("take.wav: recording is silent", 0), 0u) << error_of(rendition, silence);
  Utterance hiss = rendition;  // a quiet room: -60 dBFS noise
  for (std::size_t i = 0; i < hiss.samples.size(); ++i) hiss.samples[i] = static_cast<int16_t>((i * 7919) % 65 - 32);
  EXPECT_EQ(error_of(rendition, hiss).rfind("take.wav: recording is silent", 0), 0u) << error_of(rendition, hiss);
  Utterance tiny = rendition;
  tiny.samples.resize(100);
  EXPECT_EQ(error_of(rendition, tiny), "take.wav: recording is too short to hold speech");
  // The text said twice: twice as long, a warning.
  const Utterance twice = Speaker::shared().speak({{Lang::english, lines()[4].text + " " + lines()[4].text, 0.0}});
  const Alignment doubled(rendition, twice, "take.wav");
  EXPECT_GT(doubled.speech_ratio(), 1.8);
  ASSERT_FALSE(doubled.warnings().empty());
  EXPECT_NE(doubled.warnings().front().find("take.wav: the recording may not match the line's text"), std::string::npos);
  // Four times as long: an error.
  const Utterance four = Speaker::shared().speak({{Lang::english, std::string(4, ' ') + lines()[4].text + " " + lines()[4].text + " " +
                                                                      lines()[4].text + " " + lines()[4].text, 0.0}});
  EXPECT_EQ(error_of(rendition, four).rfind("take.wav: recording does not match the line's text: its speech lasts", 0), 0u);
  // Another sentence of about the same length: the distance says so (0.93 here; the same text
  // at another rate and pitch is at 0.34-0.36).
  const Alignment other(rendition, speak(lines()[7]), "take.wav");
  ASSERT_FALSE(other.warnings().empty());
  EXPECT_NE(other.warnings().front().find("take.wav: the recording matches the line's text poorly"), std::string::npos);
}

}  // namespace
}  // namespace mien::anim
