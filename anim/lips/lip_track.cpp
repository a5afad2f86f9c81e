#include "anim/lips/lip_track.h"

#include "anim/base/data_path.h"
#include "anim/base/input_error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

namespace mien::anim {
namespace {

using json = nlohmann::json;

LipShape parse_shape(const json& j, const std::string& file, const std::string& where) {
  if (!j.is_object() || !j.contains("mouth_open") || !j.contains("mouth_rad") ||
      !j["mouth_open"].is_number() || !j["mouth_rad"].is_number())
    throw InputError(file, 0, where + ": needs numeric mouth_open and mouth_rad");
  const LipShape s{j["mouth_open"].get<double>(), j["mouth_rad"].get<double>()};
  if (s.mouth_open < 0 || s.mouth_open > 1 || s.mouth_rad < 0 || s.mouth_rad > 1)
    throw InputError(file, 0, where + ": mouth_open and mouth_rad must lie in [0, 1]");
  return s;
}

LipShape mean(const LipShape& a, const LipShape& b) {
  return {(a.mouth_open + b.mouth_open) / 2, (a.mouth_rad + b.mouth_rad) / 2};
}

}  // namespace

const LipShapeTable& LipShapeTable::shared() {
  static const LipShapeTable table = load(data_path("anim/lips/data/lip_shapes.json"));
  return table;
}

LipShapeTable LipShapeTable::load(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!in) throw InputError(name, 0, "cannot open the lip shape table");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(name, 0, std::string("not valid JSON: ") + e.what());
  }
  LipShapeTable t;
  t.file_ = file;
  try {  // nlohmann throws for a field of the wrong JSON type: a malformed table too
    if (!j.is_object()) throw InputError(name, 0, "the top level must be a JSON object");
    if (j.value("schema", "") != "mien.lip_shapes/1")
      throw InputError(name, 0, "schema must be \"mien.lip_shapes/1\"");
    // The speech stage marks silence with '_' (is_pause_symbol) and speaks with fixed voices; the
    // table must describe those, not others.
    if (j.value("pause_prefix", "") != "_") throw InputError(name, 0, "pause_prefix must be \"_\" (is_pause_symbol)");
    if (!j.contains("rest")) throw InputError(name, 0, "missing \"rest\"");
    t.rest_ = parse_shape(j["rest"], name, "rest");
    if (!j.contains("phonemes") || !j["phonemes"].is_object()) throw InputError(name, 0, "missing \"phonemes\"");
    for (const auto& [key, entry] : j["phonemes"].items()) {
      if (!entry.contains("front") || !entry.contains("rear"))
        throw InputError(name, 0, "phoneme '" + key + "' needs front and rear");
      const std::string source = entry.value("source", "");
      if (source != "Table 2" && source != "derived")
        throw InputError(name, 0, "phoneme '" + key + "': source must be \"Table 2\" or \"derived\"");
      t.phonemes_[key] = {key, parse_shape(entry["front"], name, key + ".front"),
                          parse_shape(entry["rear"], name, key + ".rear"), source};
    }
    if (!j.contains("espeak") || !j["espeak"].is_object()) throw InputError(name, 0, "missing \"espeak\"");
    for (const auto& [language, block] : j["espeak"].items()) {
      if (!block.contains("symbols") || !block["symbols"].is_object())
        throw InputError(name, 0, "espeak." + language + " needs \"symbols\"");
      const std::string voice = language == language_name(SpeechSegment::Language::mandarin) ? std::string(kMandarinVoice)
                                : language == language_name(SpeechSegment::Language::english) ? std::string(kEnglishVoice)
                                                                                                : std::string();
      if (voice.empty()) throw InputError(name, 0, "espeak." + language + ": the speech stage speaks no such language");
      if (block.value("voice", "") != voice)
        throw InputError(name, 0, "espeak." + language + ".voice must be \"" + voice + "\", the voice the speech stage uses");
      for (const auto& [symbol, key] : block["symbols"].items()) {
        if (!key.is_string() || !t.phonemes_.count(key.get<std::string>()))
          throw InputError(name, 0, "espeak." + language + " symbol '" + symbol + "' names no phoneme");
        t.symbols_[language][symbol] = key.get<std::string>();
      }
    }
  } catch (const json::exception& e) {
    throw InputError(name, 0, std::string("malformed: ") + e.what());
  }
  return t;
}

bool LipShapeTable::knows(std::string_view language, std::string_view symbol) const {
  const auto l = symbols_.find(language);
  return l != symbols_.end() && l->second.find(symbol) != l->second.end();
}

const LipPhoneme& LipShapeTable::lookup(std::string_view language, std::string_view symbol) const {
  const auto l = symbols_.find(language);
  if (l == symbols_.end())
    throw InputError(file_.string(), 0, "no lip shapes for language '" + std::string(language) + "'");
  const auto s = l->second.find(symbol);
  if (s == l->second.end())
    throw InputError(file_.string(), 0,
                     "no lip shape for " + std::string(language) + " espeak phoneme '" + std::string(symbol) +
                         "': add it to espeak." + std::string(language) + ".symbols");
  return phonemes_.find(s->second)->second;
}

const LipPhoneme& LipShapeTable::phoneme(std::string_view key) const {
  const auto p = phonemes_.find(key);
  if (p == phonemes_.end()) throw InputError(file_.string(), 0, "no phoneme '" + std::string(key) + "'");
  return p->second;
}

LipTrack::LipTrack(const std::vector<PhonemeTiming>& phonemes, const LipShapeTable& table,
                   const LipTrackSettings& settings) {
  struct Spoken {
    double start, end;
    const LipPhoneme* shape;
  };
  std::vector<Spoken> spoken;
  for (const PhonemeTiming& p : phonemes) {
    if (!(p.end >= p.start)) throw InputError("lips", 0, "phoneme '" + p.symbol + "' ends before it starts");
    if (is_pause_symbol(p.symbol) || p.end == p.start) continue;
    spoken.push_back({p.start, p.end, &table.lookup(p.language, p.symbol)});
  }
  std::stable_sort(spoken.begin(), spoken.end(), [](const Spoken& a, const Spoken& b) { return a.start < b.start; });

  const LipShape rest = table.rest();
  std::vector<LipKeyframe> k;
  if (spoken.empty()) {
    keyframes_ = {{0.0, rest}};
    return;
  }
  // Leading silence: closed until close_ramp before the first phoneme.
  if (spoken.front().start > 0.0) k.push_back({std::max(0.0, spoken.front().start - settings.close_ramp), rest});
  for (std::size_t i = 0; i < spoken.size(); ++i) {
    const Spoken& s = spoken[i];
    k.push_back({s.start, s.shape->front});
    k.push_back({s.end, s.shape->rear});
    if (i + 1 < spoken.size()) {
      const double gap = spoken[i + 1].start - s.end;
      if (gap >= settings.min_pause) {  // a real pause: close, hold, reopen
        const double r = std::min(settings.close_ramp, gap / 2);
        k.push_back({s.end + r, rest});
        if (gap - 2 * r > 0) k.push_back({spoken[i + 1].start - r, rest});
      }
    }
  }
  k.push_back({spoken.back().end + settings.close_ramp, rest});  // trailing silence

  std::stable_sort(k.begin(), k.end(), [](const LipKeyframe& a, const LipKeyframe& b) { return a.time < b.time; });
  // A boundary two phonemes share (one's rear, the next's front at the same instant) becomes
  // one keyframe with the mean shape, so the mouth never jumps.
  constexpr double kSameTime = 1e-9;
  for (const LipKeyframe& f : k) {
    if (!keyframes_.empty() && f.time - keyframes_.back().time < kSameTime)
      keyframes_.back().shape = mean(keyframes_.back().shape, f.shape);
    else
      keyframes_.push_back(f);
  }
}

LipShape LipTrack::sample(double t) const {
  // Written as !(t > ...) so that a NaN time gets the first shape instead of running
  // upper_bound off the end.
  if (!(t > keyframes_.front().time)) return keyframes_.front().shape;
  if (t >= keyframes_.back().time) return keyframes_.back().shape;
  const auto next = std::upper_bound(keyframes_.begin(), keyframes_.end(), t,
                                     [](double v, const LipKeyframe& f) { return v < f.time; });
  const LipKeyframe& b = *next;
  const LipKeyframe& a = *(next - 1);
  const double u = (t - a.time) / (b.time - a.time);  // eq. 16's interpolation factor
  return {a.shape.mouth_open + (b.shape.mouth_open - a.shape.mouth_open) * u,
          a.shape.mouth_rad + (b.shape.mouth_rad - a.shape.mouth_rad) * u};
}

std::vector<LipShape> LipTrack::sample_frames(double fps, int frame_count) const {
  std::vector<LipShape> frames;
  if (!(fps > 0.0)) return frames;
  frames.reserve(static_cast<std::size_t>(std::max(frame_count, 0)));
  for (int f = 0; f < frame_count; ++f) frames.push_back(sample(f / fps));
  return frames;
}

}  // namespace mien::anim
