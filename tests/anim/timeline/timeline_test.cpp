#include "anim/timeline/timeline.h"

#include <gtest/gtest.h>

#include "tests/anim/timeline/loaded_timeline_models.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace mien::anim {
namespace {

const Timeline& two_lines() {
  static const Timeline t = plan_timeline(timeline_models(), 
      parse_script("[shot t]\n{happiness=1 intensity=1} 你好\n{anger=1 intensity=0.5} No way!\n", "t.script"));
  return t;
}

TEST(Timeline, LinesFollowEachOtherWithTheSettingsPauses) {
  const Timeline& t = two_lines();
  const TimelineSettings s;
  ASSERT_EQ(t.lines.size(), 2u);
  EXPECT_DOUBLE_EQ(t.lines[0].start, s.lead_in);
  EXPECT_GT(t.lines[0].end, t.lines[0].start + 0.3);
  EXPECT_NEAR(t.lines[1].start, t.lines[0].end + s.line_gap, 1e-9);
  EXPECT_NEAR(t.duration, t.lines[1].end + s.tail, 1e-9);
  EXPECT_EQ(static_cast<int>(t.frames.size()), static_cast<int>(std::ceil(t.duration * s.fps)));
  EXPECT_EQ(t.lines[0].pinyin, "ni3 hao3");
  EXPECT_TRUE(t.lines[1].pinyin.empty());
  EXPECT_EQ(t.audio.samples.size(), static_cast<std::size_t>(std::llround(t.duration * t.audio.sample_rate)));
}

// The silent run of samples (|x| below -60 dBFS) around time t: its length in seconds.
double silent_span(const Utterance& audio, double t) {
  const auto silent = [&](long long i) { return std::abs(audio.samples[static_cast<std::size_t>(i)]) < 33; };
  const auto n = static_cast<long long>(audio.samples.size());
  long long first = std::llround(t * audio.sample_rate), last = first;
  while (first > 0 && silent(first - 1)) --first;
  while (last < n && silent(last)) ++last;
  return static_cast<double>(last - first) / audio.sample_rate;
}

TEST(Timeline, PunctuationAndSpelledPausesAreSilencesOfTheirLength) {
  const Script script = parse_script("[shot p]\n你好，我很好。我……不知道 [pause 0.8s] Well, fine. So... [pause 1.2s]\n[pause 2s]\nYes.\n[pause 1s]\n", "p.script");
  const Timeline t = plan_timeline(timeline_models(), script);
  const TimelineSettings s;
  ASSERT_EQ(t.lines.size(), 2u);
  const std::vector<TimedPause>& pauses = t.lines[0].pauses;
  const std::vector<std::pair<PauseKind, double>> expected = {
      {PauseKind::comma, s.comma_pause}, {PauseKind::sentence_end, s.sentence_pause}, {PauseKind::ellipsis, s.ellipsis_pause},
      {PauseKind::spelled, 0.8},         {PauseKind::comma, s.comma_pause},           {PauseKind::sentence_end, s.sentence_pause},
      {PauseKind::spelled, 1.2}};
  ASSERT_EQ(pauses.size(), expected.size());
  for (std::size_t k = 0; k < pauses.size(); ++k) {
    EXPECT_EQ(pauses[k].kind, expected[k].first) << k;
    EXPECT_NEAR(pauses[k].end - pauses[k].start, expected[k].second, 0.5 / t.audio.sample_rate) << k;
    // The WAV is silent over the pause and espeak's own clause end adds at most 0.1 s to it
    // (the last pause runs on into the gap between the lines).
    const double span = silent_span(t.audio, (pauses[k].start + pauses[k].end) / 2);
    EXPECT_GE(span, expected[k].second - 1e-9) << k;
    if (k + 1 < pauses.size()) EXPECT_LT(span, expected[k].second + 0.1) << k << " " << span;
  }
  // The line ends with its last pause; [pause] lines lengthen the gap and the tail.
  EXPECT_NEAR(pauses.back().end, t.lines[0].end, 1e-9);
  EXPECT_NEAR(t.lines[1].start, t.lines[0].end + s.line_gap + 2.0, 1e-9);
  EXPECT_NEAR(t.duration, t.lines[1].end + s.tail + 1.0, 1e-9);
  EXPECT_GE(silent_span(t.audio, t.lines[0].end + 1.0), s.line_gap + 2.0);
}

TEST(Timeline, APauseBeforeTheFirstWordDelaysIt) {
  const Timeline t = plan_timeline(timeline_models(), parse_script("[pause 0.5s] 你好\n", "q.script"));
  ASSERT_EQ(t.lines[0].pauses.size(), 1u);
  EXPECT_NEAR(t.lines[0].pauses[0].start, t.lines[0].start, 1e-9);
  EXPECT_NEAR(t.lines[0].pauses[0].end, t.lines[0].start + 0.5, 1e-9);
  EXPECT_GE(t.audio.phonemes.front().end, t.lines[0].start + 0.5);
  EXPECT_GE(silent_span(t.audio, t.lines[0].start + 0.25), 0.5 + TimelineSettings{}.lead_in - 1e-9);
}

TEST(Timeline, SoundIs48kHzTimedAsEspeaksNativeRate) {
  const Script script = parse_script("[shot r]\n你好，我很好\nHello there.\n", "r.script");
  TimelineSettings native;
  native.sample_rate = 0;
  const Timeline a = plan_timeline(timeline_models(), script), b = plan_timeline(timeline_models(), script, native);
  EXPECT_EQ(a.audio.sample_rate, 48000);
  EXPECT_EQ(b.audio.sample_rate, 22050);
  // The timing is espeak's either way, and each track is the timeline's length to the sample.
  EXPECT_EQ(a.duration, b.duration);
  ASSERT_EQ(a.audio.phonemes.size(), b.audio.phonemes.size());
  for (std::size_t i = 0; i < a.audio.phonemes.size(); ++i) EXPECT_EQ(a.audio.phonemes[i].start, b.audio.phonemes[i].start);
  EXPECT_EQ(a.audio.samples.size(), static_cast<std::size_t>(std::llround(a.duration * 48000)));
  EXPECT_EQ(b.audio.samples.size(), static_cast<std::size_t>(std::llround(b.duration * 22050)));
  // The same sound: equal level, and the voice starts at the same moment (within a sample of 22050 Hz).
  const auto level = [](const Utterance& u) {
    double sum = 0;
    for (int16_t x : u.samples) sum += double(x) * x;
    return std::sqrt(sum / u.samples.size());
  };
  EXPECT_NEAR(20 * std::log10(level(a.audio) / level(b.audio)), 0.0, 0.05);
  const auto onset = [](const Utterance& u) {
    std::size_t i = 0;
    while (std::abs(u.samples[i]) < 300) ++i;
    return static_cast<double>(i) / u.sample_rate;
  };
  EXPECT_NEAR(onset(a.audio), onset(b.audio), 1.0 / 22050);
  EXPECT_NEAR(onset(a.audio), a.lines[0].start, 0.05);
}

TEST(Timeline, PhonemesLieInsideTheirLines) {
  const Timeline& t = two_lines();
  ASSERT_FALSE(t.audio.phonemes.empty());
  for (const PhonemeTiming& p : t.audio.phonemes) {
    const bool in_a_line = (p.start >= t.lines[0].start - 1e-9 && p.end <= t.lines[0].end + 1e-9) ||
                           (p.start >= t.lines[1].start - 1e-9 && p.end <= t.lines[1].end + 1e-9);
    EXPECT_TRUE(in_a_line) << p.symbol << " " << p.start;
  }
}

TEST(Timeline, TaggedEmotionHoldsAndChangesBeforeTheNextLine) {
  const Timeline& t = two_lines();
  const auto frame_at = [&](double time) { return t.frames[static_cast<std::size_t>(std::floor(time * t.fps))]; };
  EXPECT_DOUBLE_EQ(frame_at(0.0).intensity, 0.0);  // neutral before the expression builds
  const FrameState during_first = frame_at(0.5 * (t.lines[0].start + t.lines[0].end));
  EXPECT_DOUBLE_EQ(during_first.emotion[static_cast<int>(Emotion::happiness)], 1.0);
  EXPECT_DOUBLE_EQ(during_first.intensity, 1.0);
  EXPECT_GT(during_first.simple_au.mouth_curve, 0.0);
  const FrameState during_second = frame_at(0.5 * (t.lines[1].start + t.lines[1].end));
  EXPECT_DOUBLE_EQ(during_second.emotion[static_cast<int>(Emotion::anger)], 1.0);
  EXPECT_DOUBLE_EQ(during_second.intensity, 0.5);
  EXPECT_GT(during_second.simple_au.brow_close, 0.0);
  // The change is under way before the second line starts.
  const FrameState before_second = frame_at(t.lines[1].start - TimelineSettings{}.emotion_transition / 2);
  EXPECT_GT(before_second.emotion[static_cast<int>(Emotion::anger)], 0.05);
  EXPECT_LT(before_second.emotion[static_cast<int>(Emotion::anger)], 0.95);
}

// Issue 7: no simplified AU changes by more than max_au_step between frames, even where one
// full-intensity emotion follows another (a change that emotion_transition alone would make in
// steps over 0.15 takes longer).
TEST(Timeline, NoSimplifiedAUStepsMoreThanTheLimitBetweenFrames) {
  const Timeline t = plan_timeline(
      timeline_models(),
      parse_script("[shot swings]\n{anger=1 intensity=1} 你怎么敢这样！\n{happiness=1 intensity=1} 太好了！\n"
                   "{surprise=1 intensity=1} 真的吗？\n{sadness=1 intensity=1} 我很难过。\n",
                   "swings.script"),
      TimelineSettings{});
  double largest = 0;
  for (std::size_t f = 1; f < t.frames.size(); ++f) {
    const auto a = t.frames[f - 1].simple_au.as_array(), b = t.frames[f].simple_au.as_array();
    for (std::size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::abs(a[i] - b[i]));
  }
  EXPECT_LE(largest, TimelineSettings{}.max_au_step);
  EXPECT_GT(largest, 0.05);  // the face does change
}

TEST(Timeline, EveryFramesAUsFollowFromItsEmotionAndIntensity) {
  // Also during transitions: the blend runs where the emotion model is linear.
  for (const FrameState& f : two_lines().frames) {
    const SimpleAU expected = timeline_models().emotion.simple_au(f.emotion, f.intensity);
    EXPECT_NEAR(f.simple_au.mouth_curve, expected.mouth_curve, 1e-9) << f.t;
    EXPECT_NEAR(f.simple_au.brow_close, expected.brow_close, 1e-9) << f.t;
    double sum = 0;
    for (double w : f.emotion) sum += w;
    EXPECT_NEAR(sum, 1.0, 1e-9) << f.t;
  }
}

TEST(Timeline, SpeechWeightAndLipsFollowTheVoice) {
  const Timeline& t = two_lines();
  EXPECT_LT(t.frames.front().speech_weight, 0.05);
  EXPECT_LT(t.frames.back().speech_weight, 0.05);
  EXPECT_DOUBLE_EQ(t.frames.front().lip.mouth_open, 0.0);
  double loudest = 0, widest = 0;
  for (const FrameState& f : t.frames) {
    loudest = std::max(loudest, f.speech_weight);
    widest = std::max(widest, f.lip.mouth_open);
  }
  EXPECT_GT(loudest, 0.8);
  EXPECT_GT(widest, 0.3);
}

// A Latin word inside a Mandarin line (docs/text.md, "Latin words in a Chinese line") is said by
// the English voice in its place: its phonemes between the Mandarin ones, in order, inside the
// line, and the lips move on them.
TEST(Timeline, LatinWordsInAChineseLineAreSpokenInPlaceWithLips) {
  const Timeline t = plan_timeline(timeline_models(),
      parse_script("[shot t]\n我用iPhone拍了一张照片\n他得了NBA冠军\n", "t.script"));
  ASSERT_EQ(t.lines.size(), 2u);
  for (std::size_t n = 0; n < t.lines.size(); ++n) {
    const TimedLine& line = t.lines[n];
    std::string languages;  // one letter per run of phonemes of one language: "mem" expected
    std::vector<std::string> english;
    double english_start = 1e9, english_end = -1, previous_start = -1;
    for (const PhonemeTiming& p : t.audio.phonemes) {
      if (is_pause_symbol(p.symbol) || p.start < line.start - 1e-9 || p.end > line.end + 1e-9) continue;
      EXPECT_GE(p.start, previous_start) << p.symbol;
      EXPECT_LE(p.start, p.end) << p.symbol;
      previous_start = p.start;
      const char l = p.language == "english" ? 'e' : 'm';
      if (languages.empty() || languages.back() != l) languages.push_back(l);
      if (l == 'e') {
        english.push_back(p.symbol);
        english_start = std::min(english_start, p.start);
        english_end = std::max(english_end, p.end);
      }
    }
    EXPECT_EQ(languages, "mem") << line.text;
    if (n == 0) {
      EXPECT_EQ(english, (std::vector<std::string>{"aI", "f", "oU", "n"}));  // iPhone
    } else {
      // N-B-A letter by letter: "en", "bee", "ay".
      ASSERT_GE(english.size(), 5u);
      EXPECT_EQ(english.front(), "E");
      EXPECT_NE(std::find(english.begin(), english.end(), "b"), english.end());
      EXPECT_EQ(english.back(), "eI");
    }
    // The lips move on the English span: open and close again within it, and eq. 17 gives them
    // the face as on the Mandarin words (the span's speech weight reaches half the line's peak).
    double lowest = 1, highest = 0, loudest = 0, line_loudest = 0;
    for (const FrameState& f : t.frames) {
      if (f.t >= line.start && f.t <= line.end) line_loudest = std::max(line_loudest, f.speech_weight);
      if (f.t >= english_start && f.t <= english_end) {
        lowest = std::min(lowest, f.lip.mouth_open);
        highest = std::max(highest, f.lip.mouth_open);
        loudest = std::max(loudest, f.speech_weight);
      }
    }
    EXPECT_GT(highest - lowest, 0.1) << line.text;
    EXPECT_GT(loudest, 0.5 * line_loudest) << line.text;
  }
}

TEST(Timeline, LineWithNothingToSpeakIsRejected) {
  EXPECT_THROW(plan_timeline(timeline_models(), parse_script("[shot t]\n！！\n", "t.script")), InputError);
}

// A planned shot renders what timeline.json holds: every field the pose reads must come back, or
// `mien render` shows a face without its blinks, gaze, head motion or closed lips.
TEST(Timeline, FramesReadBackFromTheJsonAsPlanned) {
  const Timeline t = plan_timeline(timeline_models(), parse_script("[shot rt]\n{anger=1} 爸爸，不要走，我很难过。\n", "rt.script"));
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "rt_timeline.json";
  write_timeline_json(t, std::vector<double>(t.frames.size(), 0.0), file);
  std::ifstream in(file);
  const nlohmann::json written = nlohmann::json::parse(in);
  ASSERT_EQ(written.at("frames").size(), t.frames.size());
  double gaze = 0, head = 0, hold = 0, tongue = 0;
  for (std::size_t f = 0; f < t.frames.size(); ++f) {
    const FrameState& a = t.frames[f];
    const FrameState b = frame_state_from_json(written.at("frames")[f]);
    const std::vector<std::pair<double, double>> fields = {
        {a.t, b.t}, {a.intensity, b.intensity}, {a.speech_weight, b.speech_weight},
        {a.lip.mouth_open, b.lip.mouth_open}, {a.lip.mouth_rad, b.lip.mouth_rad}, {a.lip.hold, b.lip.hold},
        {a.lip.teeth, b.lip.teeth}, {a.lip.tongue_tip, b.lip.tongue_tip}, {a.lip.tongue_low, b.lip.tongue_low},
        {a.blink, b.blink}, {a.gaze_yaw, b.gaze_yaw}, {a.gaze_pitch, b.gaze_pitch},
        {a.head_pitch, b.head_pitch}, {a.head_yaw, b.head_yaw}, {a.head_roll, b.head_roll}};
    for (const auto& [planned, read] : fields) EXPECT_NEAR(read, planned, 1e-12) << "frame " << f + 1;
    for (std::size_t e = 0; e < kEmotionCount; ++e) EXPECT_DOUBLE_EQ(b.emotion[e], a.emotion[e]);
    for (std::size_t u = 0; u < 5; ++u) EXPECT_DOUBLE_EQ(b.simple_au.as_array()[u], a.simple_au.as_array()[u]);
    gaze = std::max(gaze, std::abs(a.gaze_yaw));
    head = std::max(head, std::abs(a.head_pitch)), hold = std::max(hold, a.lip.hold);
    tongue = std::max(tongue, a.lip.tongue_tip);
  }
  // The line exercises the fields a reader is likeliest to drop (the b's hold, the n's and l's
  // tongue, gaze and head motion).
  EXPECT_GT(hold, 0.5);
  EXPECT_GT(tongue, 0.1);
  EXPECT_GT(gaze, 0.0);
  EXPECT_GT(head, 0.0);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace mien::anim
