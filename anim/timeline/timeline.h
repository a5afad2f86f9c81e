#pragma once
// The shot's timeline: every line spoken in turn, its emotion held from its start to the next
// line's, and per frame the emotion, the simplified AUs, the lip shape and the speech weight W
// of eq. 17. The face's poses follow from it (FaceAnimator); docs/timeline.md has the JSON.
#include "anim/base/emotion.h"
#include "anim/dffd/face_deformer.h"
#include "anim/expression/facs.h"
#include "anim/expression/keypoint_motion.h"
#include "anim/lips/lip_track.h"
#include "anim/script/script.h"
#include "anim/speech/speech.h"

#include <filesystem>
#include <string>
#include <vector>

namespace mien::anim {

struct TimelineSettings {
  double fps = 24.0;  // film rate
  double lead_in = 0.5;  // seconds of silence before the first line: room for the expression to build
  double line_gap = 0.45;  // seconds between lines: a breath
  double tail = 0.75;  // seconds after the last line: the expression settles before the cut
  double emotion_transition = 0.35;  // seconds an expression takes to change, ending as the line starts
};

struct TimedLine {
  std::string text;
  int line_number;
  std::string pinyin;  // numbered pinyin of the Hanzi runs, space separated; empty for none
  EmotionWeights emotion;
  double intensity;
  bool tagged;  // emotion from the script's tag rather than the analyser
  double start, end;  // seconds
};

struct FrameState {
  double t;  // seconds
  EmotionWeights emotion;
  double intensity;
  SimpleAU simple_au;
  LipShape lip;
  double speech_weight;  // W of eq. 17
};

struct Timeline {
  std::string shot;
  double fps;
  double duration;
  std::vector<TimedLine> lines;
  std::vector<FrameState> frames;  // frame n (1-based) is frames[n - 1], at t = (n - 1) / fps
  Utterance audio;  // the whole shot's sound; its phonemes are timed from the first frame
};

// Analyses, speaks and times the script. Throws InputError for text it cannot speak.
Timeline plan_timeline(const Script& script, const TimelineSettings& settings = {});

// Poses the character frame by frame: expression (eqs. 3-15), lips (Table 2, eq. 16) blended by
// eq. 17, spread by DFFD (eqs. 1-2).
class FaceAnimator {
 public:
  FaceAnimator(const Character& character, ExpressionRig rig,
               FacialActions actions = FacialActions::load_default());
  std::vector<Imath::V3f> pose(const FrameState& frame) const;
  // Distance between the upper- and lower-lip mid keypoints over the neutral lip-top-to-chin H.
  double lip_gap(const std::vector<Imath::V3f>& positions) const;

 private:
  const Character& character_;
  ExpressionRig rig_;
  NeutralFace neutral_;
  FacialActionRig actions_;
  FaceDeformer deformer_;
};

// Writes timeline.json (temporary name, then renamed); `lip_gaps` has one value per frame.
void write_timeline_json(const Timeline& timeline, const std::vector<double>& lip_gaps,
                         const std::filesystem::path& file);

}  // namespace mien::anim
