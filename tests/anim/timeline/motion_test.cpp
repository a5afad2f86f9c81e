// Blinks, gaze and head motion (anim/timeline/motion.h, docs/timeline.md), on every built-in
// character where the pose is concerned.
#include "base/data_path.h"
#include "anim/emotion/simple_au.h"
#include "anim/timeline/motion.h"
#include "anim/timeline/timeline.h"

#include <gtest/gtest.h>

#include "tests/anim/timeline/line_of_sight.h"
#include "tests/anim/timeline/loaded_timeline_models.h"

#include <cmath>

#include "tests/anim/built_in_characters.h"

namespace mien::anim {
namespace {

using test::built_in;
constexpr double kDegree = M_PI / 180;

const Timeline& story(bool still = false) {
  // Six lines, about 20 s: long enough for a blink rate to mean something.
  const std::string text =
      "The north wind and the sun were arguing about which of them was the stronger.\n"
      "Just then a traveller came along the road, wrapped in a warm cloak.\n"
      "{sadness=1 intensity=1} They agreed that whoever first made him take off his cloak would win.\n"
      "{surprise=1 intensity=1} So the north wind blew as hard as he could!\n"
      "有一回，北风和太阳正在争论谁的本事大。\n"
      "这时候路上来了一个走路的人，身上穿着一件厚厚的大衣。\n";
  static const Timeline moving = plan_timeline(timeline_models(), parse_script("[shot story]\n" + text, "story.script"));
  static const Timeline kept = plan_timeline(timeline_models(), parse_script("[shot story]\n[still]\n" + text, "story.script"));
  return still ? kept : moving;
}

std::vector<double> speech_weights(const Timeline& t) {
  std::vector<double> w;
  for (const FrameState& f : t.frames) w.push_back(f.speech_weight);
  return w;
}

TEST(Blinks, AreSeededTenToTwentyAMinuteAndShapedFastCloseSlowOpen) {
  const Timeline& t = story();
  const PerformanceRig& rig = timeline_models().performance;
  const std::vector<Blink> blinks = plan_blinks(t, speech_weights(t), rig, timeline_models().lips, shot_seed(t.shot));
  const std::vector<Blink> again = plan_blinks(t, speech_weights(t), rig, timeline_models().lips, shot_seed(t.shot));
  ASSERT_EQ(blinks.size(), again.size());
  for (std::size_t i = 0; i < blinks.size(); ++i) EXPECT_EQ(blinks[i].start, again[i].start);
  const double per_minute = 60.0 * static_cast<double>(blinks.size()) / t.duration;
  EXPECT_GE(per_minute, 10.0);
  EXPECT_LE(per_minute, 20.0);
  for (std::size_t i = 0; i < blinks.size(); ++i) {
    const Blink& b = blinks[i];
    EXPECT_GE(b.end - b.start, 0.1);
    EXPECT_LE(b.end - b.start, 0.4);
    EXPECT_LT(b.shut - b.start, b.end - b.open);  // closing is faster than opening
    EXPECT_EQ(blink_closure(b, (b.shut + b.open) / 2), 1.0);
    if (i) EXPECT_GE(b.start, blinks[i - 1].end);
  }
  // Another shot name draws other blinks.
  const std::vector<Blink> other = plan_blinks(t, speech_weights(t), rig, timeline_models().lips, shot_seed("other"));
  EXPECT_TRUE(other.size() != blinks.size() || other.front().start != blinks.front().start);
}

TEST(Blinks, NeverShutInsideALoudVowel) {
  const Timeline& t = story();
  const PerformanceRig& rig = timeline_models().performance;
  const std::vector<double> w = speech_weights(t);
  for (const Blink& b : plan_blinks(t, w, rig, timeline_models().lips, shot_seed(t.shot)))
    for (const PhonemeTiming& p : t.audio.phonemes) {
      if (is_pause_symbol(p.symbol) || !(b.shut > p.start && b.shut < p.end)) continue;
      const std::string& group = timeline_models().lips.lookup(p.language, p.symbol).group.name;
      if (group != "vowel" && group != "rounded") continue;
      for (double s = p.start; s <= p.end; s += 1 / t.fps)
        EXPECT_LE(w[static_cast<std::size_t>(std::round(s * t.fps))], rig.blink_stress_envelope) << p.symbol << " " << b.shut;
    }
}

TEST(Gaze, FixatesTheCameraWithSmallSaccadesAndLooksAwayInEveryPauseBetweenLines) {
  const Timeline& t = story();
  const PerformanceRig& rig = timeline_models().performance;
  double during_speech = 0;
  std::vector<double> between(t.lines.size() - 1, 0.0);
  for (const FrameState& f : t.frames) {
    // The line of sight: the eyes' turn in the head carried by the head's, which they counter (motion.h).
    const GazeDirection sight = test::sight(f);
    const double off = std::hypot(sight.yaw, sight.pitch);
    bool speaking = false;
    for (const TimedLine& l : t.lines) speaking = speaking || (f.t > l.start + 0.2 && f.t < l.end);
    if (speaking) during_speech = std::max(during_speech, off);
    for (std::size_t i = 0; i + 1 < t.lines.size(); ++i)
      if (f.t > t.lines[i].end + 0.1 && f.t < t.lines[i + 1].start - 0.05) between[i] = std::max(between[i], off);
  }
  EXPECT_GT(during_speech, 0.2 * kDegree);  // saccades happen
  EXPECT_LE(during_speech, rig.gaze_saccade_max_degrees * kDegree * 1.0001);
  for (std::size_t i = 0; i < between.size(); ++i) EXPECT_GT(between[i], 0.9 * rig.gaze_away_degrees * kDegree) << i;
}

TEST(Head, FollowsTheEmotionAndKeepsStillWhenTheScriptSaysSo) {
  const auto mean_pitch = [](const Timeline& t, const TimedLine& l) {
    double sum = 0;
    int n = 0;
    for (const FrameState& f : t.frames)
      if (f.t > l.start + 0.5 && f.t < l.end) sum += f.head_pitch, ++n;
    return sum / n;
  };
  const Timeline& t = story();
  EXPECT_LT(mean_pitch(t, t.lines[2]), -3 * kDegree);  // sadness lowers the head
  EXPECT_GT(mean_pitch(t, t.lines[3]), 1.5 * kDegree);  // surprise lifts it
  double moved = 0;
  for (const FrameState& f : t.frames) moved = std::max({moved, std::abs(f.head_yaw), std::abs(f.head_roll)});
  EXPECT_GT(moved, 0.1 * kDegree);
  for (const FrameState& f : story(true).frames) {
    ASSERT_EQ(f.head_pitch, 0.0);
    ASSERT_EQ(f.head_yaw, 0.0);
    ASSERT_EQ(f.head_roll, 0.0);
  }
  EXPECT_TRUE(parse_script("[still]\nhello\n", "s.script").still);
  EXPECT_FALSE(parse_script("hello\n", "s.script").still);
}

class MotionPose : public testing::TestWithParam<bool> {
 protected:
  const Character& c() const { return built_in(GetParam()); }
  const FaceAnimator& animator() const {
    static const ExpressionRig rig = load_expression_rig(data_path("anim/expression/data/expression_rig.json"));
    static const FaceAnimator ict(built_in(true), rig), mask(built_in(false), rig);
    return GetParam() ? ict : mask;
  }
  static FrameState rest() {
    FrameState f{};
    f.emotion[0] = 1.0;
    f.simple_au = timeline_models().emotion.simple_au(f.emotion, 0.0);
    f.lip = {0.0, 0.3, 1.0};
    return f;
  }
};
INSTANTIATE_TEST_SUITE_P(BuiltIn, MotionPose, testing::Bool(), test::character_name);

TEST_P(MotionPose, ABlinkShutsTheLidsAtAnyPitch) {
  // Looking 15 degrees down or up the shut lids still meet: the upper lid then follows the pitch as
  // the lower does (Eyes::follow_pitch); they move together with it where the eyes turn.
  const float follow_rest = [&] {
    FrameState f = rest();
    f.blink = 1.0;
    return animator().pose(f)[c().keypoint("eyelid_lower_l")].y;
  }();
  for (const double pitch : {-15.0, 0.0, 15.0}) {
    FrameState f = rest();
    f.blink = 1.0;
    f.gaze_pitch = pitch * kDegree;
    // The keypoints as DFFD shuts them: on the ICT head the lids' seal then turns the upper lid to
    // the lower lid's margin as the camera sees it (tests/anim/timeline/blink_lids_test.cpp).
    std::vector<Imath::V3f> p = animator().pose(f);
    for (const auto& [v, offset] : animator().lid_seal_offsets(f)) p[v] -= offset;
    for (const char* side : {"l", "r"}) {
      const int upper = c().keypoint(std::string("eyelid_upper_") + side), lower = c().keypoint(std::string("eyelid_lower_") + side);
      const float neutral = c().positions[upper].y - c().positions[lower].y;
      EXPECT_LT(std::abs(p[upper].y - p[lower].y), 0.05f * neutral) << side << " pitch " << pitch;
    }
    if (pitch != 0 && c().pivots.contains("eye_l"))  // the shut lids follow the eye
      EXPECT_GT((p[c().keypoint("eyelid_lower_l")].y - follow_rest) * pitch, 0.0f) << pitch;
  }
}

TEST_P(MotionPose, TheEyeballsTurnAboutTheirPivotsAndTheUpperLidFollowsThePitch) {
  FrameState f = rest();
  f.gaze_yaw = 10 * kDegree;
  f.gaze_pitch = -10 * kDegree;
  const std::vector<Imath::V3f> p = animator().pose(f);
  const std::vector<Imath::V3f> still = animator().pose(rest());
  if (!c().pivots.contains("eye_l")) {  // no eye pivots: the eyes and lids stay
    EXPECT_EQ(p, still);
    return;
  }
  for (const char* side : {"l", "r"}) {
    const Imath::V3f pivot = c().pivots.at(std::string("eye_") + side);
    const std::vector<int>& ball = c().vertex_sets.at(std::string("eyeball_") + side);
    int front = ball.front();
    for (int v : ball) {
      EXPECT_NEAR((p[v] - pivot).length(), (c().positions[v] - pivot).length(), 1e-6);
      if (c().positions[v].z > c().positions[front].z) front = v;
    }
    EXPECT_GT(p[front].x, c().positions[front].x + 0.001f) << side;  // looks towards +x
    EXPECT_LT(p[front].y, c().positions[front].y - 0.001f) << side;  // and down
    const int lid = c().keypoint(std::string("eyelid_upper_") + side);
    EXPECT_LT(p[lid].y, still[lid].y - 0.0005f) << side;  // the upper lid follows it down
  }
}

TEST_P(MotionPose, TheHeadTurnsRigidlyAboveTheNeck) {
  FrameState f = rest();
  f.head_pitch = -6 * kDegree;
  f.head_yaw = 4 * kDegree;
  const std::vector<Imath::V3f> p = animator().pose(f);
  const std::vector<Imath::V3f> still = animator().pose(rest());
  const int brow = c().keypoint("brow_l_mid"), chin = c().keypoint("chin"), eye = c().keypoint("eye_corner_r_out");
  EXPECT_NEAR((p[brow] - p[chin]).length(), (still[brow] - still[chin]).length(), 1e-5);
  EXPECT_NEAR((p[eye] - p[chin]).length(), (still[eye] - still[chin]).length(), 1e-5);
  EXPECT_LT(p[brow].y, still[brow].y - 0.001f);  // nodding down: the brow drops
  EXPECT_GT(p[brow].x, still[brow].x + 0.0005f); // turning towards +x
  // Far down the neck nothing moves.
  const float neck = c().positions[chin].y - static_cast<float>(timeline_models().performance.neck_blend_bottom_m);
  for (std::size_t v = 0; v < p.size(); ++v)
    if (c().positions[v].y < neck) ASSERT_EQ(p[v], still[v]) << v;
}

}  // namespace
}  // namespace mien::anim
