// mien animate: the shot's timeline, sound and per-frame control meshes, no render.
#include "base/temporary_file.h"
#include "anim/exporters/arkit.h"
#include "anim/exporters/gltf_animation.h"
#include "anim/exporters/rhubarb.h"
#include "anim/speech/wav.h"
#include "mien/commands.h"

#include <fstream>
#include <memory>

namespace fs = std::filesystem;

namespace mien::cli {
namespace {

// Wavefront OBJ, one file per frame: the per-frame control mesh for other tools.
void write_obj(const anim::Character& character, const std::vector<Imath::V3f>& positions, const fs::path& file) {
  write_file_atomically(file, [&](std::ofstream& out) {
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

int run_animate(const ShotOptions& o, const std::string& glb) {
  const anim::TimelineModels models = anim::TimelineModels::load_default();
  const AnimatedShot shot(o, models);
  const FrameRange range = frame_range(o.frames, shot.frame_count());
  const fs::path dir(o.out);
  prepare_output_dir(dir);
  write_shot_files(shot, dir);
  // The exports other tools read (docs/exports.md).
  const std::string& name = shot.script.shot;
  const anim::ArkitMapping arkit = anim::ArkitMapping::load_default(models.lips);
  anim::write_arkit_csv(shot.timeline, shot.animator.expression_rig(), arkit, dir / (name + ".arkit.csv"));
  anim::write_arkit_json(shot.timeline, shot.animator.expression_rig(), arkit, dir / (name + ".arkit.json"));
  anim::write_rhubarb_tsv(anim::mouth_cues(anim::face_phonemes(shot.timeline), models.lips),
                          dir / (name + ".rhubarb.tsv"));
  // The glTF binary where --glb asks for one, its sound beside it (FILE's name with .wav).
  if (!glb.empty()) {
    const fs::path glb_file(glb);
    const fs::path wav = fs::path(glb_file).replace_extension(".wav");
    if (!glb_file.parent_path().empty()) prepare_output_dir(glb_file.parent_path());
    anim::write_wav(shot.timeline.audio, wav);
    anim::write_animated_glb(shot.character, shot.animator, shot.timeline, wav.filename().string(), glb_file);
  }
  for (int frame = range.first; frame <= range.last; ++frame)
    write_obj(shot.character, shot.pose(frame), dir / frame_name(shot.script.shot, frame, "obj"));
  return 0;
}

}  // namespace

Command add_animate_command(CLI::App& app) {
  auto shot = std::make_shared<ShotOptions>();
  auto glb = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand("animate", "write the timeline, sound, per-frame OBJ meshes, ARKit weights (Live Link Face CSV, JSON), Rhubarb mouth cues (and with --glb the animated glTF binary), no render");
  add_shot_options(*command, *shot);
  command->add_option("--glb", *glb, "also write the animated character as a glTF binary to FILE (docs/exports.md), its WAV beside it");
  return {command, [shot, glb] { return run_animate(*shot, *glb); }};
}

}  // namespace mien::cli
