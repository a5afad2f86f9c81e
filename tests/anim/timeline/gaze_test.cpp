// Gaze targets named in the script (issue 7): the eyes fixate the target from where its tag
// stands, with the small saccades around it, and the posed eyeballs point at it.
#include "base/data_path.h"
#include "anim/timeline/motion.h"
#include "anim/timeline/timeline.h"

#include <gtest/gtest.h>

#include "tests/anim/built_in_characters.h"
#include "tests/anim/timeline/line_of_sight.h"
#include "tests/anim/timeline/loaded_timeline_models.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace mien::anim {
namespace {

constexpr double kDegree = M_PI / 180;

using test::sight;

// The largest angle between each frame's line of sight and `direction` over frames in [from, to).
// The eyes stand `eyes_from_pivot` from the head's pivot (test::sight).
double largest_off(const Timeline& t, double from, double to, GazeDirection direction,
                   const Imath::V3d& eyes_from_pivot = Imath::V3d(0.0)) {
  double off = 0;
  for (const FrameState& f : t.frames) {
    const GazeDirection s = sight(f, eyes_from_pivot);
    if (f.t >= from && f.t < to) off = std::max(off, std::hypot(s.yaw - direction.yaw, s.pitch - direction.pitch));
  }
  return off;
}

const ExpressionRig& expression_rig() {
  static const ExpressionRig rig = load_expression_rig(data_path("anim/expression/data/expression_rig.json"));
  return rig;
}

// A turn applied to a direction as the eyes' rotation is documented: pitch about x (up), then yaw
// about y (+x).
Imath::V3f turn(const GazeDirection& d, const Imath::V3f& r) {
  const double cp = std::cos(d.pitch), sp = std::sin(d.pitch), cy = std::cos(d.yaw), sy = std::sin(d.yaw);
  const double y1 = cp * r.y + sp * r.z, z1 = -sp * r.y + cp * r.z;
  return Imath::V3f(static_cast<float>(cy * r.x + sy * z1), static_cast<float>(y1), static_cast<float>(-sy * r.x + cy * z1));
}

// A saccade to a target 30 degrees away takes 21 + 2.2 * 30 ms (the main sequence, performance.json).
constexpr double kSettle = 0.1;

// A camera 30 degrees to the character's left and 15 above, 0.33 m from between the eye pivots
// (about the portrait scene's 0.326 m for the ICT head): a 3/4 high-angle shot.
const Imath::V3d kOffAxisCamera = 0.33 * Imath::V3d(std::sin(30 * kDegree) * std::cos(15 * kDegree), std::sin(15 * kDegree),
                                                    std::cos(30 * kDegree) * std::cos(15 * kDegree));
// How near each posed eye's line of sight passes the camera at a fixation with the head turned
// towards it (degrees; CameraGaze below): the posed vertices' float rounding. Adding the eyes' and
// the head's angles, as the reflex did before, missed it by 3.1 degrees there.
constexpr double kOffAxisTolerance = 0.01;
// The camera where a shot gives none (mien animate): straight ahead.
Imath::V3d ahead_camera() { return {0.0, 0.0, timeline_models().performance.gaze_camera_distance_m}; }

TEST(ScriptGaze, AGazeLineBeforeTheFirstHoldsFromTheShotsStart) {
  const Timeline t = plan_timeline(timeline_models(),
                                   parse_script("[shot g]\n[gaze left]\nThe north wind and the sun were arguing about "
                                                "which of them was the stronger.\n",
                                                "g.script"));
  const PerformanceRig& rig = timeline_models().performance;
  const GazeDirection left{rig.gaze_named_degrees * kDegree, 0.0};
  EXPECT_NEAR(sight(t.frames.front()).yaw, left.yaw, 1e-12);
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
  const GazeDirection point = gaze_direction(g.target, timeline_models().performance, ahead_camera());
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
  const GazeDirection to_lamp = gaze_direction(lamp.target, timeline_models().performance, ahead_camera());
  const double saccade = timeline_models().performance.gaze_saccade_max_degrees * kDegree * 1.0001;
  EXPECT_LE(largest_off(t, 0.0, t.lines[0].end, {}), saccade);
  // From the lamp's time through the second line: at the lamp, no look away in between.
  EXPECT_LE(largest_off(t, lamp.start + kSettle, t.lines[1].end, to_lamp), saccade);
  // The [gaze camera] line after the last brings them back as it ends.
  ASSERT_EQ(t.lines[1].gazes.size(), 1u);
  EXPECT_NEAR(t.lines[1].gazes[0].start, t.lines[1].end, 1e-9);
  EXPECT_LE(largest_off(t, t.lines[1].end + kSettle, t.duration, {}), saccade);
}

TEST(ScriptGaze, DirectionsAreThePointsOwn) {
  // Points and named directions are the head's, wherever the camera stands; the camera's is its own.
  const PerformanceRig& rig = timeline_models().performance;
  const GazeDirection far = gaze_direction({GazeTarget::Kind::point, {5.0, -5.0, 0.1}}, rig, kOffAxisCamera);
  EXPECT_NEAR(far.yaw, std::atan2(5.0, 0.1), 1e-12);  // beyond the eyes' range: the head turns too
  EXPECT_NEAR(far.pitch, std::atan2(-5.0, std::hypot(5.0, 0.1)), 1e-12);
  EXPECT_NEAR(gaze_direction({GazeTarget::Kind::up, {}}, rig, kOffAxisCamera).pitch, rig.gaze_named_degrees * kDegree, 1e-12);
  EXPECT_EQ(gaze_direction({GazeTarget::Kind::up, {}}, rig, kOffAxisCamera).yaw, 0.0);
  EXPECT_NEAR(gaze_direction({GazeTarget::Kind::right, {}}, rig, kOffAxisCamera).yaw, -rig.gaze_named_degrees * kDegree, 1e-12);
  const GazeDirection camera = gaze_direction({GazeTarget::Kind::camera, {}}, rig, kOffAxisCamera);
  EXPECT_NEAR(camera.yaw, 30 * kDegree, 1e-12);
  EXPECT_NEAR(camera.pitch, 15 * kDegree, 1e-12);
  EXPECT_NEAR(gaze_distance({GazeTarget::Kind::camera, {}}, rig, kOffAxisCamera), 0.33, 1e-12);
  EXPECT_NEAR(gaze_distance({GazeTarget::Kind::left, {}}, rig, kOffAxisCamera), rig.gaze_named_distance_m, 1e-12);
  const GazeDirection ahead = gaze_direction({GazeTarget::Kind::camera, {}}, rig, ahead_camera());
  EXPECT_EQ(ahead.yaw, 0.0);
  EXPECT_EQ(ahead.pitch, 0.0);
}

// On the ICT head: each posed eye (its axis from the pivot through the iris's centre) turns
// from its rest as the target's direction turns from straight ahead, within the saccades
// around it. (The scan's iris axes diverge about 7 degrees at rest, near the 5 degrees by which
// the pupil's axis lies outside the line of sight, angle kappa: at rest the eyes look ahead.)
TEST(ScriptGaze, ThePosedEyesTurnTowardsTheTarget) {
  const Character& head = test::built_in(true);
  const Timeline t = plan_timeline(timeline_models(), parse_script("[shot e]\n[gaze 0.3 0.15 0.8]\nHello there.\n", "e.script"));
  const GazeTarget& point = t.lines[0].gazes.at(0).target;
  const FaceAnimator animator(head, expression_rig());
  // Each eye's turn towards the point (they converge on it, 0.87 m away).
  const EyeTurns targets = animator.eyes()->turns(gaze_direction(point, timeline_models().performance, ahead_camera()),
                                                  gaze_distance(point, timeline_models().performance, ahead_camera()));
  const FrameState& frame = t.frames.at(t.frames.size() / 2);
  const std::vector<Imath::V3f> posed = animator.pose(frame);  // the eyes and the head turned
  const int iris = static_cast<int>(std::find(head.materials.begin(), head.materials.end(), "iris") - head.materials.begin());
  const auto angle = [](const Imath::V3f& a, const Imath::V3f& b) { return std::acos(std::clamp(static_cast<double>(a.dot(b)), -1.0, 1.0)); };
  for (const char* side : {"l", "r"}) {
    const auto turned = [&](const Imath::V3f& r) { return turn(targets[side[0] == 'l' ? 0 : 1], r); };
    // The axis from the eyeball's centroid through the iris's: both on the rigid eyeball, so the
    // head's turn and the eye's turn it alike.
    const std::vector<int>& ball = head.vertex_sets.at(std::string("eyeball_") + side);
    Imath::V3f rest_ball(0.0f), posed_ball(0.0f);
    for (int v : ball) rest_ball += head.positions[v], posed_ball += posed[v];
    rest_ball /= static_cast<float>(ball.size());
    posed_ball /= static_cast<float>(ball.size());
    Imath::V3f rest_centre(0.0f), posed_centre(0.0f);
    int n = 0;
    for (std::size_t k = 0; k < head.triangles.size(); ++k)
      if (head.triangle_material[k] == iris)
        for (int v : head.triangles[k])
          if (std::find(ball.begin(), ball.end(), v) != ball.end()) rest_centre += head.positions[v], posed_centre += posed[v], ++n;
    ASSERT_GT(n, 0) << side;
    const Imath::V3f rest = (rest_centre / static_cast<float>(n) - rest_ball).normalized();
    const Imath::V3f axis = (posed_centre / static_cast<float>(n) - posed_ball).normalized();
    // Within the saccades around the target, and half a degree for the head's roll, which turns
    // the eyeball about its line of sight (no ocular torsion) and so the iris axis, 3.5 degrees off it.
    EXPECT_LT(angle(axis, turned(rest)), (timeline_models().performance.gaze_saccade_max_degrees * 1.01 + 0.5) * kDegree) << side;
    EXPECT_GT(angle(axis, rest), 15 * kDegree) << side;  // a real turn: the target is 22 degrees off ahead
  }
}

// A large gaze shift (issue 7; docs/timeline.md, "Blinks, gaze and head"): the head takes part,
// after the eyes and more slowly, the eyes counter-rotating to keep the target.
const char* const kFarScript = "[shot h]\nI look at you [gaze 0.8391 0 1] and then over there at the door.\n";  // 40 degrees left

// Where a frame looks: the front (+z) turned by the eyes (pitch, then yaw) and then the head.
Imath::V3d line_of_sight(const FrameState& f) { return test::head_turned(front_of({f.gaze_yaw, f.gaze_pitch}), f); }

TEST(GazeHead, TheHeadsShareFollowsFreedmanAndSparks) {
  const PerformanceRig& rig = timeline_models().performance;
  // Within 20 degrees the eyes alone; at 40 the eyes' part between 20 and their 35-degree
  // saturation, so the head's between 5 and 20 degrees; at 90 the eyes near 35.
  EXPECT_EQ(head_share({15 * kDegree, 5 * kDegree}, rig).yaw, 0.0);
  const double at40 = head_share({40 * kDegree, 0.0}, rig).yaw / kDegree;
  EXPECT_GE(at40, 5.0);
  EXPECT_LE(at40, 20.0);
  EXPECT_NEAR(90 - head_share({90 * kDegree, 0.0}, rig).yaw / kDegree, 35.0, 1.0);
  const GazeDirection oblique = head_share({30 * kDegree, 30 * kDegree}, rig);
  EXPECT_NEAR(oblique.yaw, oblique.pitch, 1e-12);  // along the shift's direction
}

TEST(GazeHead, AFortyDegreeTargetTurnsTheHeadAfterTheEyesAndTheyReachItTogether) {
  const Timeline t = plan_timeline(timeline_models(), parse_script(kFarScript, "h.script"));
  const PerformanceRig& rig = timeline_models().performance;
  const TimedGaze& g = t.lines.at(0).gazes.at(0);
  const Imath::V3d target = Imath::V3d(0.8391, 0, 1).normalized();
  ASSERT_NEAR(gaze_direction(g.target, rig, ahead_camera()).yaw / kDegree, 40.0, 0.01);
  double first_eyes = -1, first_head = -1, largest_eyes = 0;
  for (const FrameState& f : t.frames) {
    if (f.t < g.start) continue;
    // Half of each part's own final turn (the head's 15.8 degrees, the eyes' 24.2).
    if (first_eyes < 0 && f.gaze_yaw > 12 * kDegree) first_eyes = f.t;
    if (first_head < 0 && f.head_yaw > 8 * kDegree) first_head = f.t;
    if (f.t < g.start + 0.3) largest_eyes = std::max(largest_eyes, f.gaze_yaw);
    // Settled (the head's 226 ms turn done, the first small saccade no sooner than 0.5 s on).
    if (f.t >= g.start + 0.3 && f.t < g.start + rig.gaze_fixation_min_s) {
      EXPECT_GE(f.head_yaw / kDegree, 5.0) << f.t;
      EXPECT_LE(f.head_yaw / kDegree, 20.0) << f.t;
      const double off = std::acos(std::clamp(line_of_sight(f).normalized().dot(target), -1.0, 1.0)) / kDegree;
      EXPECT_LT(off, 3.0) << f.t;
      std::printf("t %.3f: head yaw %.2f, eyes yaw %.2f, off the target %.2f degrees\n", f.t, f.head_yaw / kDegree,
                  f.gaze_yaw / kDegree, off);
    }
  }
  ASSERT_GT(first_eyes, 0);
  ASSERT_GT(first_head, 0);
  EXPECT_LT(first_eyes, first_head);  // the eyes lead, the head follows slower
  // The eyes went further in the head than where they settle: they counter-rotate as the head comes.
  const FrameState& settled = t.frames.at(static_cast<std::size_t>(std::ceil((g.start + 0.35) * t.fps)));
  EXPECT_GT(largest_eyes, settled.gaze_yaw + 5 * kDegree);
  for (const FrameState& f : t.frames) EXPECT_LE(std::abs(f.gaze_yaw), rig.gaze_target_max_degrees * kDegree * (1 + 1e-12));
}

TEST(GazeHead, UnderStillTheEyesGoAsFarAsTheyCan) {
  const Timeline t = plan_timeline(timeline_models(), parse_script(std::string("[still]\n") + kFarScript, "h.script"));
  const TimedGaze& g = t.lines.at(0).gazes.at(0);
  const double range = timeline_models().performance.gaze_target_max_degrees * kDegree;
  for (const FrameState& f : t.frames) {
    EXPECT_EQ(f.head_yaw, 0.0);
    EXPECT_EQ(f.head_pitch, 0.0);
    EXPECT_LE(std::abs(f.gaze_yaw), range);
  }
  EXPECT_EQ(t.frames.at(static_cast<std::size_t>(std::ceil((g.start + 0.3) * t.fps))).gaze_yaw, range);
}

TEST(GazeHead, ASmallShiftMovesTheEyesOnlyAndPlansAreDeterministic) {
  // [gaze left] is 15 degrees: the head moves exactly as with no target at all.
  const Timeline left = plan_timeline(timeline_models(), parse_script("[shot s]\n[gaze left]\nHello there, how are you?\n", "s.script"));
  const Timeline ahead = plan_timeline(timeline_models(), parse_script("[shot s]\nHello there, how are you?\n", "s.script"));
  ASSERT_EQ(left.frames.size(), ahead.frames.size());
  for (std::size_t i = 0; i < left.frames.size(); ++i) {
    EXPECT_EQ(left.frames[i].head_yaw, ahead.frames[i].head_yaw) << i;
    EXPECT_EQ(left.frames[i].head_pitch, ahead.frames[i].head_pitch) << i;
  }
  const Timeline a = plan_timeline(timeline_models(), parse_script(kFarScript, "h.script"));
  const Timeline b = plan_timeline(timeline_models(), parse_script(kFarScript, "h.script"));
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].head_yaw, b.frames[i].head_yaw) << i;
    EXPECT_EQ(a.frames[i].gaze_yaw, b.frames[i].gaze_yaw) << i;
    EXPECT_EQ(a.frames[i].gaze_pitch, b.frames[i].gaze_pitch) << i;
  }
}

// Vergence (docs/timeline.md, "Blinks, gaze and head"): each eye turns from its own pivot towards
// the point the eyes fixate, so the lines of sight cross there rather than running parallel.
TEST(Vergence, EachPosedLineOfSightPassesThroughTheFixatedPoint) {
  const Character& head = test::built_in(true);
  const FaceAnimator animator(head, expression_rig());
  ASSERT_TRUE(animator.eyes());
  const Imath::V3d pivots[2] = {Imath::V3d(head.pivots.at("eye_l")), Imath::V3d(head.pivots.at("eye_r"))};
  const Imath::V3d between = 0.5 * (pivots[0] + pivots[1]);
  struct Case {
    double yaw, pitch, distance;
  };
  for (const Case& c : {Case{0, 0, 0.9}, Case{0, 0, 0.3}, Case{15, -5, 1.0}, Case{-25, 10, 0.5}, Case{3, 2, 6.0}}) {
    FrameState f{};
    f.gaze_yaw = c.yaw * kDegree;
    f.gaze_pitch = c.pitch * kDegree;
    f.gaze_distance = c.distance;
    const Imath::V3d front(std::sin(f.gaze_yaw) * std::cos(f.gaze_pitch), std::sin(f.gaze_pitch),
                           std::cos(f.gaze_yaw) * std::cos(f.gaze_pitch));
    const Imath::V3d fixated = between + c.distance * front;
    const EyeTurns eyes = animator.eye_turns(f);
    const std::vector<Imath::V3f> posed = animator.pose(f);
    for (std::size_t s = 0; s < 2; ++s) {
      // The line from the pivot along the turned front (+z at rest) misses the point by under 0.01 mm.
      const Imath::V3d sight(turn(eyes[s], Imath::V3f(0, 0, 1)));
      const double miss = ((fixated - pivots[s]) % sight).length() / sight.length();
      EXPECT_LT(miss, 1e-5) << c.yaw << " " << c.pitch << " " << c.distance << " eye " << s;
      // The pose turns that eye's eyeball by its own turn (and no other).
      const std::vector<int>& ball = head.vertex_sets.at(s == 0 ? "eyeball_l" : "eyeball_r");
      double worst = 0;
      for (int v : ball) {
        const Imath::V3f expected = Imath::V3f(pivots[s]) + turn(eyes[s], head.positions[v] - Imath::V3f(pivots[s]));
        worst = std::max(worst, static_cast<double>((posed[v] - expected).length()));
      }
      EXPECT_LT(worst, 1e-6) << "eye " << s;
    }
    // Converging: the left eye (+x) turns to -x of the common gaze, the right to +x.
    EXPECT_LT(eyes[0].yaw, f.gaze_yaw);
    EXPECT_GT(eyes[1].yaw, f.gaze_yaw);
  }
}

TEST(Vergence, TheAngleGrowsAsTheDistanceShrinksAndVanishesFarOff) {
  const Character& head = test::built_in(true);
  const FaceAnimator animator(head, expression_rig());
  const double ipd = (head.pivots.at("eye_l") - head.pivots.at("eye_r")).length();
  double before = 0;
  for (double distance : {8.0, 6.0, 2.0, 1.0, 0.9, 0.5, 0.3}) {
    FrameState f{};
    f.gaze_distance = distance;
    const EyeTurns eyes = animator.eye_turns(f);
    const double vergence = eyes[1].yaw - eyes[0].yaw;  // the angle between the lines of sight, straight ahead
    std::printf("vergence at %.1f m: %.3f degrees (each eye %.3f in), interpupillary %.1f mm\n", distance, vergence / kDegree,
                vergence / 2 / kDegree, ipd * 1e3);
    EXPECT_GT(vergence, before) << distance;
    // Symmetric about the midline for the rig's level pivots, each eye atan(IPD / 2 / D) in.
    EXPECT_NEAR(vergence, 2 * std::atan(ipd / 2 / distance), 0.02 * kDegree) << distance;
    before = vergence;
  }
  FrameState parallel{};  // no fixation distance: parallel lines of sight
  const EyeTurns eyes = animator.eye_turns(parallel);
  EXPECT_EQ(eyes[0].yaw, 0.0);
  EXPECT_EQ(eyes[1].yaw, 0.0);
}

TEST(Vergence, TheTimelineFixatesTheCameraTargetsAndLooksAwayFar) {
  const PerformanceRig& rig = timeline_models().performance;
  const Script script = parse_script("[shot v]\n[target lamp 0.2 0 0.6]\nHello there, how are you?\nI am fine, thank you.\n"
                                     "[gaze left]\nAnd you are here [gaze lamp] at last.\n", "v.script");
  TimelineSettings settings;
  settings.camera_from_eyes = Imath::V3f(0.0f, 0.0f, 0.8f);
  const Timeline t = plan_timeline(timeline_models(), script, settings);
  ASSERT_EQ(t.lines.size(), 3u);
  // The first line on the camera, at the shot's distance.
  for (const FrameState& f : t.frames)
    if (f.t < t.lines[0].end) EXPECT_NEAR(f.gaze_distance, 0.8, 1e-7) << f.t;
  // The pause after it is a look away, far off (after its saccade, before the return).
  const double gap_middle = 0.5 * (t.lines[0].end + t.lines[1].start);
  const FrameState& away = t.frames.at(static_cast<std::size_t>(std::round(gap_middle * t.fps)));
  EXPECT_NEAR(away.gaze_distance, rig.gaze_away_distance_m, 1e-9);
  // [gaze left] at the named distance, then the lamp at its own 0.63 m.
  std::vector<TimedGaze> gazes;
  for (const TimedLine& l : t.lines) gazes.insert(gazes.end(), l.gazes.begin(), l.gazes.end());
  ASSERT_EQ(gazes.size(), 2u);
  ASSERT_EQ(gazes[0].target.kind, GazeTarget::Kind::left);
  ASSERT_EQ(gazes[1].target.kind, GazeTarget::Kind::point);
  const auto settled = [&](const TimedGaze& g) { return t.frames.at(static_cast<std::size_t>(std::ceil((g.start + kSettle) * t.fps))); };
  EXPECT_NEAR(settled(gazes[0]).gaze_distance, rig.gaze_named_distance_m, 1e-9);
  // The [gaze left] line right after the second line replaces that pause's look away.
  for (const FrameState& f : t.frames)
    if (f.t >= gazes[0].start && f.t < gazes[1].start) EXPECT_NE(f.gaze_distance, rig.gaze_away_distance_m) << f.t;
  EXPECT_NEAR(settled(gazes[1]).gaze_distance, std::hypot(0.2, 0.6), 1e-9);
  // Without a camera distance: performance.json's default. Deterministic either way.
  const Timeline plain = plan_timeline(timeline_models(), script);
  EXPECT_NEAR(plain.frames.front().gaze_distance, rig.gaze_camera_distance_m, 1e-12);
  const Timeline again = plan_timeline(timeline_models(), script, settings);
  ASSERT_EQ(again.frames.size(), t.frames.size());
  for (std::size_t i = 0; i < t.frames.size(); ++i) EXPECT_EQ(again.frames[i].gaze_distance, t.frames[i].gaze_distance) << i;
}

// The camera the eyes fixate stands where the shot's scene puts it (docs/timeline.md, "Blinks,
// gaze and head"): off the head's axis, the fixations centre on its direction, the head turns
// part way towards it, and each posed eye looks at it.
const char* const kCameraScript = "[shot c]\nHello there, how are you?\nI am fine, thank you very much.\n";

// Where a rigid part of the pose carries `x` (a rest point, or with `direction` a rest direction):
// written in the rest frame of three of the part's vertices, read back in their posed frame.
Imath::V3d carried(const std::vector<Imath::V3f>& rest, const std::vector<Imath::V3f>& posed, const std::vector<int>& part,
                   const Imath::V3d& x, bool direction) {
  Imath::V3d rest_centre(0.0), posed_centre(0.0);
  for (int v : part) rest_centre += Imath::V3d(rest[v]), posed_centre += Imath::V3d(posed[v]);
  rest_centre /= static_cast<double>(part.size());
  posed_centre /= static_cast<double>(part.size());
  // Two offsets from the centre far apart, and their cross product: a basis of the part's frame.
  const auto offset = [&](int v, bool is_posed) { return Imath::V3d(is_posed ? posed[v] : rest[v]) - (is_posed ? posed_centre : rest_centre); };
  int a = part.front(), b = part.front();
  for (int v : part)
    if (offset(v, false).length() > offset(a, false).length()) a = v;
  for (int v : part)
    if ((offset(a, false) % offset(v, false)).length() > (offset(a, false) % offset(b, false)).length()) b = v;
  const Imath::V3d ra = offset(a, false), rb = offset(b, false), rn = ra % rb;
  const Imath::V3d pa = offset(a, true), pb = offset(b, true), pn = pa % pb;
  const Imath::V3d r = direction ? x : x - rest_centre;
  // r = alpha ra + beta rb + gamma rn (Cramer's rule, by triple products).
  const double volume = ra ^ (rb % rn);
  const double alpha = (r ^ (rb % rn)) / volume, beta = (ra ^ (r % rn)) / volume, gamma = (ra ^ (rb % r)) / volume;
  const Imath::V3d moved = alpha * pa + beta * pb + gamma * pn;
  return direction ? moved : posed_centre + moved;
}

TEST(CameraGaze, AnOffAxisCameraIsFixatedWithTheHeadTurnedPartWay) {
  const Character& head = test::built_in(true);
  const PerformanceRig& rig = timeline_models().performance;
  const FaceAnimator animator(head, expression_rig());
  const Imath::V3d between = 0.5 * (Imath::V3d(head.pivots.at("eye_l")) + Imath::V3d(head.pivots.at("eye_r")));
  const Imath::V3d camera = between + kOffAxisCamera;  // in the character's space, as mien/ passes it
  TimelineSettings settings;  // as mien/ passes them
  settings.camera_from_eyes = Imath::V3f(kOffAxisCamera);
  settings.eyes_from_head_pivot = Imath::V3f(between - Imath::V3d(animator.head().pivot()));
  const Imath::V3d camera_from_eyes(*settings.camera_from_eyes), eyes_from_pivot(*settings.eyes_from_head_pivot);
  const Timeline t = plan_timeline(timeline_models(), parse_script(kCameraScript, "c.script"), settings);
  const GazeDirection towards{30 * kDegree, 15 * kDegree};
  const GazeDirection head_part = head_share(towards, rig);
  ASSERT_GT(head_part.yaw, 5 * kDegree);  // 9.6 degrees of the 30 and 4.8 of the 15
  // The first fixation is the camera itself, held as the head sways and nods (the
  // vestibulo-ocular reflex) until the first small saccade, gaze_fixation_min_s on at the soonest.
  std::vector<std::size_t> fixating;
  for (std::size_t i = 0; t.frames[i].t < rig.gaze_fixation_min_s; ++i) fixating.push_back(i);
  double head_moved = 0;
  for (std::size_t i : fixating) {
    const FrameState& f = t.frames[i];
    EXPECT_LT((test::fixated_point(f, eyes_from_pivot) - camera_from_eyes).length(), 1e-9) << f.t;  // a nanometre
    head_moved = std::max(head_moved, std::hypot(std::hypot(f.head_yaw - t.frames[0].head_yaw, f.head_pitch - t.frames[0].head_pitch),
                                                 f.head_roll - t.frames[0].head_roll));
  }
  EXPECT_GT(head_moved, 0.05 * kDegree);  // the reflex had something to undo
  for (std::size_t i : {fixating.front(), fixating.back()}) {
    const FrameState& f = t.frames[i];
    const std::vector<Imath::V3f> posed = animator.pose(f, Imath::V3f(camera));
    for (std::size_t s = 0; s < 2; ++s) {
      const std::vector<int>& ball = head.vertex_sets.at(s == 0 ? "eyeball_l" : "eyeball_r");
      const Imath::V3d pivot = carried(head.positions, posed, ball, Imath::V3d(head.pivots.at(s == 0 ? "eye_l" : "eye_r")), false);
      const Imath::V3d front = carried(head.positions, posed, ball, Imath::V3d(0, 0, 1), true);  // the turned front
      const double off = std::acos(std::clamp(front.normalized() ^ (camera - pivot).normalized(), -1.0, 1.0)) / kDegree;
      std::printf("t %.3f, eye %zu: its line of sight passes %.5f degrees off the camera (head yaw %.2f, pitch %.2f, roll %.2f)\n",
                  f.t, s, off, f.head_yaw / kDegree, f.head_pitch / kDegree, f.head_roll / kDegree);
      EXPECT_LT(off, kOffAxisTolerance) << "eye " << s;
    }
  }
  // The head has turned part way: its share, give or take its sway; the eyes do the rest.
  const double sway = rig.head_drift_degrees * kDegree;
  for (const FrameState& f : t.frames) EXPECT_NEAR(f.head_yaw, head_part.yaw, sway) << f.t;
  // The small saccades centre on the camera during the lines, the look away between them too.
  const double saccade = rig.gaze_saccade_max_degrees * kDegree * 1.0001;
  EXPECT_LE(largest_off(t, 0.0, t.lines[0].end, towards, eyes_from_pivot), saccade);
  EXPECT_LE(largest_off(t, t.lines[1].start + kSettle, t.duration, towards, eyes_from_pivot), saccade);
  const double gap_middle = 0.5 * (t.lines[0].end + t.lines[1].start);
  const FrameState& away = t.frames.at(static_cast<std::size_t>(std::round(gap_middle * t.fps)));
  const GazeDirection away_sight = sight(away, eyes_from_pivot);
  const double away_off = std::hypot(away_sight.yaw - towards.yaw, away_sight.pitch - towards.pitch);
  EXPECT_NEAR(away_off, std::hypot(1.0, 0.5) * rig.gaze_away_degrees * kDegree, 1e-6);
}

TEST(CameraGaze, ACameraStraightAheadPlansAsNoCameraDoes) {
  // The camera a shot without a scene takes (mien animate) is straight ahead at
  // gaze_camera_distance_m: given explicitly, the plan is the same to the bit.
  TimelineSettings settings;
  settings.camera_from_eyes = Imath::V3f(ahead_camera());
  const Script script = parse_script(kCameraScript, "c.script");
  const Timeline given = plan_timeline(timeline_models(), script, settings);
  const Timeline plain = plan_timeline(timeline_models(), script);
  ASSERT_EQ(given.frames.size(), plain.frames.size());
  for (std::size_t i = 0; i < given.frames.size(); ++i) {
    const FrameState &a = given.frames[i], &b = plain.frames[i];
    EXPECT_EQ(a.gaze_yaw, b.gaze_yaw) << i;
    EXPECT_EQ(a.gaze_pitch, b.gaze_pitch) << i;
    EXPECT_EQ(a.gaze_distance, b.gaze_distance) << i;
    EXPECT_EQ(a.head_yaw, b.head_yaw) << i;
    EXPECT_EQ(a.head_pitch, b.head_pitch) << i;
  }
  // Straight ahead the head only sways: no share of a turn.
  for (const FrameState& f : plain.frames) EXPECT_LE(std::abs(f.head_yaw), timeline_models().performance.head_drift_degrees * kDegree);
}

}  // namespace
}  // namespace mien::anim
