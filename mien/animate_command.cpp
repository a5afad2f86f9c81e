// mien animate: the shot's timeline, sound, control meshes and exports, no render.
#include "anim/exporters/arkit.h"
#include "anim/exporters/gltf_animation.h"
#include "anim/exporters/obj_mesh.h"
#include "anim/exporters/point_cache.h"
#include "anim/exporters/rhubarb.h"
#include "anim/speech/wav.h"
#include "mien/commands.h"

#include <tbb/parallel_for.h>

#include <memory>

namespace fs = std::filesystem;

namespace mien::cli {
namespace {

// What the mesh options ask for beside the default rest OBJ and PC2 cache (docs/exports.md).
struct MeshOptions {
  bool mdd = false;           // --mdd: the cache as MDD too
  bool obj_sequence = false;  // --obj-sequence: every frame's posed mesh as SHOT.NNNN.obj
};

// The meshes of the --frames range: the rest mesh as SHOT.obj (its topology, texture
// coordinates and neutral positions) and the frames' positions as point caches, and where asked
// one OBJ a frame.
void write_meshes(const AnimatedShot& shot, const FrameRange& range, const MeshOptions& meshes, const fs::path& dir) {
  const std::string& name = shot.script.shot;
  anim::ObjMeshWriter(shot.character, anim::ObjMeshWriter::Uvs::with).write(shot.character.positions, dir / (name + ".obj"));
  const anim::PointCacheFrames frames{range.first, range.last - range.first + 1, shot.timeline.fps};
  const auto pose = [&](int frame) { return shot.pose(frame); };
  anim::write_point_cache(anim::PointCacheFormat::pc2, dir / (name + ".pc2"), shot.character.positions.size(), frames, pose);
  if (meshes.mdd)
    anim::write_point_cache(anim::PointCacheFormat::mdd, dir / (name + ".mdd"), shot.character.positions.size(), frames, pose);
  // Each file depends on its frame alone, so writing them in parallel changes no byte.
  if (meshes.obj_sequence) {
    const anim::ObjMeshWriter obj(shot.character, anim::ObjMeshWriter::Uvs::without);
    tbb::parallel_for(range.first, range.last + 1,
                      [&](int frame) { obj.write(shot.pose(frame), dir / frame_name(name, frame, "obj")); });
  }
}

int run_animate(const ShotOptions& o, const std::string& glb, const MeshOptions& meshes) {
  const anim::TimelineModels models = anim::TimelineModels::load_default();
  const AnimatedShot shot(o, models);
  const FrameRange range = frame_range(o.frames, shot.frame_count());
  const fs::path dir(o.out);
  prepare_output_dir(dir);
  write_shot_files(shot, dir);
  // The exports other tools read (docs/exports.md).
  const std::string& name = shot.script.shot;
  const anim::ArkitMapping arkit = anim::ArkitMapping::load_default(models.lips);
  anim::write_arkit_csv(shot.timeline, shot.animator, arkit, dir / (name + ".arkit.csv"));
  anim::write_arkit_json(shot.timeline, shot.animator, arkit, dir / (name + ".arkit.json"));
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
  write_meshes(shot, range, meshes, dir);
  return 0;
}

}  // namespace

Command add_animate_command(CLI::App& app) {
  auto shot = std::make_shared<ShotOptions>();
  auto glb = std::make_shared<std::string>();
  auto meshes = std::make_shared<MeshOptions>();
  CLI::App* command = app.add_subcommand("animate", "write the timeline, sound, the rest mesh (OBJ) and every frame's points (PC2 point cache), ARKit weights (Live Link Face CSV, JSON), Rhubarb mouth cues (and with --glb the animated glTF binary), no render");
  add_shot_options(*command, *shot);
  command->add_option("--glb", *glb, "also write the animated character as a glTF binary to FILE (docs/exports.md), its WAV beside it");
  command->add_flag("--mdd", meshes->mdd, "also write the point cache as MDD (SHOT.mdd)");
  command->add_flag("--obj-sequence", meshes->obj_sequence, "also write every frame's posed mesh as an OBJ (SHOT.NNNN.obj)");
  return {command, [shot, glb, meshes] { return run_animate(*shot, *glb, *meshes); }};
}

}  // namespace mien::cli
