// mien: script -> timeline (anim/) -> per-frame control meshes -> path-traced EXR frames (render/).
// Exit codes: 0 everything asked for was written; 2 bad input (one line naming file and place,
// nothing written; `analyze --batch`: some line got an error object); 1 any other failure.
#include "anim/base/atomic_file.h"
#include "anim/base/data_path.h"
#include "anim/base/input_error.h"
#include "anim/emotion/analyzer.h"
#include "anim/dffd/face_deformer.h"
#include "anim/face/builders/landmark_rig.h"
#include "anim/face/character.h"
#include "anim/speech/wav.h"
#include "anim/text/pinyin.h"
#include "anim/text/utf8.h"
#include "anim/timeline/timeline.h"
#include "common/temporary_file.h"
#include "mien/character_mesh.h"
#include "mien/frame_range.h"
#include "render/color/color.h"
#include "render/film/contact_sheet.h"
#include "render/film/renderer.h"
#include "render/scene/material.h"
#include "render/scene/preset.h"
#include "render/scene/scene_description.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

namespace fs = std::filesystem;
using namespace mien;

namespace {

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
};

// The built-in characters (docs/character.md), made at build time.
struct BuiltInCharacter {
  const char* name;
  const char* gltf;
  const char* keypoints;
};
constexpr BuiltInCharacter kBuiltInCharacters[] = {
    {"ict", MIEN_ICT_CHARACTER_GLTF, MIEN_ICT_CHARACTER_KEYPOINTS},
    {"mediapipe", MIEN_MEDIAPIPE_CHARACTER_GLTF, MIEN_MEDIAPIPE_CHARACTER_KEYPOINTS}};

// The character's glTF and rig file: a built-in's, or a user's head with its rig beside it
// (the built-ins' rigs would not fit it) unless --keypoints names one.
std::pair<std::string, std::string> character_files(const ShotOptions& o) {
  for (const BuiltInCharacter& c : kBuiltInCharacters)
    if (o.character == c.name) return {c.gltf, o.keypoints.empty() ? c.keypoints : o.keypoints};
  return {o.character,
          o.keypoints.empty() ? fs::path(o.character).replace_extension().string() + ".keypoints.json" : o.keypoints};
}

// The shot's timeline and the animator that poses any frame of it. A pose is computed when a
// frame is written, never kept for the whole shot: a full head is 26,719 vertices, so a
// 10-minute shot's poses would need gigabytes. Not movable: the animator refers to `character`.
struct AnimatedShot {
  explicit AnimatedShot(const ShotOptions& o)
      : script(anim::load_script(o.script)),
        character(anim::load_character(character_files(o).first, character_files(o).second)),
        timeline(plan(script, o.fps)),
        animator(make_animator(character, character_files(o).second)),
        lip_gaps(frame_lip_gaps(timeline, animator)) {}
  AnimatedShot(const AnimatedShot&) = delete;
  AnimatedShot& operator=(const AnimatedShot&) = delete;

  int frame_count() const { return static_cast<int>(timeline.frames.size()); }
  std::vector<Imath::V3f> pose(int frame) const { return animator.pose(timeline.frames.at(frame - 1)); }

  const anim::Script script;
  const anim::Character character;
  const anim::Timeline timeline;
  const anim::FaceAnimator animator;
  const std::vector<double> lip_gaps;  // per frame, for timeline.json

 private:
  static anim::Timeline plan(const anim::Script& script, double fps) {
    anim::TimelineSettings settings;
    settings.fps = fps;
    return anim::plan_timeline(script, settings);
  }
  static anim::FaceAnimator make_animator(const anim::Character& character, const std::string& keypoints) {
    try {
      return anim::FaceAnimator(character,
                                anim::load_expression_rig(anim::data_path("anim/expression/data/expression_rig.json")));
    } catch (const std::invalid_argument& e) {  // control points a DFFD region cannot use
      throw anim::InputError(keypoints, 0, e.what());
    }
  }
  // Every frame is posed once for its lip gap, in parallel; each value depends on its frame alone.
  static std::vector<double> frame_lip_gaps(const anim::Timeline& timeline, const anim::FaceAnimator& animator) {
    std::vector<double> gaps(timeline.frames.size());
    tbb::parallel_for(std::size_t{0}, gaps.size(),
                      [&](std::size_t f) { gaps[f] = animator.lip_gap(animator.pose(timeline.frames[f])); });
    return gaps;
  }
};

// What the portrait frames: the face, given by the paper's keypoints (brows, eyes, lips, chin),
// which every character has; a full head's skull and neck would shrink the face in the frame.
std::vector<Imath::V3f> portrait_points(const anim::Character& character) {
  std::vector<Imath::V3f> points;
  for (const std::string& name : anim::required_keypoint_names()) points.push_back(character.positions[character.keypoint(name)]);
  return points;
}

std::string frame_name(const std::string& shot, int frame, const char* extension) {
  char number[16];
  std::snprintf(number, sizeof number, ".%04d.", frame);
  return shot + number + extension;
}

void write_shot_files(const AnimatedShot& shot, const fs::path& dir) {
  anim::write_wav(shot.timeline.audio, dir / (shot.script.shot + ".wav"));
  anim::write_timeline_json(shot.timeline, shot.lip_gaps, dir / "timeline.json");
}

// Wavefront OBJ, one file per frame: the per-frame control mesh for other tools.
void write_obj(const anim::Character& character, const std::vector<Imath::V3f>& positions, const fs::path& file) {
  anim::write_file_atomically(file, [&](std::ofstream& out) {
    out << "# mien control mesh\n";
    for (const Imath::V3f& p : positions) out << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
    int material = -1;
    for (std::size_t t = 0; t < character.triangles.size(); ++t) {
      if (character.triangle_material[t] != material) {
        material = character.triangle_material[t];
        out << "usemtl " << character.materials[material] << '\n';
      }
      const auto& tri = character.triangles[t];
      out << "f " << tri[0] + 1 << ' ' << tri[1] + 1 << ' ' << tri[2] + 1 << '\n';
    }
  });
}

cli::FrameRange frame_range(const std::optional<std::string>& frames, int frame_count) {
  if (!frames) return {1, frame_count};
  try {
    return cli::parse_frame_range(*frames, frame_count);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

// Also removes the temporaries that runs killed on this host (kill -9, a crash) left behind.
void prepare_output_dir(const fs::path& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error(dir.string() + ": cannot create output directory: " + error.message());
  remove_stale_temporaries(dir);
}

struct RenderOptions {
  std::string preset = "preview";
  std::optional<std::string> resolution;  // WxH, overrides the preset's
  std::optional<int> samples;             // per pixel, overrides the preset's
  int threads = 0;
  std::string scene = render::SceneDescription::default_path().string();
};

render::RenderPreset chosen_preset(const RenderOptions& r) {
  render::RenderPreset preset;
  try {
    preset = render::preset_by_name(r.preset);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (r.resolution) {
    // from_chars reports overflow, where sscanf's %d wrapped 4294967306 round to 10.
    const std::string& text = *r.resolution;
    const char* const end = text.data() + text.size();
    int w = 0, h = 0;
    const auto [x, width_error] = std::from_chars(text.data(), end, w);
    const auto [last, height_error] =
        x < end && *x == 'x' ? std::from_chars(x + 1, end, h) : std::from_chars_result{x, std::errc::invalid_argument};
    if (width_error != std::errc() || height_error != std::errc() || last != end || w < 1 || h < 1 || w > 16384 ||
        h > 16384)
      throw UsageError("--resolution '" + text + "' is not WIDTHxHEIGHT (1 to 16384 each)");
    preset.width = w;
    preset.height = h;
  }
  if (r.samples) preset.samples_per_pixel = *r.samples;
  return preset;
}

int run_render(const ShotOptions& o, const std::optional<std::string>& frames, const RenderOptions& r) {
  const render::RenderPreset preset = chosen_preset(r);
  const std::string& scene_file = r.scene;
  const int threads = r.threads;
  std::optional<tbb::global_control> limit;
  if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, threads);
  const AnimatedShot shot(o);
  const cli::FrameRange range = frame_range(frames, shot.frame_count());
  try {
    render::validate_positions(shot.character.positions);
  } catch (const std::invalid_argument& e) {
    throw anim::InputError(character_files(o).first, 0, e.what());
  }
  const render::MaterialLibrary looks = render::MaterialLibrary::load(render::MaterialLibrary::default_path());
  if (!fs::is_regular_file(scene_file)) throw UsageError(scene_file + ": cannot open scene file");
  const render::SceneDescription scene = [&] {
    try {
      return render::SceneDescription::load(scene_file);
    } catch (const std::runtime_error& e) {  // the user's file: its errors name it and the line
      throw UsageError(e.what());
    }
  }().fitted_to_subject(render::bounds_of(portrait_points(shot.character)));
  const render::ColorConfig color(render::ColorConfig::default_path());

  // Everything that can refuse the input is built before the first file is written.
  render::Renderer renderer(cli::render_topology(shot.character), looks, scene, preset);
  // A contact sheet of up to 16 frames spread evenly over the rendered range, at half size (at
  // least a pixel).
  const int count = range.last - range.first + 1;
  const int tiles = std::min(count, 16);
  render::ContactSheet sheet(4, std::max(1, preset.width / 2), std::max(1, preset.height / 2),
                             color.display_processor(render::kDefaultDisplay, render::kDefaultView));
  const fs::path dir(o.out);
  prepare_output_dir(dir);
  write_shot_files(shot, dir);
  int next_tile = 0;
  for (int frame = range.first; frame <= range.last; ++frame) {
    const auto begin = std::chrono::steady_clock::now();
    const render::FrameImage image = renderer.render(shot.pose(frame), frame);
    renderer.write_exr(image, dir / frame_name(shot.script.shot, frame, "exr"));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    std::fprintf(stderr, "mien: frame %d (%d of %d) %d spp %.2f s\n", frame, frame - range.first + 1, count,
                 preset.samples_per_pixel, seconds);
    if (next_tile < tiles && frame - range.first == static_cast<int>(static_cast<long>(next_tile) * count / tiles)) {
      sheet.add(image);
      ++next_tile;
    }
  }
  sheet.write_png(dir / (shot.script.shot + ".contact.png"));
  return 0;
}

struct RigOptions {
  std::string mesh;
  std::string landmarks;
  std::string out;  // empty: MESH.keypoints.json beside the mesh
  std::string plane = "cylinder";
};

// A starting rig for a user's head from its 68 landmark vertices (docs/character.md): the same
// keypoint layout and region rules that rig the ICT-FaceKit head.
int run_rig(const RigOptions& r) {
  anim::Character c;
  anim::load_character_mesh(r.mesh, c);
  c.source = r.mesh;
  if (r.plane == "cylinder") c.dffd_plane = anim::DffdPlane::cylinder;
  else if (r.plane != "frontal") throw UsageError("rig: --plane must be frontal or cylinder");
  const anim::Landmarks68 landmarks = anim::load_landmarks(r.landmarks, static_cast<int>(c.positions.size()));
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    if (!c.deformable[landmarks[i]])
      throw anim::InputError(r.landmarks, 0, "landmarks[" + std::to_string(i) + "] = " + std::to_string(landmarks[i]) +
                                                 " is not a deformable (skin) vertex");
  std::vector<std::string> skipped;
  anim::bind_from_landmarks(c, landmarks, c.deformable, anim::load_keypoint_layout(anim::default_keypoint_layout_path()),
                            r.landmarks, &skipped);
  anim::validate_character(c, r.landmarks);
  try {
    const anim::FaceDeformer deformer(c);  // control points a DFFD region cannot use are the landmarks' fault
  } catch (const std::invalid_argument& e) {
    throw anim::InputError(r.landmarks, 0, e.what());
  }
  const fs::path out = r.out.empty() ? fs::path(r.mesh).replace_extension(".keypoints.json") : fs::path(r.out);
  anim::save_rig(c, out, r.mesh);
  std::fprintf(stderr, "mien: %s: %zu keypoints, %zu regions", out.c_str(), c.keypoints.size(), c.regions.size());
  for (const std::string& name : skipped) std::fprintf(stderr, "; %s shares a vertex, left out", name.c_str());
  std::fprintf(stderr, "\n");
  return 0;
}

int run_animate(const ShotOptions& o, const std::optional<std::string>& frames) {
  const AnimatedShot shot(o);
  const cli::FrameRange range = frame_range(frames, shot.frame_count());
  const fs::path dir(o.out);
  prepare_output_dir(dir);
  write_shot_files(shot, dir);
  for (int frame = range.first; frame <= range.last; ++frame)
    write_obj(shot.character, shot.pose(frame), dir / frame_name(shot.script.shot, frame, "obj"));
  return 0;
}

nlohmann::json analysis_json(const std::string& text, const std::string& file, int line) {
  const anim::EmotionAnalysis a = anim::EmotionAnalyzer::shared().analyze(text, file, line);
  nlohmann::json emotion = nlohmann::json::object();
  for (std::size_t i = 0; i < anim::kEmotionCount; ++i) emotion[std::string(anim::kEmotionNames[i])] = a.weights[i];
  return {{"text", text},
          {"emotion", emotion},
          {"intensity", a.intensity},
          {"dominant", std::string(anim::kEmotionNames[static_cast<std::size_t>(a.dominant())])},
          {"pinyin", anim::to_pinyin_string(text)}};
}

int run_analyze(const std::optional<std::string>& text, const std::optional<std::string>& batch, bool json) {
  if (text.has_value() == batch.has_value()) throw UsageError("analyze: give either TEXT or --batch FILE");
  if (text) {
    if (text->empty()) throw anim::InputError("<argument>", 0, "empty text");
    const nlohmann::json a = analysis_json(*text, "<argument>", 0);
    if (json) {
      std::cout << a.dump() << '\n';
    } else {
      std::cout << "text       " << *text << "\npinyin     " << a["pinyin"].get<std::string>() << "\ndominant   "
                << a["dominant"].get<std::string>() << "\nintensity  " << a["intensity"].get<double>() << '\n';
      for (const auto& [name, weight] : a["emotion"].items())
        std::cout << "  " << name << ' ' << weight.get<double>() << '\n';
    }
    return 0;
  }
  if (!json) throw UsageError("analyze: --batch writes JSON Lines; add --json");
  std::ifstream in(*batch, std::ios::binary);
  if (!in) throw anim::InputError(*batch, 0, "cannot open batch file");
  // One JSON object per input line, in order: its analysis, or for a line that cannot be
  // analysed {"line", "error"}; the exit code says whether any line failed.
  bool all_analysed = true;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);  // byte-order mark
    nlohmann::json row;
    try {
      if (line.empty()) throw anim::InputError(*batch, number, "empty line");
      anim::decode_utf8(line, *batch, number);
      row = analysis_json(line, *batch, number);
      row["line"] = number;
    } catch (const anim::InputError& e) {
      row = {{"line", number}, {"error", e.what()}};
      all_analysed = false;
    }
    std::cout << row.dump() << '\n';
  }
  if (number == 0) throw anim::InputError(*batch, 0, "batch file has no lines");
  return all_analysed ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  remove_temporaries_on_signals();
  CLI::App app{"mien: text-driven emotional facial animation, rendered to color-managed EXR"};
  app.require_subcommand(1);

  ShotOptions shot;
  std::optional<std::string> frames;
  RenderOptions render_options;

  const auto add_shot_options = [&](CLI::App* command) {
    command->add_option("SCRIPT", shot.script, "script file (docs/script.md)")->required();
    command->add_option("-o,--output", shot.out, "output directory")->required();
    command->add_option("--frames", frames, "frame range A-B (1-based, inclusive)");
    command->add_option("--character", shot.character,
                        "ict (default), mediapipe, or a character glTF (docs/character.md)");
    command->add_option("--keypoints", shot.keypoints,
                        "rig file of the character (default for a glTF: NAME.keypoints.json beside NAME.gltf)");
    // Not CLI::Range, which lets NaN through (every comparison with it is false).
    command->add_option("--fps", shot.fps, "frame rate, 1 to 240")->check(CLI::Validator(
        [](std::string& text) {
          double fps = 0;
          return CLI::detail::lexical_cast(text, fps) && fps >= 1.0 && fps <= 240.0
                     ? std::string()
                     : "'" + text + "' is not a frame rate from 1 to 240";
        },
        "FPS"));
  };
  CLI::App* render_cmd = app.add_subcommand("render", "render a script to <shot>.####.exr, <shot>.wav, timeline.json");
  add_shot_options(render_cmd);
  render_cmd->add_option("--preset", render_options.preset, "preview or film");
  render_cmd->add_option("--resolution", render_options.resolution, "WIDTHxHEIGHT, overrides the preset");
  render_cmd->add_option("--samples", render_options.samples, "samples per pixel, overrides the preset")
      ->check(CLI::Range(1, 65536));
  render_cmd->add_option("--threads", render_options.threads, "worker threads (0: all cores); frames are identical for any")
      ->check(CLI::NonNegativeNumber);
  render_cmd->add_option("--scene", render_options.scene, "camera and light description (docs/render.md)");

  CLI::App* animate_cmd = app.add_subcommand("animate", "write the timeline, sound and per-frame OBJ meshes, no render");
  add_shot_options(animate_cmd);

  RigOptions rig;
  CLI::App* rig_cmd = app.add_subcommand("rig", "write a starting rig file for a head from its 68 landmark vertices");
  rig_cmd->add_option("MESH", rig.mesh, "the head's glTF (docs/character.md)")->required();
  rig_cmd->add_option("--landmarks", rig.landmarks, "JSON {\"landmarks\": [68 vertex indices]}, Multi-PIE order")->required();
  rig_cmd->add_option("-o,--output", rig.out, "rig file (default: MESH.keypoints.json beside the mesh)");
  rig_cmd->add_option("--plane", rig.plane, "DFFD plane: cylinder (a full head, default) or frontal (a face mask)");

  std::optional<std::string> text, batch;
  bool json = false;
  CLI::App* analyze_cmd = app.add_subcommand("analyze", "emotion weights and pinyin of a text");
  analyze_cmd->add_option("TEXT", text, "the text");
  analyze_cmd->add_option("--batch", batch, "one text per line; writes JSON Lines");
  analyze_cmd->add_flag("--json", json, "print JSON");

  // One line, like every other input error.
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return std::string("mien: ") + e.what() + "\n"; });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*render_cmd) return run_render(shot, frames, render_options);
    if (*animate_cmd) return run_animate(shot, frames);
    if (*rig_cmd) return run_rig(rig);
    return run_analyze(text, batch, json);
  } catch (const anim::InputError& e) {
    std::fprintf(stderr, "mien: %s\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "mien: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mien: %s\n", e.what());
    return 1;
  }
}
