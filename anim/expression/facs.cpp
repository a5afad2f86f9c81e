#include "anim/expression/facs.h"

#include "base/input_error.h"
#include "base/data_path.h"
#include "base/read_json.h"
#include "anim/expression/keypoint_motion.h"

#include <nlohmann/json.hpp>

#include <algorithm>

namespace mien::anim {

const std::vector<FacsActionUnit>& kit_facs_table() {
  static const std::vector<FacsActionUnit> table = {
      {"AU1", {"browInnerUp_L", "browInnerUp_R"}},   {"AU2", {"browOuterUp_L", "browOuterUp_R"}},
      {"AU4", {"browDown_L", "browDown_R"}},         {"AU5", {"eyeWide_L", "eyeWide_R"}},
      {"AU6", {"cheekSquint_L", "cheekSquint_R"}},   {"AU7", {"eyeSquint_L", "eyeSquint_R"}},
      {"AU9", {"noseSneer_L", "noseSneer_R"}},       {"AU10", {"mouthShrugUpper"}},
      {"AU11", {"mouthUpperUp_L", "mouthUpperUp_R"}}, {"AU12", {"mouthSmile_L", "mouthSmile_R"}},
      {"AU14", {"mouthDimple_L", "mouthDimple_R"}},  {"AU15", {"mouthFrown_L", "mouthFrown_R"}},
      {"AU16", {"mouthLowerDown_L", "mouthLowerDown_R"}}, {"AU17", {"mouthShrugLower"}},
      {"AU18", {"mouthPucker"}},                     {"AU20", {"mouthStretch_L", "mouthStretch_R"}},
      {"AU22", {"mouthFunnel"}},                     {"AU24", {"mouthPress_L", "mouthPress_R"}},
      {"AU27", {"jawOpen"}},                         {"AU28", {"mouthRollLower", "mouthRollUpper"}},
      {"AU29", {"jawForward"}},                      {"AU45", {"eyeBlink_L", "eyeBlink_R"}}};
  return table;
}

double face_scale(const KeypointPositions& k) {
  const Imath::V3f l = k.at(name(Keypoint::eye_corner_l_out)), r = k.at(name(Keypoint::eye_corner_r_out));
  return (l - r).length();
}

FacsFields FacsFields::load(const std::filesystem::path& file) {
  const nlohmann::json j = read_json(file);
  FacsFields f;
  try {
    for (const auto& [au, unit] : j.at("action_units").items())
      for (const auto& [name, d] : unit.at("keypoints").items())
        f.fields_[au][name] = Imath::V3f(d.at(0).get<float>(), d.at(1).get<float>(), d.at(2).get<float>());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), 0, std::string("FACS fields: ") + e.what());
  }
  return f;
}

Emfacs Emfacs::load(const std::filesystem::path& file) {
  const nlohmann::json j = read_json(file);
  Emfacs e;
  try {
    for (const auto& [emotion, units] : j.at("emotions").items()) {
      const auto which = emotion_from_name(emotion);
      if (!which) throw InputError(file.string(), 0, "unknown emotion \"" + emotion + "\"");
      for (const auto& [au, entry] : units.items()) e.table_[static_cast<std::size_t>(*which)][au] = entry.at("value").get<double>();
    }
  } catch (const nlohmann::json::exception& ex) {
    throw InputError(file.string(), 0, std::string("EMFACS table: ") + ex.what());
  }
  return e;
}

CalibratedGains calibrate_gains(const FacsFields& fields, const NeutralFace& face) {
  const double scale = face_scale(face.keypoints);
  const auto at = [&](const char* unit, const std::string& k) {
    const auto& f = fields.field(unit);
    const auto it = f.find(k);
    return it == f.end() ? Imath::V3f(0.0f) : it->second * static_cast<float>(scale);
  };
  const auto brow_rise = [&](Keypoint k) { return at("AU1", name(k)).y + at("AU2", name(k)).y; };
  CalibratedGains g{};
  // Eq. 14 moves the brow's inner end (眉心); the mid and outer brow rise by the shares the
  // scanned AU1+AU2 gives them, both sides together.
  double inner_rise = 0, mid_rise = 0, outer_rise = 0;
  for (const FaceSide& side : kFaceSides) {
    inner_rise += brow_rise(side.brow_inner);
    mid_rise += brow_rise(side.brow_mid);
    outer_rise += brow_rise(side.brow_outer);
  }
  g.brow_mid_share = mid_rise / inner_rise;
  g.brow_outer_share = outer_rise / inner_rise;
  double corner_y = 0, corner_x = 0, raise_num = 0, raise_den = 0, close_x = 0;
  for (const FaceSide& side : kFaceSides) {
    const Imath::V3f corner = at("AU12", name(side.mouth_corner));
    corner_y += 0.5 * corner.y;
    corner_x += 0.5 * std::abs(corner.x);
    const double hb = side.left ? face.measures.brow_width_l : face.measures.brow_width_r;
    // Eq. 14: the inner brow rises by g*hb, the mid and outer by their shares of that.
    const double share[3] = {1.0, g.brow_mid_share, g.brow_outer_share};
    const Keypoint points[3] = {side.brow_inner, side.brow_mid, side.brow_outer};
    for (int i = 0; i < 3; ++i) {
      raise_num += share[i] * hb * brow_rise(points[i]);
      raise_den += share[i] * hb * share[i] * hb;
    }
    close_x += 0.5 * std::abs(at("AU4", name(side.brow_inner)).x) / hb;
  }
  g.mouth_curve_gain = corner_y / face.measures.H;
  g.mouth_corner_widen = corner_x / corner_y;
  g.brow_raise_gain = raise_num / raise_den;
  g.brow_close_gain = close_x;
  return g;
}

FacialActions FacialActions::load_default() {
  return {FacsFields::load(data_path("anim/expression/data/facs_fields.json")),
          Emfacs::load(data_path("anim/expression/data/emfacs.json"))};
}

FacialActionRig::FacialActionRig(const FacialActions& actions, const NeutralFace& face, const ExpressionRig& rig) {
  const std::vector<FacsActionUnit>& table = kit_facs_table();
  const auto place = [&](const std::string& unit) -> std::size_t {
    for (std::size_t u = 0; u < table.size(); ++u)
      if (table[u].name == unit) return u;
    throw std::out_of_range("no FACS unit '" + unit + "' in the kit's table");
  };
  const double scale = face_scale(face.keypoints);
  for (const FacsActionUnit& unit : table) {
    Field field;
    const auto& measured = actions.fields.field(unit.name);
    for (std::size_t k = 0; k < face.index.size(); ++k)
      if (const auto it = measured.find(face.index.name(k)); it != measured.end())
        field.emplace_back(k, it->second * static_cast<float>(scale));
    units_.push_back(std::move(field));
  }
  au1_ = place("AU1"), au2_ = place("AU2"), au4_ = place("AU4"), au5_ = place("AU5");
  au7_ = place("AU7"), au12_ = place("AU12"), au15_ = place("AU15"), au27_ = place("AU27");
  std::map<std::string, std::array<double, kEmotionCount>> by_unit;
  for (std::size_t e = 0; e < kEmotionCount; ++e)
    for (const auto& [unit, a] : actions.emfacs.table()[e]) by_unit.try_emplace(unit).first->second[e] = a;
  for (const auto& [unit, a] : by_unit) emfacs_.emplace_back(place(unit), a);
  // AU27 at the activation that drops the lower lip as far as eq. 4 does for mouth_open.
  const double lip_drop = -actions.fields.field("AU27").at(name(Keypoint::lip_lower_top)).y * scale;
  jaw_drop_per_open_ = rig.mouth_open_gain * face.measures.H / lip_drop;
}

void FacialActionRig::add(const SimpleAU& au, const EmotionWeights& weights, double intensity, double jaw_free,
                          KeypointOffsets& offsets) const {
  std::vector<Imath::V3f> added(offsets.size(), Imath::V3f(0.0f));
  // Eqs. 3-15 move their keypoints in the frontal plane only; the depth of those keypoints'
  // motion (the mouth corners going back in a smile) comes from the companion's scan.
  const auto unit = [&](std::size_t u, double a, bool everywhere) {
    if (a <= 0) return;
    for (const auto& [k, d] : units_[u])
      added[k] += (everywhere || !offsets.moved(k) ? d : Imath::V3f(0.0f, 0.0f, d.z)) * static_cast<float>(a);
  };
  unit(au12_, au.mouth_curve, false);
  unit(au15_, -au.mouth_curve, false);
  unit(au1_, au.brow_raise, false);
  unit(au2_, au.brow_raise, false);
  unit(au4_, -au.brow_raise, false);
  unit(au4_, au.brow_close, false);
  unit(au7_, au.eye_close, false);
  unit(au5_, -au.eye_close, false);
  unit(au27_, std::max(0.0, au.mouth_open) * jaw_drop_per_open_, false);
  for (const auto& [u, activation] : emfacs_) {
    double a = 0;
    for (std::size_t e = 0; e < kEmotionCount; ++e) a += weights[e] * intensity * activation[e];
    unit(u, u == au27_ ? a * jaw_free : a, true);
  }
  for (std::size_t k = 0; k < added.size(); ++k)
    if (added[k] != Imath::V3f(0.0f)) offsets.add(k, added[k]);
}

}  // namespace mien::anim
