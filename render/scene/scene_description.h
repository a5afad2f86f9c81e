#pragma once
// Camera + lighting description read from scenes/*.scene.json.
//
// Coordinates are in "subject space" when the file says "space": "subject": the subject's
// rest-pose bounding box is centred at the origin and scaled so its half-diagonal is 1.
// fitted_to_subject() maps such a description into world space; "space": "world" files are used
// as they are.
#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "render/scene/backdrop.h"
#include "render/scene/camera.h"
#include "render/scene/light.h"

namespace mien::render {

struct SceneDescription {
  bool subject_space = false;
  Imath::V3f camera_position{0.0f, 0.0f, 3.0f};
  Imath::V3f camera_look_at{0.0f};
  Imath::V3f camera_up{0.0f, 1.0f, 0.0f};
  // "focal_length_mm", "film_back_mm", "film_fit", "f_stop" in the file, or the earlier
  // "fov_y_degrees" (Lens::vertical_fov). The lens's focus_distance is set by camera().
  Lens lens = Lens::vertical_fov(30.0f);
  // "focus_distance" in the file (scene units, scaled with the subject); absent: focused_on()
  // sets it (mien: the nearer eye), else the distance to look_at.
  std::optional<float> focus_distance;
  // "pixel_filter_width" in the file: the Blackman-Harris reconstruction filter's width in
  // pixels (render/integrator/pixel_filter.h).
  float pixel_filter_width = kDefaultPixelFilterWidth;
  // "shutter_degrees" in the file: the shutter's opening as a film camera's rotary shutter
  // angle, 360 = the whole frame interval, centred on the frame; 0 = no motion blur. 180 is the
  // film convention (a 1/48 s exposure at 24 fps) that audiences read as natural motion.
  float shutter_degrees = 180.0f;

  // One rectangle per light (a studio rig: key, fill, rim), each facing its look_at.
  struct AreaLight {
    Imath::V3f center{0.0f, 2.0f, 2.0f};
    Imath::V3f look_at{0.0f};
    float width = 1.0f, height = 1.0f;  // scaled with the subject
    Imath::V3f radiance{5.0f};          // ACEScg linear, not scaled
  };
  std::vector<AreaLight> lights{AreaLight{}};
  // "environment": {"top", "bottom"} (a gradient), or {"studio": {...}} (StudioEnvironment) or
  // {"map": FILE} (a lat-long image, FILE relative to the scene file; "color_space" overrides
  // the file's, read_environment_map), each with
  // "rotation_degrees" about +Y and "intensity"; the studio and the map are importance-sampled,
  // and then "area_lights" may be empty (docs/render.md, "Environment light").
  Environment environment;
  std::string environment_map_file;  // the "map" as written in the file; empty: none
  // "backdrop": {"floor_y", "wall_z", "radius", "top_y", "front_z", "center_x", "width",
  // "cove_segments", "material"} (each optional, Backdrop's defaults; lengths scaled with the
  // subject): a seamless backdrop mesh in the scene (render/scene/backdrop.h). Absent: none.
  std::optional<Backdrop> backdrop;

  // Lights come from "area_lights" (an array) or "area_light" (one object); at least one.
  // Throws InputError (base/input_error.h) naming the file, and the line of a JSON syntax error,
  // on read/format errors and on a degenerate camera or light (zero or negative light size,
  // negative radiance, position == look_at, up parallel to the view direction), which would
  // otherwise turn into NaN rays.
  static SceneDescription load(const std::filesystem::path& file);
  // scenes/portrait.scene.json under the data dir.
  static std::filesystem::path default_path();

  // Maps subject-space coordinates to world space for a subject with these rest-pose bounds.
  // No-op for world-space descriptions. Returns the world-space description.
  SceneDescription fitted_to_subject(const Imath::Box3f& rest_bounds) const;

  // Focused at the smallest view-axis depth of `points` (the character's eyes: a portrait is
  // focused on the nearer eye) unless the file gave a focus distance; points behind the
  // camera are ignored.
  SceneDescription focused_on(std::span<const Imath::V3f> points) const;

  Camera camera() const {
    Lens l = lens;
    l.focus_distance = focus_distance.value_or((camera_look_at - camera_position).length());
    return {camera_position, camera_look_at, camera_up, l};
  }
  std::vector<RectLight> rect_lights() const {
    std::vector<RectLight> out;
    for (const AreaLight& l : lights)
      out.push_back(RectLight::facing(l.center, l.look_at, l.width, l.height, l.radiance));
    return out;
  }
};

}  // namespace mien::render
