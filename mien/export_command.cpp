// mien export: one frame of a planned shot as the renderer sees it, for another renderer
// (bench/cycles renders it in Blender's Cycles): the subdivided mesh on the limit surface as
// OBJ (positions, limit normals, texture coordinates, a usemtl group per material) and the
// world-space camera, lights, environment, looks and render settings as JSON.
#include "base/obj_writer.h"
#include "base/temporary_file.h"
#include "mien/character_mesh.h"
#include "mien/commands.h"
#include "mien/shot_plan.h"
#include "render/subdiv/subdivider.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <memory>

namespace fs = std::filesystem;
using nlohmann::json;

namespace mien::cli {
namespace {

json vec(const Imath::V3f& v) { return {v.x, v.y, v.z}; }

const char* map_value(render::TextureMap::Kind kind) {
  switch (kind) {
    case render::TextureMap::Kind::color: return "color (converted from the file's colour space to ACEScg)";
    case render::TextureMap::Kind::green: return "green channel (data)";
    case render::TextureMap::Kind::blue: return "blue channel (data)";
    case render::TextureMap::Kind::red: return "red channel (data)";
    case render::TextureMap::Kind::alpha: return "alpha channel (data)";
    case render::TextureMap::Kind::vector: return "tangent-space normal, RGB (data)";
  }
  return "";
}

json map_json(const render::MaterialLibrary& looks, int index) {
  if (index < 0) return nullptr;
  const render::TextureMap& m = looks.maps().at(index);
  return {{"file", fs::absolute(m.file).string()},
          {"offset", {m.offset.x, m.offset.y}},
          {"scale", {m.scale.x, m.scale.y}},
          {"rotation", m.rotation},
          {"value", map_value(m.kind)}};
}

json material_json(const render::MaterialLibrary& looks, const render::Material& m) {
  return {{"base_color", vec(m.base_color)},
          {"roughness", m.roughness},
          {"specular_f0", m.specular_f0},
          {"specular_lobe_2", {{"weight", m.specular_lobe_2_weight}, {"roughness", m.specular_lobe_2_roughness}}},
          {"mean_free_path_mm", vec(m.mean_free_path_mm)},
          {"lambertian", m.lambertian},
          {"dielectric_ior", m.dielectric_ior},
          {"base_color_map", map_json(looks, m.base_color_map)},
          {"roughness_map", map_json(looks, m.roughness_map)},
          {"metallic", m.metallic},
          {"metallic_map", map_json(looks, m.metallic_map)},
          // true: the maps multiply base_color, roughness and metallic (a glTF's own material);
          // false: they replace them (Material::maps_scale_constants).
          {"maps_scale_constants", m.maps_scale_constants},
          {"normal_map", map_json(looks, m.normal_map)},
          {"normal_scale", m.normal_scale},
          {"occlusion_map", map_json(looks, m.occlusion_map)},
          {"occlusion_strength", m.occlusion_strength},
          {"emission", vec(m.emission)},
          {"emission_map", map_json(looks, m.emission_map)},
          {"opacity_map", map_json(looks, m.opacity_map)},
          {"alpha_cutoff", m.alpha_cutoff}};
}

const char* fit_name(render::FilmFit fit) {
  switch (fit) {
    case render::FilmFit::inside: return "inside";
    case render::FilmFit::horizontal: return "horizontal";
    case render::FilmFit::vertical: return "vertical";
  }
  return "inside";
}

json scene_json(const PlannedShot& plan, const render::MaterialLibrary& looks, const render::MeshTopology& topology,
                int level, const std::string& mesh_file) {
  const render::SceneDescription scene = plan.scene();
  const render::RenderPreset& p = plan.preset;
  const render::Camera camera = scene.camera();
  const render::Lens& lens = camera.lens();
  const Imath::V2f tan_half = lens.tan_half_fov(p.width, p.height);
  json lights = json::array();
  for (const render::RectLight& l : scene.rect_lights())
    lights.push_back({{"center", vec(l.point(0.5f, 0.5f))},
                      {"edge_u", vec(l.edge_u)},
                      {"edge_v", vec(l.edge_v)},
                      {"normal", vec(l.normal())},
                      {"radiance", vec(l.radiance)}});
  json materials = json::object();
  for (const std::string& name : topology.material_names) materials[name] = material_json(looks, looks.find(name));
  return {{"format", "mien frame export"},
          {"format_version", 1},
          {"comment",
           "World space in metres (the character's unit), +Y up; colours and radiance in ACEScg linear. "
           "Area lights are one-sided rectangles of constant radiance facing 'normal' (edge_u x edge_v). "
           "The environment's radiance is bottom + (top - bottom) * (d.y + 1) / 2 for a direction d. "
           "image_width_mm is the part of the film back the image's width spans (film_fit applied)."},
          {"shot", plan.shot},
          {"mesh", mesh_file},
          {"subdiv_level", level},
          {"render",
           {{"width", p.width},
            {"height", p.height},
            {"samples_per_pixel", p.samples_per_pixel},
            {"max_depth", p.max_depth},
            {"russian_roulette_depth", p.russian_roulette_depth},
            {"subsurface", p.subsurface}}},
          {"camera",
           {{"position", vec(camera.position())},
            {"look_at", vec(camera.look_at())},
            {"up", vec(camera.up())},
            {"focal_length_mm", lens.focal_length_mm},
            {"film_back_mm", {lens.film_back_mm.x, lens.film_back_mm.y}},
            {"film_fit", fit_name(lens.fit)},
            {"image_width_mm", 2.0f * lens.focal_length_mm * tan_half.x},
            {"f_stop", lens.f_stop},
            {"focus_distance", lens.focus_distance}}},
          {"area_lights", lights},
          {"environment", {{"top", vec(scene.environment.top)}, {"bottom", vec(scene.environment.bottom)}}},
          {"materials", materials}};
}

struct ExportOptions {
  std::string shot_dir;
  int frame = 1;
  std::string out;
};

int run_export(const ExportOptions& o) {
  if (!is_shot_dir(o.shot_dir)) throw UsageError("export " + o.shot_dir + ": not a planned shot directory (mien plan SCRIPT -o DIR makes one)");
  const PlannedShot plan(o.shot_dir);
  if (o.frame < 1 || o.frame > plan.frame_count())
    throw UsageError("--frame " + std::to_string(o.frame) + ": the shot has frames 1 to " + std::to_string(plan.frame_count()));
  // The renderer's own subdivision and looks (render/film/renderer.cpp builds the same).
  const render::MeshTopology control = render_topology(plan.character);
  const render::MaterialLibrary looks = character_looks(plan.character, plan.looks());
  const int level = render::subdiv_level_for(plan.preset, control.triangles.size());
  const render::Subdivider subdivider(control, level);
  render::RefinedFrame refined;
  subdivider.evaluate(plan.pose(o.frame), refined);
  const render::MeshTopology& topology = subdivider.refined_topology();
  const json scene = scene_json(plan, looks, topology, level, frame_name(plan.shot, o.frame, "obj"));

  const fs::path dir(o.out);
  prepare_output_dir(dir);
  ObjWriter(ObjTopology{topology.triangles, topology.triangle_material, topology.material_names, topology.uvs,
                        topology.triangle_uvs},
            refined.positions.size(), ObjWriter::Uvs::with, ObjWriter::Normals::with)
      .write(refined.positions, refined.normals, dir / frame_name(plan.shot, o.frame, "obj"),
             "mien subdivided mesh on the limit surface, metres");
  write_file_atomically(dir / frame_name(plan.shot, o.frame, "scene.json"),
                        [&](std::ofstream& out) { out << scene.dump(2) << '\n'; });
  return 0;
}

}  // namespace

Command add_export_command(CLI::App& app) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* command = app.add_subcommand(
      "export", "write one frame of a planned shot as the renderer sees it (subdivided mesh as OBJ; camera, lights, "
                "looks as JSON) for another renderer, to SHOT.####.obj and SHOT.####.scene.json");
  command->add_option("SHOT", options->shot_dir, "a planned shot directory (mien plan)")->required();
  command->add_option("--frame", options->frame, "the frame (1-based)")->required();
  command->add_option("-o,--output", options->out, "output directory")->required();
  return {command, [options] { return run_export(*options); }};
}

}  // namespace mien::cli
