#include "anim/exporters/arkit.h"

#include "base/temporary_file.h"
#include "base/data_path.h"
#include "base/input_error.h"
#include "base/read_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

namespace mien::anim {
namespace {

// The per-frame signals the mapping's terms name (docs/exports.md). Each eye's in and out are
// towards the nose and away from it: the left eye (+x) looks out towards +x, the right in.
constexpr const char* kSignals[] = {"blink",         "eye_close",   "eye_open",    "eye_l_up",       "eye_l_down",
                                    "eye_l_in",      "eye_l_out",   "eye_r_up",    "eye_r_down",     "eye_r_in",
                                    "eye_r_out",     "mouth_open",  "rounding",    "mouth_curve_up", "mouth_curve_down",
                                    "brow_close",    "brow_raise"};
constexpr std::size_t kSignalCount = std::size(kSignals);

constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;

std::array<double, kSignalCount> signals(const FrameState& f, const ExpressionRig& rig, const EyeTurns& eyes,
                                         double gaze_full, double widest, double rest_rad, double roundest) {
  // Eq. 17 as the pose applies it: the lips' hold overrides the speech weight.
  const double w = std::clamp(std::max(f.speech_weight, f.lip.hold), 0.0, 1.0);
  const double expression_open = rig.mouth_open_gain * std::max(0.0, f.simple_au.mouth_open);
  const double open = expression_open + w * (f.lip.mouth_open - expression_open);
  const double rounding = w * std::clamp((rest_rad - f.lip.mouth_rad) / (rest_rad - roundest), 0.0, 1.0);
  const auto positive = [](double x) { return std::max(0.0, x); };
  return {f.blink,
          positive(f.simple_au.eye_close),
          positive(-f.simple_au.eye_close),
          positive(eyes[0].pitch / gaze_full),
          positive(-eyes[0].pitch / gaze_full),
          positive(-eyes[0].yaw / gaze_full),
          positive(eyes[0].yaw / gaze_full),
          positive(eyes[1].pitch / gaze_full),
          positive(-eyes[1].pitch / gaze_full),
          positive(eyes[1].yaw / gaze_full),
          positive(-eyes[1].yaw / gaze_full),
          std::clamp(open / widest, 0.0, 1.0),
          rounding,
          positive(f.simple_au.mouth_curve),
          positive(-f.simple_au.mouth_curve),
          positive(f.simple_au.brow_close),
          positive(f.simple_au.brow_raise)};
}

}  // namespace

ArkitMapping ArkitMapping::load_default(const LipShapeTable& lips) {
  return load(data_path("anim/exporters/data/arkit_mapping.json"), lips);
}

ArkitMapping ArkitMapping::load(const std::filesystem::path& file, const LipShapeTable& lips) {
  const nlohmann::json j = read_json(file);
  const std::string name = file.string();
  ArkitMapping m;
  m.widest_open_ = lips.phoneme("a").front.mouth_open;  // Table 2's a: the widest opening
  m.rest_rad_ = lips.rest().mouth_rad;
  m.roundest_rad_ = lips.phoneme("u").front.mouth_rad;
  try {
    if (!j.is_object() || j.value("format", "") != "mien-arkit-mapping")
      throw InputError(name, 0, "format must be \"mien-arkit-mapping\"");
    const double full = j.at("gaze_full_degrees").at("value").get<double>();
    if (!(full > 0)) throw InputError(name, 0, "gaze_full_degrees.value must be above 0");
    m.gaze_full_ = full * kRadiansPerDegree;
    std::set<std::string> seen;
    for (const auto& s : j.at("shapes")) {
      Shape shape{s.at("name").get<std::string>(), s.at("column").get<std::string>(), {}};
      if (!seen.insert(shape.name).second) throw InputError(name, 0, "shape '" + shape.name + "' is given twice");
      for (const auto& t : s.at("terms")) {
        const std::string signal = t.at("signal").get<std::string>();
        const auto it = std::find_if(std::begin(kSignals), std::end(kSignals), [&](const char* k) { return signal == k; });
        if (it == std::end(kSignals))
          throw InputError(name, 0, "shape '" + shape.name + "': unknown signal '" + signal + "' (docs/exports.md)");
        shape.terms.push_back({static_cast<int>(it - std::begin(kSignals)), t.at("gain").get<double>()});
      }
      m.shapes_.push_back(std::move(shape));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(name, 0, std::string("malformed: ") + e.what());
  }
  if (m.shapes_.size() != kArkitShapeCount)
    throw InputError(name, 0, "needs ARKit's 52 shapes, has " + std::to_string(m.shapes_.size()));
  return m;
}

std::size_t ArkitMapping::index(const std::string& name) const {
  for (std::size_t i = 0; i < shapes_.size(); ++i)
    if (shapes_[i].name == name) return i;
  throw std::out_of_range("no ARKit shape '" + name + "'");
}

std::array<double, kArkitShapeCount> ArkitMapping::weights(const FrameState& frame, const ExpressionRig& rig,
                                                           const EyeTurns& eyes) const {
  const auto s = signals(frame, rig, eyes, gaze_full_, widest_open_, rest_rad_, roundest_rad_);
  std::array<double, kArkitShapeCount> w{};
  for (std::size_t i = 0; i < kArkitShapeCount; ++i) {
    double sum = 0;
    for (const Term& t : shapes_[i].terms) sum += t.gain * s[static_cast<std::size_t>(t.signal)];
    w[i] = std::clamp(sum, 0.0, 1.0);
  }
  return w;
}

void write_arkit_csv(const Timeline& timeline, const FaceAnimator& animator, const ArkitMapping& m,
                     const std::filesystem::path& file) {
  write_file_atomically(file, [&](std::ofstream& out) {
    out << "Timecode,BlendShapeCount";
    for (std::size_t i = 0; i < kArkitShapeCount; ++i) out << ',' << m.column(i);
    out << ",HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll\n";
    const long long rate = std::max(1LL, std::llround(timeline.fps));
    for (std::size_t f = 0; f < timeline.frames.size(); ++f) {
      const FrameState& s = timeline.frames[f];
      const long long frame = static_cast<long long>(f);
      const long long seconds = frame / rate;
      char timecode[96];  // room for any long long, though hours stay small
      std::snprintf(timecode, sizeof timecode, "%02lld:%02lld:%02lld:%02lld.000", seconds / 3600, seconds / 60 % 60,
                    seconds % 60, frame % rate);
      out << timecode << ',' << kArkitShapeCount + 9;
      char number[32];
      const auto put = [&](double v) {
        std::snprintf(number, sizeof number, ",%.6f", v);
        out << number;
      };
      const EyeTurns eyes = animator.eye_turns(s);
      for (double w : m.weights(s, animator.expression_rig(), eyes)) put(w);
      for (double v : {s.head_yaw, s.head_pitch, s.head_roll, eyes[0].yaw, eyes[0].pitch, 0.0, eyes[1].yaw, eyes[1].pitch, 0.0})
        put(v);
      out << '\n';
    }
  });
}

void write_arkit_json(const Timeline& timeline, const FaceAnimator& animator, const ArkitMapping& m,
                      const std::filesystem::path& file) {
  using nlohmann::json;
  write_file_atomically(file, [&](std::ofstream& out) {
    json names = json::array();
    for (std::size_t i = 0; i < kArkitShapeCount; ++i) names.push_back(m.name(i));
    out << "{\n \"format\": \"mien-arkit\",\n \"fps\": " << json(timeline.fps).dump() << ",\n \"names\": " << names.dump()
        << ",\n \"frames\": [";
    // One frame a line, streamed: a whole-shot tree would cost far more than the file.
    for (std::size_t f = 0; f < timeline.frames.size(); ++f) {
      const FrameState& s = timeline.frames[f];
      const EyeTurns eyes = animator.eye_turns(s);
      const auto eye = [](const GazeDirection& d) { return json{{"yaw", d.yaw}, {"pitch", d.pitch}}; };
      const json frame{{"frame", f + 1},
                       {"t", s.t},
                       {"weights", m.weights(s, animator.expression_rig(), eyes)},
                       {"head", {{"yaw", s.head_yaw}, {"pitch", s.head_pitch}, {"roll", s.head_roll}}},
                       {"eyes", {{"left", eye(eyes[0])}, {"right", eye(eyes[1])}}}};
      out << (f ? ",\n  " : "\n  ") << frame.dump();
    }
    out << "\n ]\n}\n";
  });
}

}  // namespace mien::anim
