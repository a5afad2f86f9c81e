#include "mien/shot.h"

#include "mien/commands.h"

#include "base/data_path.h"
#include "anim/speech/wav.h"
#include "base/temporary_file.h"

#include <tbb/parallel_for.h>

#include <cstdio>

namespace fs = std::filesystem;

namespace mien::cli {
namespace {

// The built-in characters (docs/character.md), made at build time.
struct BuiltInCharacter {
  const char* name;
  const char* gltf;
  const char* keypoints;
};
constexpr BuiltInCharacter kBuiltInCharacters[] = {
    {"ict", MIEN_ICT_CHARACTER_GLTF, MIEN_ICT_CHARACTER_KEYPOINTS},
    {"mediapipe", MIEN_MEDIAPIPE_CHARACTER_GLTF, MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS}};

anim::Timeline plan(const anim::TimelineModels& models, const anim::Script& script, const ShotOptions& o,
                    const anim::Character& character, std::optional<Imath::V3f> camera_from_eyes) {
  anim::TimelineSettings settings;
  settings.camera_from_eyes = camera_from_eyes;
  if (const std::optional<Imath::V3f> between = anim::between_the_eyes(character))
    settings.eyes_from_head_pivot = *between - anim::Head(character, models.performance).pivot();
  settings.fps = o.fps;
  settings.lip_mode = o.lips;
  settings.sample_rate = o.sample_rate;
  settings.face = o.face;
  for (const std::string& file : o.audio) settings.recordings.push_back({file, anim::read_wav(file)});
  anim::Timeline timeline = anim::plan_timeline(models, script, settings);
  for (const std::string& warning : timeline.warnings) std::fprintf(stderr, "mien: warning: %s\n", warning.c_str());
  return timeline;
}

// Every frame is posed once for its lip gap, in parallel; each value depends on its frame alone.
std::vector<double> frame_lip_gaps(const anim::Timeline& timeline, const anim::FaceAnimator& animator) {
  std::vector<double> gaps(timeline.frames.size());
  tbb::parallel_for(std::size_t{0}, gaps.size(),
                    [&](std::size_t f) { gaps[f] = animator.lip_gap(animator.pose(timeline.frames[f])); });
  return gaps;
}

}  // namespace

anim::FaceAnimator make_animator(const anim::Character& character, const std::string& keypoints,
                                 const anim::PerformanceRig& performance) {
  try {
    return anim::FaceAnimator(character, anim::load_expression_rig(data_path(animator_data_files()[0])),
                              anim::FacialActions::load_default(), performance);
  } catch (const std::invalid_argument& e) {  // control points a DFFD region cannot use
    throw InputError(keypoints, 0, e.what());
  }
}

const std::vector<std::string>& animator_data_files() {
  // The expression rig (make_animator), then FacialActions::load_default()'s two tables.
  static const std::vector<std::string> files = {"anim/expression/data/expression_rig.json",
                                                 "anim/expression/data/facs_fields.json",
                                                 "anim/expression/data/emfacs.json"};
  return files;
}

std::pair<std::string, std::string> character_files(const ShotOptions& o) {
  for (const BuiltInCharacter& c : kBuiltInCharacters)
    if (o.character == c.name) return {c.gltf, o.keypoints.empty() ? c.keypoints : o.keypoints};
  return {o.character,
          o.keypoints.empty() ? fs::path(o.character).replace_extension().string() + ".keypoints.json" : o.keypoints};
}

AnimatedShot::AnimatedShot(const ShotOptions& o, const anim::TimelineModels& models, const CameraFromEyes& camera_from_eyes)
    : script(anim::load_script(o.script)),
      character(anim::load_character(character_files(o).first, character_files(o).second)),
      timeline(plan(models, script, o, character, camera_from_eyes ? camera_from_eyes(character) : std::nullopt)),
      animator(make_animator(character, character_files(o).second, models.performance)),
      lip_gaps(frame_lip_gaps(timeline, animator)) {}

std::string frame_name(const std::string& shot, int frame, const char* extension) {
  char number[16];
  std::snprintf(number, sizeof number, ".%04d.", frame);
  return shot + number + extension;
}

void write_shot_files(const AnimatedShot& shot, const fs::path& dir) {
  anim::write_wav(shot.timeline.audio, dir / (shot.script.shot + ".wav"));
  anim::write_timeline_json(shot.timeline, shot.lip_gaps, dir / "timeline.json");
}

FrameRange frame_range(const std::optional<std::string>& frames, int frame_count) {
  if (!frames) return {1, frame_count};
  try {
    return parse_frame_range(*frames, frame_count);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

void prepare_output_dir(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  // A file in the way, or a parent that is not a directory: the -o the user gave is unusable.
  if (error) throw UsageError(dir.string() + ": cannot create output directory: " + error.message());
  remove_stale_temporaries(dir);
}

void add_shot_options(CLI::App& command, ShotOptions& shot, bool writes_frames) {
  command.add_option("SCRIPT", shot.script, "script file (docs/script.md)")->required();
  if (writes_frames) {
    command.add_option("-o,--output", shot.out, "output directory")->required();
    command.add_option("--frames", shot.frames, "frame range A-B (1-based, inclusive)");
  }
  command.add_option("--lips", shot.lips, "lip mode: coarticulation (default) or paper (eq. 16), docs/lips.md")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, anim::LipMode>{{"coarticulation", anim::LipMode::coarticulation}, {"paper", anim::LipMode::paper}}));
  command.add_option("--character", shot.character, "ict (default), mediapipe, or a character glTF (docs/character.md)");
  command.add_option("--keypoints", shot.keypoints,
                     "rig file of the character (default for a glTF: NAME.keypoints.json beside NAME.gltf)");
  // Not CLI::Range, which lets NaN through (every comparison with it is false).
  command.add_option("--fps", shot.fps, "frame rate, 1 to 240")
      ->check(CLI::Validator(
          [](std::string& text) {
            double fps = 0;
            return CLI::detail::lexical_cast(text, fps) && fps >= 1.0 && fps <= 240.0
                       ? std::string()
                       : "'" + text + "' is not a frame rate from 1 to 240";
          },
          "FPS"));
  command.add_option("--face", shot.face, "the speaker whose face the shot renders (default: the script's [face] or first speaker), docs/script.md");
  command.add_option("--audio", shot.audio, "a recording of a dialogue line (WAV) whose timing drives the face; once a line, in order (docs/audio.md)")
      ->allow_extra_args(false);
  // "native" is 0: espeak's own rate, no resampling (docs/speech.md, "Resampling").
  command.add_option("--sample-rate", shot.sample_rate, "the sound's rate in Hz, 8000 to 192000 (default 48000), or native (espeak's 22050 Hz, not resampled)")
      ->transform(CLI::Validator(
          [](std::string& text) {
            int rate = 0;
            if (text == "native") text = "0";
            else if (!CLI::detail::lexical_cast(text, rate) || rate < anim::kMinSampleRate || rate > anim::kMaxSampleRate)
              return "'" + text + "' is not a sample rate from 8000 to 192000 Hz or native";
            return std::string();
          },
          "HZ|native"));
}

}  // namespace mien::cli
