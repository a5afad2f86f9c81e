#include "render/scene/scene_description.h"

#include <cmath>
#include <numbers>
#include <string>
#include <nlohmann/json.hpp>

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/read_json.h"
#include "render/color/color.h"
#include "render/subdiv/mesh.h"

namespace mien::render {

namespace {
Imath::V3f v3(const nlohmann::json& j) {
  return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()};
}

bool non_negative(const Imath::V3f& c) {
  return c.x >= 0.0f && c.y >= 0.0f && c.z >= 0.0f && std::isfinite(c.x) && std::isfinite(c.y) &&
         std::isfinite(c.z);
}

// The studio of an "environment": {"studio": ...} object; throws InputError naming `file`.
StudioEnvironment studio_from(const nlohmann::json& j, const std::string& file) {
  StudioEnvironment st;
  const auto fail = [&](const std::string& what) { throw InputError(file, 0, "environment.studio: " + what); };
  if (j.contains("resolution")) {
    st.width = j["resolution"].at(0).get<int>();
    st.height = j["resolution"].at(1).get<int>();
  }
  // Up to 8k × 4k: the largest map a studio needs and about 400 MB of distribution at most.
  if (!(st.height >= 2 && st.height <= 4096 && st.width == 2 * st.height))
    fail("resolution must be [2h, h] with h in [2, 4096]");
  if (j.contains("ceiling")) st.ceiling = v3(j["ceiling"]);
  if (j.contains("horizon")) st.horizon = v3(j["horizon"]);
  if (j.contains("floor")) st.floor = v3(j["floor"]);
  if (!non_negative(st.ceiling) || !non_negative(st.horizon) || !non_negative(st.floor))
    fail("ceiling, horizon and floor must be finite and >= 0");
  if (j.contains("softboxes"))
    for (const auto& b : j["softboxes"]) {
      StudioEnvironment::Softbox s;
      s.azimuth_degrees = b.at("azimuth_degrees").get<float>();
      s.elevation_degrees = b.at("elevation_degrees").get<float>();
      s.width_degrees = b.at("size_degrees").at(0).get<float>();
      s.height_degrees = b.at("size_degrees").at(1).get<float>();
      s.radiance = v3(b.at("radiance"));
      if (!(std::abs(s.azimuth_degrees) <= 360.0f && std::abs(s.elevation_degrees) <= 90.0f))
        fail("a softbox's azimuth_degrees must be in [-360, 360] and elevation_degrees in [-90, 90]");
      if (!(s.width_degrees > 0.0f && s.width_degrees <= 360.0f && s.height_degrees > 0.0f && s.height_degrees <= 180.0f))
        fail("a softbox's size_degrees must be in (0, 360] x (0, 180]");
      if (!non_negative(s.radiance)) fail("a softbox's radiance must be finite and >= 0");
      st.softboxes.push_back(s);
    }
  if (j.contains("glows"))
    for (const auto& g : j["glows"]) {
      StudioEnvironment::Glow w;
      w.azimuth_degrees = g.at("azimuth_degrees").get<float>();
      w.elevation_degrees = g.at("elevation_degrees").get<float>();
      w.radius_degrees = g.at("radius_degrees").get<float>();
      w.radiance = v3(g.at("radiance"));
      if (!(std::abs(w.azimuth_degrees) <= 360.0f && std::abs(w.elevation_degrees) <= 90.0f))
        fail("a glow's azimuth_degrees must be in [-360, 360] and elevation_degrees in [-90, 90]");
      if (!(w.radius_degrees > 0.0f && w.radius_degrees <= 180.0f)) fail("a glow's radius_degrees must be in (0, 180]");
      if (!non_negative(w.radiance)) fail("a glow's radiance must be finite and >= 0");
      st.glows.push_back(w);
    }
  return st;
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
    if (j.contains("environment")) {
      const auto& env = j["environment"];
      const float rotation = env.value("rotation_degrees", 0.0f), intensity = env.value("intensity", 1.0f);
      if (!std::isfinite(rotation)) throw InputError(name, 0, "environment.rotation_degrees must be finite");
      if (!(intensity >= 0.0f && std::isfinite(intensity)))
        throw InputError(name, 0, "environment.intensity must be finite and >= 0");
      const float radians = rotation * std::numbers::pi_v<float> / 180.0f;
      if (env.contains("studio") && env.contains("map"))
        throw InputError(name, 0, "environment: give \"studio\" or \"map\", not both");
      if (env.contains("studio")) {
        s.environment.map = std::make_shared<const EnvironmentMap>(studio_from(env["studio"], name).rasterised(radians, intensity));
      } else if (env.contains("map")) {
        // Relative to the scene file, so a scene and its map travel together.
        s.environment_map_file = env["map"].get<std::string>();
        const std::filesystem::path map = file.parent_path() / s.environment_map_file;
        try {
          s.environment.map = std::make_shared<const EnvironmentMap>(
              read_environment_map(map, ColorConfig(ColorConfig::default_path()), env.value("color_space", ""),
                                   radians, intensity));
        } catch (const std::runtime_error& e) {
          throw InputError(name, 0, e.what());
        }
      } else {
        s.environment.top = v3(env.at("top"));
        s.environment.bottom = v3(env.at("bottom"));
      }
    }
    if (j.contains("backdrop")) {
      const auto& b = j["backdrop"];
      Backdrop d;
      d.floor_y = b.value("floor_y", d.floor_y);
      d.wall_z = b.value("wall_z", d.wall_z);
      d.radius = b.value("radius", d.radius);
      d.top_y = b.value("top_y", d.top_y);
      d.front_z = b.value("front_z", d.front_z);
      d.center_x = b.value("center_x", d.center_x);
      d.width = b.value("width", d.width);
      d.cove_segments = b.value("cove_segments", d.cove_segments);
      d.material = b.value("material", d.material);
      const auto finite = [](float x) { return std::isfinite(x) && std::abs(x) <= kMaxCoordinate; };
      if (!(finite(d.floor_y) && finite(d.wall_z) && finite(d.top_y) && finite(d.front_z) && finite(d.center_x)))
        throw InputError(name, 0, "backdrop: floor_y, wall_z, top_y, front_z and center_x must be finite");
      if (!(d.radius > 0.0f && d.width > 0.0f && finite(d.width)))
        throw InputError(name, 0, "backdrop: radius and width must be > 0");
      if (!(d.front_z > d.wall_z + d.radius && d.top_y > d.floor_y + d.radius))
        throw InputError(name, 0, "backdrop: front_z must exceed wall_z + radius and top_y floor_y + radius");
      // One row is a chamfer; past 256 the rows are far below any pixel.
      if (!(d.cove_segments >= 1 && d.cove_segments <= 256)) throw InputError(name, 0, "backdrop.cove_segments must be in [1, 256]");
      if (d.material.empty()) throw InputError(name, 0, "backdrop.material must name a material");
      s.backdrop = d;
    }
    // An importance-sampled environment lights a scene by itself; a gradient does not.
    if (lights.empty() && !(many && s.environment.sampled()))
      throw InputError(name, 0, "\"area_lights\" must be a non-empty array (or empty with a studio or map environment)");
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
  if (backdrop) {
    Backdrop& d = *w.backdrop;
    d.floor_y = c.y + backdrop->floor_y * r;
    d.top_y = c.y + backdrop->top_y * r;
    d.wall_z = c.z + backdrop->wall_z * r;
    d.front_z = c.z + backdrop->front_z * r;
    d.center_x = c.x + backdrop->center_x * r;
    d.radius = backdrop->radius * r;
    d.width = backdrop->width * r;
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
