// Silence looks like silence (docs/timeline.md, "Silence"): in a pause of a second or more the
// lips rest closed and the face eases from the line's emotion to neutral, coming back as the
// next line begins; shorter pauses keep the emotion.
#include "base/data_path.h"
#include "anim/timeline/timeline.h"

#include <gtest/gtest.h>

#include "tests/anim/timeline/loaded_timeline_models.h"

#include <algorithm>
#include <cstdio>

#include "tests/anim/built_in_characters.h"

namespace mien::anim {
namespace {

const char* kScript =
    "[shot pause]\n{anger=1 intensity=1} This service is a disgrace, and nobody cares.\n"
    "{happiness=1 intensity=0.8} 可是今天的天气真好！\n";

TimelineSettings long_gap() {
  TimelineSettings s;
  s.line_gap = 3.0;  // a pause between the lines, as a script's long pause makes
  return s;
}

const Timeline& paused() {
  static const Timeline t = plan_timeline(timeline_models(), parse_script(kScript, "pause.script"), long_gap());
  return t;
}

const FrameState& at(const Timeline& t, double seconds) {
  return t.frames.at(static_cast<std::size_t>(std::lround(seconds * t.fps)));
}

TEST(Silence, ALongPauseEasesTheFaceToNeutralAndBack) {
  const Timeline& t = paused();
  const TimelineSettings s = long_gap();
  const TimedLine& first = t.lines[0];
  const TimedLine& second = t.lines[1];
  ASSERT_NEAR(second.start - first.end, 3.0, 1e-9);
  // The silence runs from the line's last spoken phoneme (espeak ends a line with a pause) to
  // the next line's first.
  const std::vector<Silence> silences = long_silences(t.audio.phonemes, s);
  ASSERT_EQ(silences.size(), 1u);
  const double from = silences[0].start;
  EXPECT_LE(from, first.end);
  EXPECT_GT(silences[0].end, second.start - 0.1);
  // The face holds the line's anger into the pause, then lets go.
  EXPECT_NEAR(at(t, from + 0.2).intensity, 1.0, 1e-9);
  EXPECT_LT(at(t, from + s.rest_hold + s.rest_ease + 0.05).intensity, 0.01);
  EXPECT_GT(at(t, from + s.rest_hold + s.rest_ease / 2).intensity, 0.2);  // easing, not a cut
  EXPECT_LT(at(t, from + s.rest_hold + s.rest_ease / 2).intensity, 0.8);
  // The mix is kept while it fades (the face goes to neutral, not to another emotion).
  EXPECT_NEAR(at(t, from + s.rest_hold + s.rest_ease / 2).emotion[static_cast<std::size_t>(Emotion::anger)], 1.0, 1e-9);
  // Easing only down until the next line's expression builds, then up to the second line's.
  for (double u = from; u + 1 / t.fps < silences[0].end - s.rest_return; u += 1 / t.fps)
    EXPECT_LE(at(t, u + 1 / t.fps).intensity, at(t, u).intensity + 1e-12) << u;
  EXPECT_NEAR(at(t, second.start + 0.05).intensity, 0.8, 1e-9);
  // Smooth: no simplified AU changes by more than 0.15 between frames (issue 7) while the face
  // rests and returns; the next line's own 0.35 s transition (from neutral to 0.8 happiness here,
  // as a first line's from the lead-in) is the timeline's, not the rest's.
  for (std::size_t f = 1; t.frames[f].t < second.start - s.emotion_transition; ++f) {
    const SimpleAU& a = t.frames[f - 1].simple_au;
    const SimpleAU& b = t.frames[f].simple_au;
    EXPECT_LE(std::max({std::abs(a.mouth_open - b.mouth_open), std::abs(a.mouth_curve - b.mouth_curve),
                        std::abs(a.eye_close - b.eye_close), std::abs(a.brow_raise - b.brow_raise),
                        std::abs(a.brow_close - b.brow_close)}),
              0.15)
        << f;
  }
}

TEST(Silence, AShortPauseKeepsTheEmotion) {
  // The default 0.45 s breath between lines and the punctuation pauses hold the expression.
  const Timeline t = plan_timeline(timeline_models(), parse_script(kScript, "pause.script"));
  const TimedLine& first = t.lines[0];
  EXPECT_TRUE(long_silences(t.audio.phonemes, {}).empty());
  // Through the gap the intensity only blends from the first line's 1 to the second's 0.8; a
  // rest would take it towards 0.
  for (double u = first.start; u < t.lines[1].start; u += 1 / t.fps)
    EXPECT_GE(at(t, u).intensity, 0.8 - 1e-9) << u;
  EXPECT_NEAR(at(t, (first.start + first.end) / 2).intensity, 1.0, 1e-9);
}

TEST(Silence, TheLipsRestClosedInALongPause) {
  const FaceAnimator animator(test::built_in(true), load_expression_rig(data_path("anim/expression/data/expression_rig.json")));
  const Timeline& t = paused();
  std::vector<double> gaps;
  for (const FrameState& f : t.frames) gaps.push_back(animator.lip_gap(animator.pose(f)));
  const double clip_max = *std::max_element(gaps.begin(), gaps.end());
  const double ramp = LipTrackSettings{}.close_ramp;
  int silent = 0;
  double largest = 0;
  for (std::size_t f = 0; f < t.frames.size(); ++f) {
    const double u = t.frames[f].t;
    if (u > t.lines[0].end + ramp && u < t.lines[1].start - ramp) {
      ++silent;
      largest = std::max(largest, gaps[f]);
      EXPECT_LE(gaps[f], 0.05 * clip_max) << u;
    }
  }
  EXPECT_GT(silent, 60);
  // The figures docs/BENCHMARKS.md records.
  const TimelineSettings s = long_gap();
  std::printf("3 s pause: %d frames, largest lip gap %.2f %% of the clip max; intensity %.0f ms in %.4f (line 1.0)\n", silent,
              100 * largest / clip_max, 1000 * (s.rest_hold + s.rest_ease),
              at(t, long_silences(t.audio.phonemes, s)[0].start + s.rest_hold + s.rest_ease).intensity);
}

// A closure takes back the expression's jaw drop with its lips (docs/timeline.md, "The pose"):
// surprise's open mouth (Table 1's mouth_open, AU27) held in the lead-in's silence would
// otherwise drop the chin under lips the hold has shut, stretching the lower face.
class ClosedLips : public ::testing::TestWithParam<bool> {};

TEST_P(ClosedLips, TakeBackTheExpressionsJawDrop) {
  const Character& character = test::built_in(GetParam());
  const FaceAnimator animator(character, load_expression_rig(data_path("anim/expression/data/expression_rig.json")));
  const Timeline t = plan_timeline(timeline_models(), parse_script("{surprise=1 intensity=1} 好\n", "surprise.script"));
  const FrameState surprised = at(t, t.lines[0].start - 0.12);  // the lead-in, the expression built
  ASSERT_NEAR(surprised.lip.hold, 1.0, 1e-9);
  ASSERT_GT(surprised.simple_au.mouth_open, 0.5);
  FrameState neutral = surprised;
  neutral.emotion = {};
  neutral.intensity = 0;
  neutral.simple_au = {};
  const std::vector<Imath::V3f>& neutral_mesh = character.positions;
  const Imath::V3f lower_lip = neutral_mesh[character.keypoint(Keypoint::lip_lower_bottom)];
  const Imath::V3f chin = neutral_mesh[character.keypoint(Keypoint::chin)];
  const NeutralMeasures measures = neutral_measures(keypoint_positions(character));
  // The skin between the lower lip and half an H below the chin, the mouth's width across.
  const auto largest_lower_face_motion = [&](const std::vector<Imath::V3f>& a, const std::vector<Imath::V3f>& b) {
    double largest = 0;
    for (std::size_t v = 0; v < neutral_mesh.size(); ++v) {
      const Imath::V3f& p = neutral_mesh[v];
      if (p.y < lower_lip.y && p.y > chin.y - 0.5 * measures.H && std::abs(p.x - chin.x) < measures.mouth_width / 2 &&
          p.z > chin.z - 0.5 * measures.H)
        largest = std::max(largest, static_cast<double>((a[v] - b[v]).length()));
    }
    return largest / measures.H;
  };
  const std::vector<Imath::V3f> shut = animator.pose(surprised);
  const std::vector<Imath::V3f> rest = animator.pose(neutral);
  // The lower face rests where the neutral face's does; the brows keep the surprise.
  EXPECT_LT(largest_lower_face_motion(shut, rest), 0.01);
  const int brow = character.keypoint(Keypoint::brow_l_mid);
  EXPECT_GT(shut[brow].y - rest[brow].y, 0.01 * measures.H);
  // With the lips free the expression's own drop shows.
  FrameState free = surprised;
  free.lip.hold = 0;
  EXPECT_GT(largest_lower_face_motion(animator.pose(free), rest), 0.1);
}

INSTANTIATE_TEST_SUITE_P(BuiltIn, ClosedLips, ::testing::Bool(), test::character_name);

}  // namespace
}  // namespace mien::anim
