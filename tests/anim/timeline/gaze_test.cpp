// Gaze targets named in the script (issue 7): the eyes fixate the target from where its tag
// stands, with the small saccades around it, and the posed eyeballs point at it.
#include "base/data_path.h"
#include "anim/timeline/motion.h"
#include "anim/timeline/timeline.h"

#include <gtest/gtest.h>

#include "tests/anim/built_in_characters.h"
#include "tests/anim/timeline/loaded_timeline_models.h"

#include <algorithm>
#include <cmath>

namespace mien::anim {
namespace {

constexpr double kDegree = M_PI / 180;

// The largest angle between each frame's gaze and `direction` over frames in [from, to).
double largest_off(const Timeline& t, double from, double to, GazeDirection direction) {
  double off = 0;
  for (const FrameState& f : t.frames)
    if (f.t >= from && f.t < to) off = std::max(off, std::hypot(f.gaze_yaw - direction.yaw, f.gaze_pitch - direction.pitch));
  return off;
}

// A saccade to a target 30 degrees away takes 21 + 2.2 * 30 ms (the main sequence, performance.json).
constexpr double kSettle = 0.1;

TEST(ScriptGaze, AGazeLineBeforeTheFirstHoldsFromTheShotsStart) {
  const Timeline t = plan_timeline(timeline_models(),
                                   parse_script("[shot g]\n[gaze left]\nThe north wind and the sun were arguing about "
                                                "which of them was the stronger.\n",
                                                "g.script"));
  const PerformanceRig& rig = timeline_models().performance;
  const GazeDirection left{rig.gaze_named_degrees * kDegree, 0.0};
  EXPECT_NEAR(t.frames.front().gaze_yaw, left.yaw, 1e-12);
  // Fixations around the target: saccades happen, within their limit of it.
  const double off = largest_off(t, 0.0, t.duration, left);
  EXPECT_LE(off, rig.gaze_saccade_max_degrees * kDegree * 1.0001);
  EXPECT_GT(off, 0.2 * kDegree);
}

TEST(ScriptGaze, AMidLineTagTurnsTheEyesAsItsWordIsSaid) {
  const Timeline t = plan_timeline(
      timeline_models(), parse_script("[shot m]\nI look at you [gaze 0.5 -0.1 1] and then over there at the lamp\n", "m.script"));
  ASSERT_EQ(t.lines[0].gazes.size(), 1u);
  const TimedGaze& g = t.lines[0].gazes[0];
  EXPECT_EQ(g.position, 14u);
  EXPECT_EQ(g.target.kind, GazeTarget::Kind::point);
  // Timed from the speech: where espeak's rendition of the words before it ends.
  const Utterance before = Speaker::shared().speak({{SpeechSegment::Language::english, "I look at you", 0.0}});
  EXPECT_NEAR(g.start - t.lines[0].start, before.segment_ends[0], 0.03);
  const GazeDirection point = gaze_direction(g.target, timeline_models().performance);
  EXPECT_NEAR(point.yaw, std::atan2(0.5, 1.0), 1e-12);
  EXPECT_NEAR(point.pitch, std::atan2(-0.1, std::hypot(0.5, 1.0)), 1e-12);
  const double saccade = timeline_models().performance.gaze_saccade_max_degrees * kDegree * 1.0001;
  EXPECT_LE(largest_off(t, 0.0, g.start, {}), saccade);  // the camera before it
  EXPECT_LE(largest_off(t, g.start + kSettle, t.duration, point), saccade);
  EXPECT_GT(std::hypot(point.yaw, point.pitch), 25 * kDegree);  // a real change
}

TEST(ScriptGaze, ANamedTargetBetweenLinesReplacesTheLookAway) {
  const Timeline t = plan_timeline(timeline_models(),
                                   parse_script("[shot n]\n[target lamp -0.4 0.3 1.2]\nHello there, how are you?\n"
                                                "[pause 0.5s]\n[gaze lamp]\nI am fine, thank you very much.\n[gaze camera]\n",
                                                "n.script"));
  ASSERT_EQ(t.lines.size(), 2u);
  ASSERT_EQ(t.lines[0].gazes.size(), 1u);
  const TimedGaze& lamp = t.lines[0].gazes[0];
  EXPECT_NEAR(lamp.start, t.lines[0].end + 0.5, 1e-9);  // after the [pause] line before it
  const GazeDirection to_lamp = gaze_direction(lamp.target, timeline_models().performance);
  const double saccade = timeline_models().performance.gaze_saccade_max_degrees * kDegree * 1.0001;
  EXPECT_LE(largest_off(t, 0.0, t.lines[0].end, {}), saccade);
  // From the lamp's time through the second line: at the lamp, no look away in between.
  EXPECT_LE(largest_off(t, lamp.start + kSettle, t.lines[1].end, to_lamp), saccade);
  // The [gaze camera] line after the last brings them back as it ends.
  ASSERT_EQ(t.lines[1].gazes.size(), 1u);
  EXPECT_NEAR(t.lines[1].gazes[0].start, t.lines[1].end, 1e-9);
  EXPECT_LE(largest_off(t, t.lines[1].end + kSettle, t.duration, {}), saccade);
}

TEST(ScriptGaze, DirectionsAreWithinTheEyesRange) {
  const PerformanceRig& rig = timeline_models().performance;
  const GazeDirection far = gaze_direction({GazeTarget::Kind::point, {5.0, -5.0, 0.1}}, rig);
  EXPECT_NEAR(far.yaw, rig.gaze_target_max_degrees * kDegree, 1e-12);
  EXPECT_NEAR(far.pitch, -rig.gaze_target_max_degrees * kDegree, 1e-12);
  EXPECT_NEAR(gaze_direction({GazeTarget::Kind::up, {}}, rig).pitch, rig.gaze_named_degrees * kDegree, 1e-12);
  EXPECT_NEAR(gaze_direction({GazeTarget::Kind::right, {}}, rig).yaw, -rig.gaze_named_degrees * kDegree, 1e-12);
}

// On the ICT head: each posed eye (its axis from the pivot through the iris's centre) turns
// from its rest as the target's direction turns from straight ahead, within the saccades
// around it. (The scan's iris axes diverge about 7 degrees at rest, near the 5 degrees by which
// the pupil's axis lies outside the line of sight, angle kappa: at rest the eyes look ahead.)
TEST(ScriptGaze, ThePosedEyesTurnTowardsTheTarget) {
  const Character& head = test::built_in(true);
  const Timeline t = plan_timeline(timeline_models(), parse_script("[shot e]\n[gaze 0.3 0.15 0.8]\nHello there.\n", "e.script"));
  const GazeDirection target = gaze_direction(t.lines[0].gazes.at(0).target, timeline_models().performance);
  static const ExpressionRig rig = load_expression_rig(data_path("anim/expression/data/expression_rig.json"));
  const FaceAnimator animator(head, rig);
  FrameState frame = t.frames.at(t.frames.size() / 2);
  frame.head_pitch = frame.head_yaw = frame.head_roll = 0;  // the target is in the head's frame
  const std::vector<Imath::V3f> posed = animator.pose(frame);
  const int iris = static_cast<int>(std::find(head.materials.begin(), head.materials.end(), "iris") - head.materials.begin());
  // The target's turn applied to a direction: pitch about x (up), then yaw about y (+x).
  const auto turned = [&](const Imath::V3f& r) {
    const double cp = std::cos(target.pitch), sp = std::sin(target.pitch), cy = std::cos(target.yaw), sy = std::sin(target.yaw);
    const double y1 = cp * r.y + sp * r.z, z1 = -sp * r.y + cp * r.z;
    return Imath::V3f(static_cast<float>(cy * r.x + sy * z1), static_cast<float>(y1), static_cast<float>(-sy * r.x + cy * z1));
  };
  const auto angle = [](const Imath::V3f& a, const Imath::V3f& b) { return std::acos(std::clamp(static_cast<double>(a.dot(b)), -1.0, 1.0)); };
  for (const char* side : {"l", "r"}) {
    const Imath::V3f pivot = head.pivots.at(std::string("eye_") + side);
    const std::vector<int>& ball = head.vertex_sets.at(std::string("eyeball_") + side);
    Imath::V3f rest_centre(0.0f), posed_centre(0.0f);
    int n = 0;
    for (std::size_t k = 0; k < head.triangles.size(); ++k)
      if (head.triangle_material[k] == iris)
        for (int v : head.triangles[k])
          if (std::find(ball.begin(), ball.end(), v) != ball.end()) rest_centre += head.positions[v], posed_centre += posed[v], ++n;
    ASSERT_GT(n, 0) << side;
    const Imath::V3f rest = (rest_centre / static_cast<float>(n) - pivot).normalized();
    const Imath::V3f axis = (posed_centre / static_cast<float>(n) - pivot).normalized();
    EXPECT_LT(angle(axis, turned(rest)), timeline_models().performance.gaze_saccade_max_degrees * kDegree * 1.01) << side;
    EXPECT_GT(angle(axis, rest), 15 * kDegree) << side;  // a real turn: the target is 22 degrees off ahead
  }
}

}  // namespace
}  // namespace mien::anim
