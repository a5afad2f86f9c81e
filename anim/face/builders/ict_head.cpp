#include "anim/face/builders/ict_head.h"

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/read_json.h"
#include "anim/face/embedding.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mien::anim {
namespace {

constexpr float kCmToM = 0.01f;

// Jaw vertices move at least this far in the scanned jawOpen (its lower teeth move 4.1 cm, the
// upper gums not at all), so the threshold splits the mouth's parts cleanly.
constexpr float kJawMotionCm = 0.5f;

// Least-squares sphere through points: |p|^2 = 2 c.p + (r^2 - |c|^2), linear in c.
Imath::V3f sphere_centre(const std::vector<Imath::V3f>& pts) {
  double a[4][5] = {};
  for (const auto& p : pts) {
    const double row[4] = {2.0 * p.x, 2.0 * p.y, 2.0 * p.z, 1.0};
    const double rhs = p.length2();
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) a[i][j] += row[i] * row[j];
      a[i][4] += row[i] * rhs;
    }
  }
  for (int i = 0; i < 4; ++i) {  // Gauss-Jordan; the normal matrix is positive definite
    for (int k = i + 1; k < 4; ++k) {
      const double f = a[k][i] / a[i][i];
      for (int j = i; j < 5; ++j) a[k][j] -= f * a[i][j];
    }
  }
  double x[4];
  for (int i = 3; i >= 0; --i) {
    double s = a[i][4];
    for (int j = i + 1; j < 4; ++j) s -= a[i][j] * x[j];
    x[i] = s / a[i][i];
  }
  return Imath::V3f(static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2]));
}

// The hinge of a jaw that rotates about an x axis: each moved point's chord is perpendicular
// to the line from the hinge to its midpoint, (m - c).d = 0, solved for c = (y, z).
Imath::V3f hinge(const std::vector<std::pair<Imath::V3f, Imath::V3f>>& moves) {
  double syy = 0, syz = 0, szz = 0, by = 0, bz = 0;
  for (const auto& [p, d] : moves) {
    const Imath::V3f m = p + 0.5f * d;
    syy += d.y * d.y, syz += d.y * d.z, szz += d.z * d.z;
    const double rhs = m.y * d.y + m.z * d.z;
    by += d.y * rhs, bz += d.z * rhs;
  }
  const double det = syy * szz - syz * syz;
  return Imath::V3f(0.0f, static_cast<float>((by * szz - bz * syz) / det), static_cast<float>((syy * bz - syz * by) / det));
}

}  // namespace

std::vector<Imath::V2f> outer_lip_contour(const std::vector<Imath::V3f>& positions, const Landmarks68& landmarks) {
  std::vector<Imath::V2d> lip_landmarks;
  for (int i = 48; i < 60; ++i) {
    const Imath::V3f p = positions[landmarks[i]];
    lip_landmarks.emplace_back(p.x, p.y);
  }
  std::vector<Imath::V2f> outer_lip;
  const std::size_t n_lip = lip_landmarks.size();
  for (std::size_t i = 0; i < n_lip; ++i) {
    const Imath::V2d p0 = lip_landmarks[(i + n_lip - 1) % n_lip], p1 = lip_landmarks[i];
    const Imath::V2d p2 = lip_landmarks[(i + 1) % n_lip], p3 = lip_landmarks[(i + 2) % n_lip];
    for (int k = 0; k < 8; ++k) {
      const double t = k / 8.0, t2 = t * t, t3 = t2 * t;
      outer_lip.emplace_back(0.5 * (2.0 * p1 + (p2 - p0) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                                    (3.0 * p1 - p0 - 3.0 * p2 + p3) * t3));
    }
  }
  return outer_lip;
}

std::filesystem::path default_ict_asset_dir() { return data_path("anim/face/data/ict-facekit"); }

IctAsset read_ict_asset(const std::filesystem::path& dir) {
  IctAsset asset;
  asset.neutral = read_obj(dir / "generic_neutral_mesh.obj.gz");
  asset.landmarks = load_landmarks(dir / "landmarks.json", static_cast<int>(asset.neutral.positions.size()));
  const std::filesystem::path parts_file = dir / "parts.json";
  try {
    const nlohmann::json parts = read_json(parts_file);
    for (const auto& p : parts.at("parts"))
      asset.parts.push_back({p.at("name"), p.at("use"), p.at("first"), p.at("last")});
    asset.cornea_half_angle_degrees = parts.at("eyes").at("cornea_half_angle_degrees").get<float>();
  } catch (const nlohmann::json::exception& e) {
    throw InputError(parts_file.string(), 0, e.what());
  }
  const std::filesystem::path shapes_file = dir / "expressions.tsv.gz";
  std::istringstream lines(read_maybe_gzip(shapes_file));
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (line.empty() || line[0] == '#' || line.starts_with("shape\t")) continue;
    std::istringstream f(line);
    std::string name;
    int vertex = -1;
    Imath::V3f d;
    if (!(std::getline(f, name, '\t') >> vertex >> d.x >> d.y >> d.z) || vertex < 0 ||
        vertex >= static_cast<int>(asset.neutral.positions.size()))
      throw InputError(shapes_file.string(), number, "expected: shape, vertex, dx, dy, dz");
    asset.shapes[name].emplace_back(vertex, d);
  }
  return asset;
}

std::vector<Imath::V3f> IctCharacter::shape(const IctAsset& asset, const std::string& name) const {
  std::vector<Imath::V3f> d(character.positions.size(), Imath::V3f(0.0f));
  for (const auto& [v, offset] : asset.shapes.at(name))
    if (vertex_of_obj[v] >= 0) d[vertex_of_obj[v]] = offset * kCmToM;
  return d;
}

IctCharacter build_ict_character(const IctAsset& asset, const KeypointLayout& layout,
                                 std::vector<std::string>* skipped_keypoints) {
  IctCharacter out;
  Character& c = out.character;
  const ObjMesh& obj = asset.neutral;
  const int n_obj = static_cast<int>(obj.positions.size());
  std::vector<const IctAsset::Part*> part_of(n_obj, nullptr);
  for (const auto& p : asset.parts)
    for (int v = p.first; v <= p.last && v < n_obj; ++v) part_of[v] = &p;
  for (int v = 0; v < n_obj; ++v)
    if (!part_of[v]) throw InputError("parts.json", 0, "OBJ vertex " + std::to_string(v) + " is in no part");
  const auto at = [&](int obj_vertex) { return out.vertex_of_obj[obj_vertex]; };
  std::map<std::string, int> material_index;
  const auto material = [&](const std::string& name) {
    auto [it, fresh] = material_index.try_emplace(name, static_cast<int>(c.materials.size()));
    if (fresh) c.materials.push_back(name);
    return it->second;
  };
  c.dffd_plane = DffdPlane::cylinder;
  c.source = "ICT-FaceKit generic_neutral_mesh.obj (USC ICT Vision and Graphics Lab, MIT; anim/face/data/ict-facekit)";

  // Scan-measured facts used to split the parts: what the jaw carries, where the lids are.
  std::vector<Imath::V3f> jaw_open(n_obj, Imath::V3f(0.0f));
  for (const auto& [v, d] : asset.shapes.at("jawOpen")) jaw_open[v] = d;

  // Lips: face-part polygons inside the outer lip contour seen from the front. The contour is
  // the closed Catmull-Rom curve through landmarks 48-59, so the border follows the lips' curve
  // instead of twelve straight chords that would cut the vermilion into steps.
  const std::vector<Imath::V2f> outer_lip = outer_lip_contour(obj.positions, asset.landmarks);
  std::vector<Imath::V3f> lower_teeth;
  for (int v = 0; v < n_obj; ++v)
    if (part_of[v]->use == "teeth" && jaw_open[v].length() > kJawMotionCm) lower_teeth.push_back(obj.positions[v]);
  // The eyes. Each eyeball is two shells: the outer one (the kit's "sclera") is a sphere with
  // the corneal dome bulging from its front; the inner one (the kit's "iris") is the iris and
  // pupil in front of a sphere the outer shell hides. Seen from the outer shell's centre, the
  // cornea is the cap of parts.json's half angle about the axis through the inner shell's
  // mean (its front is denser); its polygons become the refracting cornea, the rest of the
  // outer shell the sclera. On the inner shell, the iris ends at the same angle (the limbus)
  // and the pupil is the middle third of the iris's radius (a 4 mm pupil in a 12 mm iris).
  struct Eye {
    Imath::V3f centre, axis;  // the outer shell's least-squares centre; unit, through the iris
    float cos_from_axis(const Imath::V3f& p) const { return (p - centre).normalized().dot(axis); }
  };
  const float sin_limbus = std::sin(asset.cornea_half_angle_degrees * 3.14159265f / 180.0f);
  const float cos_limbus = std::sqrt(1.0f - sin_limbus * sin_limbus);
  const float cos_pupil = std::sqrt(1.0f - sin_limbus * sin_limbus / 9.0f);
  std::map<std::string, Eye> eye_of_side;  // by the parts' name suffix, "_left" / "_right"
  for (const auto& p : asset.parts)
    if (p.use == "iris") {
      const std::string side = p.name.substr(p.name.find('_'));
      std::vector<Imath::V3f> outer;
      for (const auto& q : asset.parts)
        if (q.use == "sclera" && q.name.ends_with(side))
          outer.insert(outer.end(), obj.positions.begin() + q.first, obj.positions.begin() + q.last + 1);
      Imath::V3f mid(0.0f);
      for (int v = p.first; v <= p.last; ++v) mid += obj.positions[v] / static_cast<float>(p.last - p.first + 1);
      Eye eye;
      eye.centre = sphere_centre(outer);
      eye.axis = (mid - eye.centre).normalized();
      eye_of_side[side] = eye;
    }

  // Each polygon's material, or "skip"; a vertex is kept when a kept polygon uses it.
  std::vector<std::string> face_use(obj.faces.size());
  for (std::size_t f = 0; f < obj.faces.size(); ++f) {
    const auto& face = obj.faces[f];
    const IctAsset::Part* part = part_of[face[0]];
    Imath::V3f centre(0.0f), motion(0.0f);
    for (int v : face) centre += obj.positions[v] / static_cast<float>(face.size());
    for (int v : face) motion += jaw_open[v] / static_cast<float>(face.size());
    std::string use = part->use;
    if (part->name == "face" && inside_polygon(outer_lip, Imath::V2f(centre.x, centre.y))) use = "lips";
    if (use == "iris" || use == "sclera") {
      const Eye& eye = eye_of_side.at(part->name.substr(part->name.find('_')));
      const float c = eye.cos_from_axis(centre);
      if (use == "sclera" && c > cos_limbus) use = "cornea";
      if (use == "iris") use = c > cos_pupil ? "pupil" : c > cos_limbus ? "iris" : "sclera";
    }
    if (use == "gums" && motion.length() > kJawMotionCm) {
      // The tongue lies inside the lower arch, away from the teeth the lower gums hold.
      float nearest = 1e30f;
      for (const auto& t : lower_teeth) nearest = std::min(nearest, (t - centre).length2());
      if (nearest > 0.5f * 0.5f) use = "tongue";
    }
    if (std::any_of(face.begin(), face.end(), [&](int v) { return part_of[v]->use == "skip"; })) use = "skip";
    face_use[f] = use;
  }
  out.vertex_of_obj.assign(n_obj, -1);
  for (std::size_t f = 0; f < obj.faces.size(); ++f)
    if (face_use[f] != "skip")
      for (int v : obj.faces[f]) out.vertex_of_obj[v] = 0;
  for (int v = 0; v < n_obj; ++v) {
    if (out.vertex_of_obj[v] < 0) continue;
    out.vertex_of_obj[v] = static_cast<int>(c.positions.size());
    c.positions.push_back(obj.positions[v] * kCmToM);
    const std::string& use = part_of[v]->use;
    // The lash cards ride on the lids: DFFD carries them as it carries the lid skin they grow
    // from (their roots sit on the lid margin, their tips in front of it, over the same lid).
    c.deformable.push_back(use == "skin" || use == "mouth" || use == "lashes");
  }
  // The kit's texture coordinates, face-varying as modelled (its seams split them), in glTF's
  // convention (t down from the image's top: t = 1 - v). Each UDIM tile holds one part: the
  // face in u 0-1, the back of the head 1-2, gums and tongue 2-3, teeth 3-4; the eyeballs
  // reuse 0-1.
  std::vector<int> uv_of_obj(obj.uvs.size(), -1);
  const auto uv_at = [&](int obj_uv) {
    int& uv = uv_of_obj[static_cast<std::size_t>(obj_uv)];
    if (uv < 0) {
      uv = static_cast<int>(c.uvs.size());
      c.uvs.emplace_back(obj.uvs[obj_uv].x, 1.0f - obj.uvs[obj_uv].y);
    }
    return uv;
  };
  for (std::size_t f = 0; f < obj.faces.size(); ++f) {
    if (face_use[f] == "skip") continue;
    const auto& face = obj.faces[f];
    const auto& face_uv = obj.face_uvs[f];
    if (face_uv.empty()) throw InputError("generic_neutral_mesh.obj", 0, "face " + std::to_string(f) + " has no texture coordinates");
    const int m = material(face_use[f]);
    c.polygon_sizes.push_back(static_cast<int>(face.size()));
    for (std::size_t k = 1; k + 1 < face.size(); ++k) {
      c.triangles.push_back({at(face[0]), at(face[k]), at(face[k + 1])});
      c.triangle_uvs.push_back({uv_at(face_uv[0]), uv_at(face_uv[k]), uv_at(face_uv[k + 1])});
      c.triangle_material.push_back(m);
    }
  }

  // The jaw: what the scanned jawOpen carries of the gums, tongue and teeth.
  std::vector<std::pair<Imath::V3f, Imath::V3f>> jaw_moves;
  for (int v = 0; v < n_obj; ++v) {
    const std::string& use = part_of[v]->use;
    if ((use == "gums" || use == "teeth") && at(v) >= 0 && jaw_open[v].length() > kJawMotionCm) {
      c.vertex_sets["jaw"].push_back(at(v));
      if (use == "teeth") jaw_moves.emplace_back(obj.positions[v] * kCmToM, jaw_open[v] * kCmToM);
    }
  }
  c.pivots["jaw"] = hinge(jaw_moves);
  // The tongue: every vertex of the tongue's polygons (their material, split from the kit's
  // gums part above), the edge it shares with the floor of the mouth included.
  std::vector<bool> in_tongue(c.positions.size(), false);
  for (std::size_t f = 0; f < obj.faces.size(); ++f)
    if (face_use[f] == "tongue")
      for (int v : obj.faces[f]) in_tongue[static_cast<std::size_t>(at(v))] = true;
  for (std::size_t v = 0; v < in_tongue.size(); ++v)
    if (in_tongue[v]) c.vertex_sets["tongue"].push_back(static_cast<int>(v));
  for (const char* side : {"l", "r"}) {
    const std::string s(side), part_side = s == "l" ? "_left" : "_right";
    std::vector<Imath::V3f> sclera;
    for (const auto& p : asset.parts)
      if ((p.use == "sclera" || p.use == "iris") && p.name.ends_with(part_side))
        for (int v = p.first; v <= p.last; ++v) {
          if (at(v) >= 0) c.vertex_sets["eyeball_" + s].push_back(at(v));
          if (p.use == "sclera") sclera.push_back(obj.positions[v] * kCmToM);
        }
    const Imath::V3f centre = sphere_centre(sclera);
    c.pivots["eye_" + s] = centre;
    // Lids: the skin the scanned blink moves (upper) and the skin under the eye the scanned
    // lid tightener lifts (lower), split at the eyeball's centre height.
    const std::string kit_side = s == "l" ? "_L" : "_R";
    for (const auto& [v, d] : asset.shapes.at("eyeBlink" + kit_side))
      if (at(v) >= 0 && part_of[v]->use == "skin" && d.length() > 0.1f && obj.positions[v].y * kCmToM > centre.y)
        c.vertex_sets["lid_upper_" + s].push_back(at(v));
    for (const auto& [v, d] : asset.shapes.at("eyeSquint" + kit_side))
      if (at(v) >= 0 && part_of[v]->use == "skin" && d.y > 0.05f && obj.positions[v].y * kCmToM < centre.y)
        c.vertex_sets["lid_lower_" + s].push_back(at(v));
  }

  // Keypoints and regions from the landmarks over all the skin, as `mien rig` binds a user's head
  // (not on the lashes, which stand in front of the lids the keypoints belong to).
  for (int i = 0; i < 68; ++i) out.landmarks[i] = at(asset.landmarks[i]);
  std::vector<bool> skin = c.deformable;
  for (int v = 0; v < n_obj; ++v)
    if (at(v) >= 0 && part_of[v]->use == "lashes") skin[static_cast<std::size_t>(at(v))] = false;
  bind_from_landmarks(c, out.landmarks, skin, layout, c.source, skipped_keypoints);
  validate_character(c, c.source);
  return out;
}

}  // namespace mien::anim
