#include "render/scene/scene_description.h"

#include <cmath>
#include <string>
#include <nlohmann/json.hpp>

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/read_json.h"

namespace mien::render {

namespace {
Imath::V3f v3(const nlohmann::json& j) {
  return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()};
}
}  // namespace

std::filesystem::path SceneDescription::default_path() {
  return data_path("scenes/portrait.scene.json");
}

SceneDescription SceneDescription::load(const std::filesystem::path& file) {
  const std::string name = file.string();
  const nlohmann::json j = read_json(file, "scene file");
  SceneDescription s;
  std::vector<std::string> light_names;  // for the messages: "area_light" or "area_lights[i]"
  try {
    const std::string space = j.value("space", "world");
    if (space != "world" && space != "subject") throw InputError(name, 0, "\"space\" must be \"world\" or \"subject\"");
    s.subject_space = space == "subject";
    const auto& cam = j.at("camera");
    s.camera_position = v3(cam.at("position"));
    s.camera_look_at = v3(cam.at("look_at"));
    if (cam.contains("up")) s.camera_up = v3(cam.at("up"));
    if (cam.contains("fov_y_degrees") && cam.contains("focal_length_mm"))
      throw InputError(name, 0, "camera: give focal_length_mm or fov_y_degrees, not both");
    if (cam.contains("fov_y_degrees")) {
      const float fov = cam.at("fov_y_degrees").get<float>();
      if (!(fov > 1.0f && fov < 170.0f)) throw InputError(name, 0, "camera.fov_y_degrees must be in (1, 170)");
      s.lens = Lens::vertical_fov(fov);
    } else if (cam.contains("focal_length_mm")) {
      s.lens = Lens{};
      s.lens.focal_length_mm = cam.at("focal_length_mm").get<float>();
      if (cam.contains("film_back_mm"))
        s.lens.film_back_mm = {cam["film_back_mm"].at(0).get<float>(), cam["film_back_mm"].at(1).get<float>()};
      const std::string fit = cam.value("film_fit", "inside");
      if (fit == "inside") s.lens.fit = FilmFit::inside;
      else if (fit == "horizontal") s.lens.fit = FilmFit::horizontal;
      else if (fit == "vertical") s.lens.fit = FilmFit::vertical;
      else throw InputError(name, 0, "camera.film_fit must be \"inside\", \"horizontal\" or \"vertical\"");
    }
    s.lens.f_stop = cam.value("f_stop", 0.0f);
    if (cam.contains("focus_distance")) s.focus_distance = cam.at("focus_distance").get<float>();
    s.pixel_filter_width = cam.value("pixel_filter_width", s.pixel_filter_width);
    s.shutter_degrees = cam.value("shutter_degrees", s.shutter_degrees);
    const bool many = j.contains("area_lights");
    // The lights are referred to in place, not copied, so that a type error names its data path
    // in the file ("/area_lights/1/radiance").
    std::vector<const nlohmann::json*> lights;
    if (!many) lights.push_back(&j.at("area_light"));
    else if (j["area_lights"].is_array())
      for (const auto& light : j["area_lights"]) lights.push_back(&light);
    if (lights.empty()) throw InputError(name, 0, "\"area_lights\" must be a non-empty array");
    s.lights.clear();
    for (std::size_t i = 0; i < lights.size(); ++i) {
      const auto& light = *lights[i];
      AreaLight l;
      l.center = v3(light.at("center"));
      l.look_at = v3(light.at("look_at"));
      l.width = light.at("size").at(0).get<float>();
      l.height = light.at("size").at(1).get<float>();
      l.radiance = v3(light.at("radiance"));
      s.lights.push_back(l);
      light_names.push_back(many ? "area_lights[" + std::to_string(i) + "]" : std::string("area_light"));
    }
    if (j.contains("environment")) {
      s.environment.top = v3(j["environment"].at("top"));
      s.environment.bottom = v3(j["environment"].at("bottom"));
    }
  } catch (const nlohmann::json::exception& e) {  // a missing key or a wrong type: its data path
    throw InputError(name, 0, e.what());
  }
  const auto fail = [&](const std::string& what) { throw InputError(name, 0, what); };
  // Bounds that keep the rays finite; a 1 mm lens or a 1 m film back is already absurd.
  if (!(s.lens.focal_length_mm >= 1.0f && s.lens.focal_length_mm <= 10000.0f))
    fail("camera.focal_length_mm must be in [1, 10000]");
  if (!(s.lens.film_back_mm.x >= 1.0f && s.lens.film_back_mm.x <= 1000.0f && s.lens.film_back_mm.y >= 1.0f &&
        s.lens.film_back_mm.y <= 1000.0f))
    fail("camera.film_back_mm must be two sizes in [1, 1000]");
  if (!(s.lens.f_stop == 0.0f || (s.lens.f_stop >= 0.5f && s.lens.f_stop <= 1000.0f)))
    fail("camera.f_stop must be 0 (a pinhole) or in [0.5, 1000]");
  if (s.focus_distance && !(*s.focus_distance > 0.0f && std::isfinite(*s.focus_distance)))
    fail("camera.focus_distance must be finite and > 0");
  // Under a pixel the window's main lobe is narrower than the sampler's strata; past 8 pixels it
  // blurs more than any lens the scene files describe.
  if (!(s.pixel_filter_width >= 1.0f && s.pixel_filter_width <= 8.0f))
    fail("camera.pixel_filter_width must be in [1, 8] pixels");
  // Past 360 the exposures of neighbouring frames would overlap.
  if (!(s.shutter_degrees >= 0.0f && s.shutter_degrees <= 360.0f)) fail("camera.shutter_degrees must be in [0, 360]");
  const Imath::V3f view = s.camera_look_at - s.camera_position;
  if (!(view.length() > 0.0f)) fail("camera.position equals camera.look_at");
  if (!(view.normalized().cross(s.camera_up).length() > 1e-4f))
    fail("camera.up is zero or parallel to the view direction");
  const auto non_negative = [](const Imath::V3f& c) {
    return c.x >= 0.0f && c.y >= 0.0f && c.z >= 0.0f && std::isfinite(c.x) &&
           std::isfinite(c.y) && std::isfinite(c.z);
  };
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const AreaLight& l = s.lights[i];
    const std::string& name = light_names[i];
    if (!((l.look_at - l.center).length() > 0.0f)) fail(name + ".center equals " + name + ".look_at");
    if (!(l.width > 0.0f && l.height > 0.0f)) fail(name + ".size must be > 0");
    if (!non_negative(l.radiance)) fail(name + ".radiance must be finite and >= 0");
  }
  if (!non_negative(s.environment.top) || !non_negative(s.environment.bottom))
    fail("environment radiance must be finite and >= 0");
  return s;
}

SceneDescription SceneDescription::fitted_to_subject(const Imath::Box3f& b) const {
  if (!subject_space || b.isEmpty()) return *this;
  SceneDescription w = *this;
  const Imath::V3f c = b.center();
  const float r = std::max(0.5f * b.size().length(), 1e-6f);
  auto map = [&](const Imath::V3f& p) { return c + p * r; };
  w.camera_position = map(camera_position);
  w.camera_look_at = map(camera_look_at);
  if (focus_distance) w.focus_distance = *focus_distance * r;
  for (AreaLight& l : w.lights) {
    l.center = map(l.center);
    l.look_at = map(l.look_at);
    l.width *= r;
    l.height *= r;
  }
  w.subject_space = false;
  return w;
}

SceneDescription SceneDescription::focused_on(std::span<const Imath::V3f> points) const {
  SceneDescription f = *this;
  if (focus_distance) return f;
  const Camera c = camera();
  for (const Imath::V3f& p : points) {
    const float d = c.depth_of(p);
    if (d > 0.0f && (!f.focus_distance || d < *f.focus_distance)) f.focus_distance = d;
  }
  return f;
}

}  // namespace mien::render
