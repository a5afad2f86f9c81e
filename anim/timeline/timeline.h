#pragma once
// The shot's timeline: every line spoken in turn, its expressions (the line's emotion, or its
// clauses' and mid-line tags', cues.h) each held to the next, and per frame the emotion, the simplified AUs, the lip shape and the speech weight W
// of eq. 17. The face's poses follow from it (FaceAnimator); docs/timeline.md has the JSON.
#include "anim/base/emotion.h"
#include "anim/dffd/face_deformer.h"
#include "anim/emotion/analyzer.h"
#include "anim/emotion/simple_au.h"
#include "anim/expression/facs.h"
#include "anim/expression/keypoint_motion.h"
#include "anim/lips/lip_track.h"
#include "anim/script/script.h"
#include "anim/speech/align.h"
#include "anim/speech/resample.h"
#include "anim/speech/speech.h"
#include "anim/text/text_models.h"
#include "anim/timeline/lid_seal.h"
#include "anim/timeline/performance.h"

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace mien::anim {

struct TimelineSettings {
  double fps = 24.0;  // film rate
  double lead_in = 0.5;  // seconds of silence before the first line: room for the expression to build
  double line_gap = 0.45;  // seconds between lines: a breath
  double tail = 0.75;  // seconds after the last line: the expression settles before the cut
  double emotion_transition = 0.35;  // seconds an expression takes to change, ending as its line or clause starts
  // The most a simplified AU may change between frames (issue 7, at 24 fps): a change larger than
  // emotion_transition allows takes longer, up to the time since the expression before began;
  // where even that is too short, each frame moves only as far as the limit allows.
  double max_au_step = 0.15;
  // Silences inside a line, added after espeak's own end of the clause (docs/timeline.md,
  // "Timing", has the reasons and the measured gaps).
  double comma_pause = 0.18;
  double sentence_pause = 0.32;
  double ellipsis_pause = 0.6;
  // A silence at least long_pause long (nothing spoken: between lines or in a pause) rests the
  // face: it holds the line's expression rest_hold seconds, then eases to neutral over rest_ease
  // and comes back over rest_return as the speech resumes (docs/timeline.md, "Silence").
  double long_pause = 1.0;  // "about a second": longer than any punctuation pause or the 0.45 s breath
  double rest_hold = 0.5;   // the face lingers on what was said before it lets go
  double rest_ease = 1.5;   // "over a second or two" (issue 7)
  double rest_return = 0.7;  // twice emotion_transition: from neutral no simplified AU steps over 0.15 a frame
  LipMode lip_mode = LipMode::coarticulation;  // docs/lips.md
  // The shot's sound: Hz, every line's audio resampled to it (anim/speech/resample.h); 0 keeps
  // espeak's own rate (22050 Hz). The timing is the same at any rate.
  int sample_rate = kShotSampleRate;
  // A user's recording per dialogue line (mien animate --audio), or none: espeak speaks. A
  // recorded line keeps espeak's phonemes, moved onto the recording (anim/speech/align.h), and
  // its sound; the envelope of eq. 17 follows it. docs/audio.md.
  std::vector<LineRecording> recordings;
  AlignmentSettings alignment;
  // The speaker whose face the shot renders (mien --face), over the script's [face] or first
  // speaker. Another speaker's lines are heard while the face listens (docs/timeline.md, "Dialogue").
  std::optional<std::string> face;
  // A listening face takes the speaker's line emotion at this share of its intensity: listeners
  // mimic a speaker's expression faintly (docs/timeline.md, "Dialogue", has the sources); 0.4 so
  // it reads as attention, not as the speaker's own performance (our choice).
  double listener_reaction = 0.4;
  // Where the camera the eyes fixate stands, in metres from between the character's eye pivots
  // in its frame (the head unturned: +x its left, +y up, +z in front); mien: the shot's scene
  // fitted to the character. None: straight ahead, performance.json's gaze_camera_distance_m.
  std::optional<Imath::V3f> camera_from_eyes;
  // Between the character's eye pivots from its head's pivot (anim::Head), in its frame: the
  // head's turn carries the eyes about the pivot, and they turn to keep the point they fixate
  // (motion.h). None: at the pivot, the head's rotation alone (mien passes the character's).
  std::optional<Imath::V3f> eyes_from_head_pivot;
};

// A silence inside a line: where it was made and when (seconds from the first frame).
struct TimedPause {
  PauseKind kind;  // comma, sentence_end, ellipsis or spelled
  double start, end;
};
std::string_view pause_kind_name(PauseKind kind);  // "comma", "sentence_end", "ellipsis", "spelled"

// One expression a line shows (docs/timeline.md, "Emotion within a line"): from `start` (the
// line's start for the first, else the first phoneme at or after `position`) to the next one.
enum class ExpressionSource { line, clause, tag };  // the line's emotion, a clause's analysis, a mid-line tag
std::string_view expression_source_name(ExpressionSource source);  // "line", "clause", "tag"
struct TimedExpression {
  std::size_t position;  // code point of the line's text it applies from
  double start;          // seconds
  EmotionWeights emotion;
  double intensity;
  ExpressionSource source;
};

// A [gaze] target of the script (docs/script.md) and when it applies: the line's start for a
// tag before its first word, the first phoneme at or after `position` inside it, its end (plus
// the [pause] lines' seconds before a [gaze] line) after its last word; 0 for the shot's opening gaze.
std::string_view gaze_kind_name(GazeTarget::Kind kind);  // "camera", "left", "right", "up", "down", "point"
struct TimedGaze {
  std::size_t position;  // code point of the line's text
  double start;          // seconds
  GazeTarget target;
};

struct TimedLine {
  std::string text;
  int line_number;
  std::string pinyin;  // numbered pinyin of the Hanzi runs, space separated; empty for none
  EmotionWeights emotion;
  double intensity;
  bool tagged;  // emotion from the script's tag rather than the analyser
  double start, end;  // seconds
  std::vector<TimedPause> pauses;
  std::vector<TimedExpression> expressions;  // in time order; the first at `start`
  std::vector<TimedGaze> gazes;              // in time order
  std::string speaker;  // the script's NAME (empty without names)
};

struct FrameState {
  double t;  // seconds
  EmotionWeights emotion;
  double intensity;
  SimpleAU simple_au;
  LipShape lip;
  double speech_weight;  // W of eq. 17
  double blink;          // lid closure of a blink, 0 open .. 1 shut (motion.h)
  double gaze_yaw, gaze_pitch;  // radians: towards the character's left (+x), up
  // Metres from between the eye pivots, along the gaze, to the point the eyes fixate (each eye
  // turns towards it: FaceAnimator::eye_turns). Infinite (parallel eyes) unless add_motion sets it.
  double gaze_distance = std::numeric_limits<double>::infinity();
  double head_pitch, head_yaw, head_roll;  // radians: up, towards +x, about z
};

struct Timeline {
  std::string shot;
  double fps;
  LipMode lip_mode;
  double duration;
  std::vector<TimedLine> lines;
  std::vector<FrameState> frames;  // frame n (1-based) is frames[n - 1], at t = (n - 1) / fps
  Utterance audio;  // the whole shot's sound; its phonemes are timed from the first frame
  std::vector<std::string> warnings;  // doubtful recordings (Alignment::warnings), for the command to print
  std::string face;  // the speaker the face is; lines of the others it listens to
};

// The method data a timeline is planned with: the text stage's tables, the emotion lexicons,
// Table 1's emotion model, the lip shapes and the performance rig. Loaded once by the executable
// (or a test) and passed in, so no stage loads data behind its callers' backs.
struct TimelineModels {
  TextModels text;
  EmotionAnalyzer analyzer;
  EmotionModel emotion;
  LipShapeTable lips;
  PerformanceRig performance;
  std::vector<SpeechVoice> voices;  // the default voice table (load_default_voice_table)

  // The committed files under data_path(); throws InputError naming a malformed one.
  static TimelineModels load_default();
};

// A span with nothing spoken, at least settings.long_pause long, between two spoken phonemes
// (pause phonemes count as silence). The lead-in and the tail are not: the face builds from
// neutral before the first line and holds the last line's expression to the cut.
struct Silence {
  double start, end;
};
std::vector<Silence> long_silences(const std::vector<PhonemeTiming>& phonemes, const TimelineSettings& settings);
// How far the face has eased to neutral at t in the silence: 0 outside it and for its first
// rest_hold seconds, then up to 1 over rest_ease, back to 0 over the rest_return before its end.
double rest_fade(const Silence& silence, const TimelineSettings& settings, double t);

// Analyses, speaks and times the script. Throws InputError for text it cannot speak, for a
// number of recordings other than the script's dialogue lines, for a recording that does
// not say its line (Alignment), for a cast voice espeak-ng lacks or whose phonemes the lip table
// does not map, and for a settings.face that is none of the script's speakers.
Timeline plan_timeline(const TimelineModels& models, const Script& script, const TimelineSettings& settings = {});

// The phonemes the face's lips say: the shot's, with the other speakers' made pauses ("_").
std::vector<PhonemeTiming> face_phonemes(const Timeline& timeline);

// Poses the character frame by frame: expression (eqs. 3-15), lips (Table 2, eq. 16 or
// coarticulation) blended by eq. 17, the lips closed at rest and the jaw rotated
// (performance.h), spread by DFFD (eqs. 1-2). docs/timeline.md, "The pose".
class FaceAnimator {
 public:
  FaceAnimator(const Character& character, ExpressionRig rig,
               FacialActions actions = FacialActions::load_default(),
               PerformanceRig performance = load_default_performance_rig());
  // `camera`: where the shot's camera stands in the character's space (the renderer's world; mien/
  // passes the fitted scene's camera position), so the lids' seal measures each eye along the ray
  // from it; without one, along the head's view axis (-z turned with the head).
  std::vector<Imath::V3f> pose(const FrameState& frame, const std::optional<Imath::V3f>& camera = std::nullopt) const;
  // Each eye's turn in the frame's pose (Eyes::turns); both the frame's gaze for a character
  // without eye pivots.
  EyeTurns eye_turns(const FrameState& frame) const;
  // The jaw's opening angle (radians) in the frame's pose; 0 for a character without a jaw pivot.
  double jaw_angle(const FrameState& frame) const;
  // Distance between the upper- and lower-lip mid keypoints over the neutral lip-top-to-chin H.
  double lip_gap(const std::vector<Imath::V3f>& positions) const;
  const ExpressionRig& expression_rig() const { return rig_; }
  // The pose in its parts, for exporters that rebuild it (anim/exporters/gltf_animation.h): the
  // keypoint offsets DFFD spreads, then the jaw's and the eyes' rigid motions, the lids' seal
  // (lid_seal_offsets) and the head's rigid motion.
  KeypointOffsets skin_offsets(const FrameState& frame) const;
  // What the lids' seal adds to the frame's skin (LidSeal::offsets, for the camera's view in the
  // frame's turned head; `camera` as for pose); none without a seal or a blink.
  std::vector<std::pair<int, Imath::V3f>> lid_seal_offsets(const FrameState& frame,
                                                           const std::optional<Imath::V3f>& camera = std::nullopt) const;
  const std::optional<LidSeal>& lid_seal() const { return lid_seal_; }
  // The tongue's two translations in the frame (Tongue::motion); the character must have a tongue.
  Tongue::Motion tongue_motion(const FrameState& frame) const;
  const FaceDeformer& deformer() const { return deformer_; }
  const std::optional<Jaw>& jaw() const { return jaw_; }
  const std::optional<Eyes>& eyes() const { return eyes_; }
  const std::optional<UpperTeeth>& upper_teeth() const { return upper_teeth_; }
  const std::optional<Tongue>& tongue() const { return tongue_; }
  const Head& head() const { return head_; }

 private:
  // The frame's keypoint offsets before the jaw and the rest closure.
  KeypointOffsets blended_offsets(const FrameState& frame) const;
  double jaw_angle(const KeypointOffsets& blended) const;
  KeypointOffsets skin_offsets(const FrameState& frame, double& jaw_angle) const;
  // The pose as far as the jaw: DFFD's skin and the jaw's set carried about its hinge.
  std::vector<Imath::V3f> pose_to_jaw(const FrameState& frame) const;
  // Each eye's view direction (kFaceSides order) in the frame's head before it turns: from
  // `camera` to the eye's pivot, or the head's view axis without a camera.
  std::array<Imath::V3f, 2> seal_views(const FrameState& frame, const std::optional<Imath::V3f>& camera) const;

  const Character& character_;
  ExpressionRig rig_;
  NeutralFace neutral_;
  std::vector<KeypointFollow> follows_;  // Character::follows by neutral_.index
  FacialActionRig actions_;
  FaceDeformer deformer_;
  KeypointOffsets rest_closure_;
  std::optional<Jaw> jaw_;
  std::optional<Eyes> eyes_;
  std::optional<UpperTeeth> upper_teeth_;
  std::optional<Tongue> tongue_;
  Head head_;
  std::optional<LidSeal> lid_seal_;
};

// Writes timeline.json (temporary name, then renamed); `lip_gaps` has one value per frame.
void write_timeline_json(const Timeline& timeline, const std::vector<double>& lip_gaps,
                         const std::filesystem::path& file);

// One of timeline.json's frames read back whole (the inverse of write_timeline_json's), so that a
// planned shot renders the poses `mien animate` wrote: blink, gaze, head and the lips' hold
// included. Throws nlohmann's exception for a missing or mistyped field; the caller names the file.
FrameState frame_state_from_json(const nlohmann::json& frame);

}  // namespace mien::anim
