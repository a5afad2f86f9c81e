#include "mien/shot_plan.h"

#include "base/temporary_file.h"
#include "base/data_path.h"
#include "base/read_json.h"
#include "mien/character_mesh.h"
#include "mien/version.h"
#include "render/color/color.h"
#include "render/film/renderer.h"

#include <OpenImageIO/hash.h>
#include <OpenImageIO/imageio.h>

#include <charconv>
#include <fstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace mien::cli {
namespace {

constexpr const char* kFormat = "mien shot";
constexpr int kFormatVersion = 1;
// A scene's environment map in the plan: environment.EXT beside scene.json.
const std::string kEnvironmentMapName = "environment";

render::RenderPreset chosen_preset(const LookOptions& look) {
  render::RenderPreset preset;
  try {
    preset = render::preset_by_name(look.preset);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (look.resolution) {
    // from_chars reports overflow, where sscanf's %d wrapped 4294967306 round to 10.
    const std::string& text = *look.resolution;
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
  if (look.samples) preset.samples_per_pixel = *look.samples;
  if (look.denoise || look.no_denoise) preset.denoise = look.denoise;
  return preset;
}

json preset_json(const render::RenderPreset& p) {
  return {{"preset", p.name},
          {"width", p.width},
          {"height", p.height},
          {"samples_per_pixel", p.samples_per_pixel},
          {"subdiv_level", p.subdiv_level},
          {"subdiv_min_triangles", p.subdiv_min_triangles},
          {"max_depth", p.max_depth},
          {"russian_roulette_depth", p.russian_roulette_depth},
          {"denoise", p.denoise}};
}

// The named preset with the plan's values: a field a later build adds keeps its preset's value.
render::RenderPreset preset_from(const json& r) {
  render::RenderPreset p = render::preset_by_name(r.at("preset").get<std::string>());
  p.width = r.at("width");
  p.height = r.at("height");
  p.samples_per_pixel = r.at("samples_per_pixel");
  p.subdiv_level = r.at("subdiv_level");
  p.subdiv_min_triangles = r.at("subdiv_min_triangles");
  p.max_depth = r.at("max_depth");
  p.russian_roulette_depth = r.at("russian_roulette_depth");
  if (r.contains("denoise")) p.denoise = r.at("denoise");
  return p;
}

// What the portrait frames: the face, given by the paper's keypoints (brows, eyes, lips, chin),
// which every character has; a full head's skull and neck would shrink the face in the frame.
std::vector<Imath::V3f> portrait_points(const anim::Character& character) {
  std::vector<Imath::V3f> points;
  for (const std::string& name : anim::required_keypoint_names()) points.push_back(character.positions[character.keypoint(name)]);
  return points;
}

// The scene's description in the character's world (subject space fitted to its portrait).
render::SceneDescription fitted_to(const render::SceneDescription& scene, const anim::Character& character) {
  return scene.fitted_to_subject(render::bounds_of(portrait_points(character)));
}

// The scene's camera (fitted to the character) from between the eye pivots, in the character's
// frame: the point the eyes fixate on the camera, its direction and its distance (vergence);
// none for a character without both pivots, whose eyes do not turn.
std::optional<Imath::V3f> eyes_to_camera(const render::SceneDescription& scene, const anim::Character& character) {
  const std::optional<Imath::V3f> between = anim::between_the_eyes(character);
  if (!between) return std::nullopt;
  return fitted_to(scene, character).camera_position - *between;
}

// The character as loaded (which covers a glTF's external buffers), both of its files and every
// map its materials read (a repainted skin map changes the frames, so it changes the plan).
std::string character_hash(const anim::Character& c, const std::string& gltf, const std::string& keypoints) {
  OIIO::SHA1 sha;
  sha.append(file_hash(gltf));
  sha.append(file_hash(keypoints));
  sha.append(c.positions.data(), c.positions.size() * sizeof(Imath::V3f));
  sha.append(c.triangles.data(), c.triangles.size() * sizeof(c.triangles[0]));
  sha.append(c.triangle_material.data(), c.triangle_material.size() * sizeof(int));
  for (const std::string& m : c.materials) sha.append(m + '\n');
  for (const anim::MaterialFactors& f : c.material_factors) {
    const float factors[5] = {f.base_color.x, f.base_color.y, f.base_color.z, f.metallic, f.roughness};
    sha.append(factors, sizeof factors);
  }
  for (const anim::MaterialTextures& t : c.material_textures) {
    for (const anim::TextureRef* ref : {&t.base_color, &t.metallic_roughness}) {
      if (ref->file.empty()) continue;
      sha.append(ref->file.string() + '\n' + file_hash(ref->file) + '\n');
      const float transform[5] = {ref->offset.x, ref->offset.y, ref->scale.x, ref->scale.y, ref->rotation};
      sha.append(transform, sizeof transform);
    }
    sha.append(&t.alpha_cutoff, sizeof t.alpha_cutoff);
  }
  return sha.digest();
}

// The hash of everything a frame's pixels depend on besides its own state in timeline.json.
std::string shot_inputs_hash(const json& manifest) {
  json inputs = {{"mien_version", manifest.at("mien_version")},
                       {"character", manifest.at("character").at("sha1")},
                       {"method_data", manifest.at("method_data")},
                       {"render", manifest.at("render")},
                       {"scene", manifest.at("files").at("scene.json")},
                       {"materials", manifest.at("files").at("materials.json")}};
  // A scene's environment map is one of the frame's inputs too.
  for (const auto& [name, hash] : manifest.at("files").items())
    if (name.starts_with(kEnvironmentMapName)) inputs["environment_map"] = hash;
  return OIIO::SHA1::digest(inputs.dump().data(), inputs.dump().size());
}

void copy_atomically(const fs::path& from, const fs::path& to) {
  const std::string bytes = read_file(from);
  write_file_atomically(to, [&](std::ofstream& out) { out << bytes; });
}

json read_manifest(const fs::path& dir) {
  const fs::path file = dir / kManifestName;
  json m = read_json(file);
  if (!m.is_object() || m.value("format", "") != kFormat || m.value("format_version", 0) != kFormatVersion)
    throw InputError(file.string(), 0,
                     "not a shot manifest of format '" + std::string(kFormat) + "' version " +
                         std::to_string(kFormatVersion));
  if (m.at("mien_version") != mien_version())
    throw PlanMismatch(file.string() + ": planned by mien " + m.at("mien_version").get<std::string>() +
                       ", this is mien " + mien_version() + "; plan the shot again");
  for (const auto& [name, hash] : m.at("files").items())
    if (name.find('/') != std::string::npos || file_hash(dir / name) != hash.get<std::string>())
      throw PlanMismatch((dir / name).string() + ": differs from the plan (manifest.json); plan the shot again");
  for (const auto& [name, hash] : m.at("method_data").items())
    if (file_hash(data_path(name)) != hash.get<std::string>())
      throw PlanMismatch(data_path(name).string() +
                         ": method data differ from the plan's (another Mien data tree?); plan the shot again");
  return m;
}

anim::Character planned_character(const json& manifest) {
  const json& c = manifest.at("character");
  const std::string gltf = c.at("gltf"), keypoints = c.at("keypoints");
  anim::Character character = anim::load_character(gltf, keypoints);
  if (character_hash(character, gltf, keypoints) != c.at("sha1").get<std::string>())
    throw PlanMismatch(gltf + ": the character differs from the one planned (or its rig " + keypoints +
                       " does); plan the shot again");
  return character;
}

anim::TimedLine timed_line(const json& l) {
  anim::TimedLine line{};
  line.text = l.at("text");
  line.line_number = l.at("line");
  line.pinyin = l.at("pinyin");
  for (std::size_t e = 0; e < anim::kEmotionCount; ++e) line.emotion[e] = l.at("emotion").at(std::string(anim::kEmotionNames[e]));
  line.intensity = l.at("intensity");
  line.tagged = l.at("emotion_source") == "tag";
  line.start = l.at("start");
  line.end = l.at("end");
  return line;
}

}  // namespace

void add_look_options(CLI::App& command, LookOptions& look) {
  command.add_option("--preset", look.preset, "preview or film");
  command.add_option("--resolution", look.resolution, "WIDTHxHEIGHT, overrides the preset");
  command.add_option("--samples", look.samples, "samples per pixel, overrides the preset")->check(CLI::Range(1, 65536));
  CLI::Option* denoise = command.add_flag(
      "--denoise", look.denoise, "denoise the beauty (film: on, preview: off), keeping the traced one in the EXR (docs/render.md)");
  command.add_flag("--no-denoise", look.no_denoise, "write the beauty as traced")->excludes(denoise);
  command.add_option("--scene", look.scene, "camera and light description (docs/render.md)");
}

std::string file_hash(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "";
  OIIO::SHA1 sha;
  std::vector<char> buffer(1 << 16);
  while (in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || in.gcount() > 0)
    sha.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
  return sha.digest();
}

void plan_shot(const ShotOptions& o, const LookOptions& look) {
  const render::RenderPreset preset = chosen_preset(look);
  if (!fs::is_regular_file(look.scene)) throw UsageError(look.scene + ": cannot open scene file");
  render::SceneDescription scene;
  try {
    scene = render::SceneDescription::load(look.scene);
  } catch (const std::runtime_error& e) {  // the user's file: its errors name it and the line
    throw UsageError(e.what());
  }
  const std::string environment_map = scene.environment_map_file;  // the scene's map file, as it names it
  const std::optional<render::Backdrop>& backdrop = scene.backdrop;
  const anim::TimelineModels models = anim::TimelineModels::load_default();
  const AnimatedShot shot(o, models, [&](const anim::Character& c) { return eyes_to_camera(scene, c); });
  frame_range(o.frames, shot.frame_count());
  const auto [gltf, keypoints] = character_files(o);
  try {
    render::validate_positions(shot.character.positions);
  } catch (const std::invalid_argument& e) {
    throw InputError(gltf, 0, e.what());
  }
  const fs::path materials = render::MaterialLibrary::default_path();
  try {
    character_looks(shot.character, render::MaterialLibrary::load(materials)).resolve(shot.character.materials);
  } catch (const std::runtime_error& e) {  // a look that cannot be read
    throw InputError(gltf, 0, e.what());
  }
  if (backdrop && !render::MaterialLibrary::load(materials).contains(backdrop->material))
    throw InputError(look.scene, 0, "backdrop.material: '" + backdrop->material + "' is not a material of " + materials.string());

  // Everything that can refuse the input has been checked; now the files.
  const fs::path dir(o.out);
  prepare_output_dir(dir);
  write_shot_files(shot, dir);
  if (environment_map.empty()) {
    copy_atomically(look.scene, dir / "scene.json");
  } else {  // the map travels with the plan, beside its scene.json, which names it there
    const std::string copy = kEnvironmentMapName + fs::path(environment_map).extension().string();
    copy_atomically(fs::path(look.scene).parent_path() / environment_map, dir / copy);
    json scene = read_json(look.scene);
    scene["environment"]["map"] = copy;
    write_file_atomically(dir / "scene.json", [&](std::ofstream& out) { out << scene.dump(1) << '\n'; });
  }
  copy_atomically(materials, dir / "materials.json");
  copy_atomically(render::ColorConfig::default_path(), dir / "config.ocio");

  json manifest = {{"format", kFormat},
                   {"format_version", kFormatVersion},
                   {"mien_version", mien_version()},
                   {"shot", shot.script.shot},
                   {"fps", shot.timeline.fps},
                   {"frame_count", shot.frame_count()},
                   {"script", {{"path", fs::absolute(o.script).string()}, {"sha1", file_hash(o.script)}}},
                   {"character",
                    {{"gltf", fs::absolute(gltf).string()},
                     {"keypoints", fs::absolute(keypoints).string()},
                     {"sha1", character_hash(shot.character, gltf, keypoints)}}},
                   {"render", preset_json(preset)}};
  json& method = manifest["method_data"] = json::object();
  for (const std::string& name : animator_data_files()) method[name] = file_hash(data_path(name));
  json& files = manifest["files"] = json::object();
  for (const std::string name : {"timeline.json", "scene.json", "materials.json", "config.ocio"})
    files[name] = file_hash(dir / name);
  files[shot.script.shot + ".wav"] = file_hash(dir / (shot.script.shot + ".wav"));
  if (!environment_map.empty()) {
    const std::string copy = kEnvironmentMapName + fs::path(environment_map).extension().string();
    files[copy] = file_hash(dir / copy);
  }
  write_file_atomically(dir / kManifestName, [&](std::ofstream& out) { out << manifest.dump(1) << '\n'; });
}

PlannedShot::PlannedShot(const fs::path& shot_dir) try
    : dir(shot_dir),
      manifest(read_manifest(shot_dir)),
      shot(manifest.at("shot").get<std::string>()),
      fps(manifest.at("fps").get<double>()),
      preset(preset_from(manifest.at("render"))),
      character(planned_character(manifest)),
      animator(make_animator(character, manifest.at("character").at("keypoints").get<std::string>(),
                             anim::load_default_performance_rig())) {
  camera = scene().camera_position;
  const json timeline = read_json(dir / "timeline.json");
  const std::string inputs = shot_inputs_hash(manifest);
  for (const json& f : timeline.at("frames")) {
    frames.push_back(anim::frame_state_from_json(f));
    const std::string key = inputs + f.dump();
    frame_inputs.push_back(OIIO::SHA1::digest(key.data(), key.size()));
  }
  for (const json& l : timeline.at("lines")) lines.push_back(timed_line(l));
  if (frames.empty() || lines.empty() || frame_count() != manifest.at("frame_count").get<int>())
    throw PlanMismatch((dir / "timeline.json").string() + ": frame count differs from the manifest's");
} catch (const json::exception& e) {
  throw InputError((shot_dir / kManifestName).string(), 0, std::string("malformed shot plan: ") + e.what());
} catch (const std::invalid_argument& e) {  // an unknown preset name
  throw InputError((shot_dir / kManifestName).string(), 0, e.what());
}

fs::path PlannedShot::frame_file(int frame) const { return dir / frame_name(shot, frame, "exr"); }
fs::path PlannedShot::record_file(int frame) const { return dir / "done" / frame_name(shot, frame, "json"); }

namespace {

// The frame's record when it is one of ours for these inputs and this file size.
std::optional<json> matching_record(const PlannedShot& plan, int frame) {
  std::error_code error;
  const auto bytes = fs::file_size(plan.frame_file(frame), error);
  if (error) return std::nullopt;
  try {
    json record = json::parse(std::ifstream(plan.record_file(frame)));
    if (record.at("inputs") == plan.frame_inputs.at(frame - 1) && record.at("bytes") == bytes) return record;
  } catch (const json::exception&) {  // no record, or not one of ours
  }
  return std::nullopt;
}

}  // namespace

bool PlannedShot::recorded(int frame) const { return matching_record(*this, frame).has_value(); }

bool PlannedShot::finished(int frame) const {
  const std::optional<json> record = matching_record(*this, frame);
  return record && record->value("sha1", "") == file_hash(frame_file(frame)) &&
         OIIO::ImageInput::open(frame_file(frame).string()) != nullptr;
}

void PlannedShot::record_finished(int frame) const {
  const fs::path exr = frame_file(frame);
  const json record = {{"frame", frame},
                       {"inputs", frame_inputs.at(frame - 1)},
                       {"bytes", fs::file_size(exr)},
                       {"sha1", file_hash(exr)}};
  fs::create_directories(record_file(frame).parent_path());
  write_file_atomically(record_file(frame), [&](std::ofstream& out) { out << record.dump() << '\n'; });
}

const anim::TimedLine& PlannedShot::line_at(int frame) const {
  const double t = frames.at(frame - 1).t;
  const anim::TimedLine* line = &lines.front();
  for (const anim::TimedLine& l : lines)
    if (l.start <= t) line = &l;
  return *line;
}

render::SceneDescription PlannedShot::scene() const {
  return fitted_to(render::SceneDescription::load(dir / "scene.json"), character).focused_on(eye_points(character));
}

render::MaterialLibrary PlannedShot::looks() const { return render::MaterialLibrary::load(dir / "materials.json"); }

}  // namespace mien::cli
