#pragma once
// Lip shapes (paper sec. 3.4.2-3.4.3): every phoneme has a front shape at its start and a rear
// shape at its end (Table 2, completed in data/lip_shapes.json); the track's keyframes are
// joined by eq. 16's linear interpolation, result = start + (end - start) * t. docs/lips.md.
#include "anim/speech/speech.h"

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace mien::anim {

struct LipShape {
  double mouth_open;  // how far the lips part, 0 = closed
  double mouth_rad;   // the lips' curvature: large = spread/open, small = rounded/pressed
};

struct LipPhoneme {
  std::string key;     // the table's phoneme key ("a", "b", "zh", "sh_en")
  LipShape front, rear;
  std::string source;  // "Table 2" (measured in the paper) or "derived"
};

class LipShapeTable {
 public:
  // anim/lips/data/lip_shapes.json under data_path(), loaded once.
  static const LipShapeTable& shared();
  // Throws InputError naming the file for a malformed table.
  static LipShapeTable load(const std::filesystem::path& file);

  // The shape of an espeak mnemonic in a language ("mandarin", "english"). Throws InputError
  // naming the symbol, the language and the table file when the table has no entry.
  const LipPhoneme& lookup(std::string_view language, std::string_view symbol) const;
  bool knows(std::string_view language, std::string_view symbol) const;
  const LipPhoneme& phoneme(std::string_view key) const;  // throws InputError when absent
  const std::map<std::string, LipPhoneme, std::less<>>& phonemes() const { return phonemes_; }
  // Closed mouth of silence and pauses: mouth_open 0, mouth_rad 0.30 in the shipped table.
  LipShape rest() const { return rest_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  LipShape rest_{0.0, 0.0};
  std::map<std::string, LipPhoneme, std::less<>> phonemes_;
  std::map<std::string, std::map<std::string, std::string, std::less<>>, std::less<>> symbols_;  // language -> mnemonic -> key
};

struct LipKeyframe {
  double time;  // seconds
  LipShape shape;
};

struct LipTrackSettings {
  // Silence (a pause phoneme, or time no phoneme covers) shorter than this between two spoken
  // phonemes keeps the mouth moving: espeak's 12 ms word-boundary marks do not close the lips.
  double min_pause = 0.05;
  // A longer silence closes the mouth to rest this many seconds after it begins and opens it
  // this long before it ends (half the silence when that is shorter).
  double close_ramp = 0.06;
};

class LipTrack {
 public:
  // Throws InputError for a phoneme the table lacks (see LipShapeTable::lookup).
  LipTrack(const std::vector<PhonemeTiming>& phonemes, const LipShapeTable& table,
           const LipTrackSettings& settings = {});

  // Eq. 16 between the keyframes either side of t; the first/last keyframe's shape outside.
  LipShape sample(double t) const;
  // Frame f (0-based) at t = f / fps.
  std::vector<LipShape> sample_frames(double fps, int frame_count) const;
  // Strictly increasing in time; never empty.
  const std::vector<LipKeyframe>& keyframes() const { return keyframes_; }

 private:
  std::vector<LipKeyframe> keyframes_;
};

}  // namespace mien::anim
