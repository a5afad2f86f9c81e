#pragma once
// What every shot command shares: the options that name a shot, its character files, the
// animated shot (script, character, timeline, animator) and the files beside its frames.
#include "base/input_error.h"
#include "anim/face/character.h"
#include "anim/script/script.h"
#include "anim/timeline/timeline.h"
#include "mien/frame_range.h"

#include <Imath/ImathVec.h>

#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mien::cli {

// Input problems found before anything is written; printed as one line, exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ShotOptions {
  std::string script;
  std::string out;
  std::string character = "ict";  // a built-in name (ict, mediapipe) or a glTF file
  std::string keypoints;          // the rig file; empty: the built-in's, or HEAD.keypoints.json
  double fps = 24.0;
  std::optional<std::string> frames;  // --frames A-B
  anim::LipMode lips = anim::LipMode::coarticulation;  // --lips (docs/lips.md)
  int sample_rate = anim::kShotSampleRate;  // --sample-rate; 0: espeak's own (native)
  std::vector<std::string> audio;  // --audio: one recording a dialogue line, in order (docs/audio.md)
  std::optional<std::string> face;  // --face: the speaker the rendered face is (docs/script.md)
};

// The character's glTF and rig file: a built-in's, or a user's head with its rig beside it
// (the built-ins' rigs would not fit it) unless --keypoints names one.
std::pair<std::string, std::string> character_files(const ShotOptions& o);

// The animator of a character with the method's expression rig and `performance`; a rig a DFFD
// region cannot use is an input error naming `keypoints`, the character's rig file.
anim::FaceAnimator make_animator(const anim::Character& character, const std::string& keypoints,
                                 const anim::PerformanceRig& performance);
// The method data files (under data_path) that the animator reads: a planned shot records
// their hashes, so a node with other data refuses to render it.
const std::vector<std::string>& animator_data_files();

// The shot's timeline and the animator that poses any frame of it. A pose is computed when a
// frame is written, never kept for the whole shot: a full head is 26,719 vertices, so a
// 10-minute shot's poses would need gigabytes. Not movable: the animator refers to `character`.
// `models` is the method data the command loaded once (anim::TimelineModels::load_default()).
// Where the camera the eyes fixate stands from between the character's eye pivots, in its frame
// (anim::TimelineSettings::camera_from_eyes); none: straight ahead at the performance rig's
// default distance.
using CameraFromEyes = std::function<std::optional<Imath::V3f>(const anim::Character&)>;

struct AnimatedShot {
  AnimatedShot(const ShotOptions& o, const anim::TimelineModels& models, const CameraFromEyes& camera_from_eyes = {});
  AnimatedShot(const AnimatedShot&) = delete;
  AnimatedShot& operator=(const AnimatedShot&) = delete;

  int frame_count() const { return static_cast<int>(timeline.frames.size()); }
  std::vector<Imath::V3f> pose(int frame) const { return animator.pose(timeline.frames.at(frame - 1)); }

  const anim::Script script;
  const anim::Character character;
  const anim::Timeline timeline;
  const anim::FaceAnimator animator;
  const std::vector<double> lip_gaps;  // per frame, for timeline.json
};

// SHOT.0001.EXT
std::string frame_name(const std::string& shot, int frame, const char* extension);

// The shot's sound and timeline.json.
void write_shot_files(const AnimatedShot& shot, const std::filesystem::path& dir);

// The --frames range of a shot, all of it when not given; a bad range is a UsageError.
FrameRange frame_range(const std::optional<std::string>& frames, int frame_count);

// Also removes the temporaries that runs killed on this host (kill -9, a crash) left behind.
void prepare_output_dir(const std::filesystem::path& dir);

}  // namespace mien::cli
