#pragma once
// A planned shot (`mien plan`): a directory that holds everything a frame needs except its
// pixels, so that any process on any machine renders any frame of it, bit for bit, without
// re-running text analysis or speech. docs/FARM.md describes the files:
//   manifest.json   format and Mien version, the script, the character and the method data by
//                   content hash, the resolved render settings, the hashes of the files below
//   timeline.json   the exact animation state of every frame (doubles round-trip through JSON)
//   SHOT.wav        the shot's sound
//   scene.json      the camera and light as given (fitted to the character when rendered)
//   materials.json  the look
//   config.ocio     the colour configuration of previews and contact sheets
// and, as frames are rendered, SHOT.####.exr with done/SHOT.####.json beside: the frame's
// input hash, size and content hash, written after the frame, so a resumed render skips it.
#include "mien/shot.h"
#include "render/scene/material.h"
#include "render/scene/preset.h"
#include "render/scene/scene_description.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace mien::cli {

// The render settings a plan fixes: --preset, --resolution, --samples, --scene.
struct LookOptions {
  std::string preset = "preview";
  std::optional<std::string> resolution;  // WxH, overrides the preset's
  std::optional<int> samples;             // per pixel, overrides the preset's
  bool denoise = false, no_denoise = false;  // --denoise / --no-denoise, override the preset's
  std::string scene = render::SceneDescription::default_path().string();
};
void add_look_options(CLI::App& command, LookOptions& look);

// A shot directory that no longer matches its manifest (a file changed, or another Mien build
// or data tree reads it): exit code 3, re-plan it.
struct PlanMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kManifestName = "manifest.json";
inline bool is_shot_dir(const std::filesystem::path& dir) { return std::filesystem::is_regular_file(dir / kManifestName); }

// Plans o.script into o.out; o.frames, when given, must be a range of the shot. Input errors are thrown before anything
// is written; the manifest is written last, so a directory without one is no plan.
void plan_shot(const ShotOptions& o, const LookOptions& look);

// A plan as read back and checked against this Mien: the character, the animator, every
// frame's state and input hash. Not movable: the animator refers to `character`.
class PlannedShot {
 public:
  // Throws InputError for a missing or malformed manifest, PlanMismatch for one that does not
  // match the files, the character or the method data.
  explicit PlannedShot(const std::filesystem::path& dir);
  PlannedShot(const PlannedShot&) = delete;
  PlannedShot& operator=(const PlannedShot&) = delete;

  int frame_count() const { return static_cast<int>(frames.size()); }
  // The lids' seal sees the eyes from the shot's camera (FaceAnimator::pose).
  std::vector<Imath::V3f> pose(int frame) const { return animator.pose(frames.at(frame - 1), camera); }
  std::filesystem::path frame_file(int frame) const;
  std::filesystem::path record_file(int frame) const;
  // The frame's record matches its inputs and its EXR's size: cheap, for the frames of others.
  bool recorded(int frame) const;
  // Recorded, and the EXR is readable and its content hash is the record's.
  bool finished(int frame) const;
  // Writes the frame's record; call once its EXR is in place.
  void record_finished(int frame) const;
  // The line spoken at (or last before) the frame: its text and dominant emotion, for labels.
  const anim::TimedLine& line_at(int frame) const;

  render::SceneDescription scene() const;  // fitted to the character
  render::MaterialLibrary looks() const;
  std::filesystem::path color_config() const { return dir / "config.ocio"; }
  std::filesystem::path audio_file() const { return dir / (shot + ".wav"); }

  // Read-only once constructed (callers hold a const PlannedShot).
  std::filesystem::path dir;
  nlohmann::json manifest;
  std::string shot;
  double fps;
  render::RenderPreset preset;
  anim::Character character;
  anim::FaceAnimator animator;
  std::vector<anim::FrameState> frames;
  Imath::V3f camera;  // scene()'s camera position, in the character's space
  std::vector<anim::TimedLine> lines;
  std::vector<std::string> frame_inputs;  // per frame: hash of everything its pixels depend on
};

// SHA-1 of a file's bytes, as hex; "" for a file that cannot be read.
std::string file_hash(const std::filesystem::path& file);

}  // namespace mien::cli
