// mien rig: a starting rig file for a user's head from its 68 landmark vertices
// (docs/character.md): the same keypoint layout and region rules that rig the ICT-FaceKit head.
#include "anim/dffd/face_deformer.h"
#include "anim/face/builders/landmark_rig.h"
#include "mien/commands.h"

#include <cstdio>
#include <memory>

namespace fs = std::filesystem;

namespace mien::cli {
namespace {

struct RigOptions {
  std::string mesh;
  std::string landmarks;
  std::string out;  // empty: MESH.keypoints.json beside the mesh
  std::string plane = "cylinder";
};

int run_rig(const RigOptions& r) {
  anim::Character c;
  anim::load_character_mesh(r.mesh, c);
  c.source = r.mesh;
  if (r.plane == "cylinder") c.dffd_plane = anim::DffdPlane::cylinder;
  else if (r.plane != "frontal") throw UsageError("rig: --plane must be frontal or cylinder");
  const anim::Landmarks68 landmarks = anim::load_landmarks(r.landmarks, static_cast<int>(c.positions.size()));
  const std::vector<bool> skin = anim::bindable_vertices(c);
  for (std::size_t i = 0; i < landmarks.size(); ++i)
    if (!skin[landmarks[i]])
      throw InputError(r.landmarks, 0, "landmarks[" + std::to_string(i) + "] = " + std::to_string(landmarks[i]) +
                                                 " is not a deformable (skin) vertex");
  std::vector<std::string> skipped;
  anim::bind_from_landmarks(c, landmarks, skin, anim::load_keypoint_layout(anim::default_keypoint_layout_path()),
                            r.landmarks, &skipped);
  anim::validate_character(c, r.landmarks);
  try {
    const anim::FaceDeformer deformer(c);  // control points a DFFD region cannot use are the landmarks' fault
  } catch (const std::invalid_argument& e) {
    throw InputError(r.landmarks, 0, e.what());
  }
  const fs::path out = r.out.empty() ? fs::path(r.mesh).replace_extension(".keypoints.json") : fs::path(r.out);
  anim::save_rig(c, out, r.mesh);
  std::fprintf(stderr, "mien: %s: %zu keypoints, %zu regions", out.c_str(), c.keypoints.size(), c.regions.size());
  for (const std::string& name : skipped) std::fprintf(stderr, "; %s shares a vertex, left out", name.c_str());
  std::fprintf(stderr, "\n");
  return 0;
}

}  // namespace

Command add_rig_command(CLI::App& app) {
  auto options = std::make_shared<RigOptions>();
  CLI::App* command = app.add_subcommand("rig", "write a starting rig file for a head from its 68 landmark vertices");
  command->add_option("MESH", options->mesh, "the head's glTF (docs/character.md)")->required();
  command->add_option("--landmarks", options->landmarks, "JSON {\"landmarks\": [68 vertex indices]}, Multi-PIE order")
      ->required();
  command->add_option("-o,--output", options->out, "rig file (default: MESH.keypoints.json beside the mesh)");
  command->add_option("--plane", options->plane, "DFFD plane: cylinder (a full head, default) or frontal (a face mask)");
  return {command, [options] { return run_rig(*options); }};
}

}  // namespace mien::cli
