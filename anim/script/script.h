#pragma once
// The script: UTF-8 text, one line of dialogue per line (format in docs/script.md).
//   # comment            ignored, as are blank lines
//   [shot NAME]          names the shot (before any dialogue; default: the file's stem). One
//                        script is one shot: its outputs are <shot>.####.exr, <shot>.wav and
//                        timeline.json in one directory
//   [still]              the head keeps still (no nods, tilts or sway); anywhere, once is enough
//   {anger=0.7 sadness=0.3 intensity=0.9} text
//                        explicit emotion weights that override analysis for that line
//   text {sadness=1} text   the same tag inside a line: it applies from there to the line's end
//   [gaze left] / text [gaze camera] text / [gaze 0.3 0 1] / [gaze NAME]
//                        where the eyes look, from there on (docs/script.md): the camera, a
//                        direction, a point or a target named by [target NAME X Y Z]
//   text [pause 0.8s] text   a silence of that length inside the line ([pause 800ms] too); on
//                        a line of its own, a silence added before the next line (or the cut)
//   [cast LI variant=f3 pitch=70 rate=160 voice=en-gb-scotland]
//                        a speaker's voice (before any dialogue)
//   LI: text             a dialogue line spoken by LI (in a dialogue every line names its speaker)
//   [face LI]            the speaker the rendered face is (default: the first line's)
#include "anim/base/emotion.h"
#include "anim/text/segment.h"

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace mien::anim {

// A line is spoken in one piece (one espeak child holds all of its sound), so its length is
// bounded: 10,000 characters of Mandarin are about 45 minutes of speech.
inline constexpr std::size_t kMaxLineLength = 10000;  // code points, tag included
// Shot names become file names; the longest one made from a name adds about 40 bytes to it.
inline constexpr std::size_t kMaxShotNameLength = 200;
// The longest [pause]: Speaker's limit on one silence (SpeechSegment::pause_after).
inline constexpr double kMaxPauseSeconds = 60.0;
// Speaker names are labels, not sentences: 32 code points hold any person's name in a script.
inline constexpr std::size_t kMaxSpeakerNameLength = 32;

struct EmotionTag {
  // Normalised to sum to 1; absent when the tag gives only an intensity ({intensity=0}): the
  // analyser's weights are used.
  std::optional<EmotionWeights> weights;
  std::optional<double> intensity;  // in [0, 1]; absent: the analyser's intensity is used
};

// An emotion tag inside a line: it applies from the code point at `position` of the line's text
// (what it does not give stays as it was just before it) to the line's end or the next such tag.
struct PlacedEmotionTag {
  std::size_t position;
  EmotionTag tag;
};

// Where the eyes look (docs/script.md, "Gaze"): the shot's camera, a named direction from
// straight ahead (its angle is the performance rig's gaze_named_degrees), or a point in metres
// from between the eyes (+x the character's left, +y up, +z forward).
struct GazeTarget {
  enum class Kind { camera, left, right, up, down, point } kind = Kind::camera;
  std::array<double, 3> point{};  // Kind::point; z > 0
};
// A [gaze] tag: from the code point at `position` of the line's text on (the line's end when it
// is the text's length: a tag after the last word, or a [gaze] line after this one).
struct PlacedGaze {
  std::size_t position;
  GazeTarget target;
  double delay = 0.0;  // a [gaze] line after [pause] lines: seconds after the line's end
};

struct ScriptLine {
  std::string text;  // valid UTF-8, tag and surrounding white space removed
  int line_number;   // 1-based, in the script file
  std::optional<EmotionTag> tag;
  std::vector<ExplicitPause> pauses;  // the line's [pause] tags, at code-point positions in `text`
  double pause_before = 0.0;  // seconds: [pause] lines before this one, added to the gap
  std::vector<PlacedEmotionTag> emotion_tags;  // the line's mid-line {...} tags, in position order
  std::vector<PlacedGaze> gazes;  // its [gaze] tags and the [gaze] lines after it, in position order
  std::string speaker;  // NAME of "NAME: text"; empty in a script that names no speakers
};

// A [cast NAME ...] entry: the fields it gives; the others keep espeak-ng's defaults
// (docs/script.md, "Speakers and cast"). Ranges are checked by the parser, that espeak-ng has
// the voice and variant when the shot is planned.
struct CastEntry {
  std::string name;
  int line_number;
  std::optional<std::string> voice;    // espeak-ng voice for English words ("en-gb-scotland")
  std::optional<std::string> variant;  // espeak-ng variant (espeak-ng-data/voices/!v: "f3", "m1")
  std::optional<int> pitch;            // 0..100
  std::optional<int> rate;             // words a minute, 80..450
};

struct Script {
  std::string path;
  std::string shot;
  std::vector<ScriptLine> lines;
  bool still = false;  // [still]
  double tail_pause = 0.0;  // seconds: [pause] lines after the last dialogue, added to the tail
  std::optional<GazeTarget> opening_gaze;  // a [gaze] line before the first dialogue: from the shot's start
  std::vector<CastEntry> cast;        // in script order; each names a speaker with a line
  std::vector<std::string> speakers;  // in the order they first speak; one empty name without names
  std::string face;                   // the speaker the rendered face is: [face NAME] or speakers[0]
  int face_line = 0;                  // the [face] tag's line; 0 without one

  // The speaker's cast entry, or null (it keeps a default voice).
  const CastEntry* cast_entry(const std::string& speaker) const;
  // Whether `speaker` speaks a line of the script.
  bool has_speaker(const std::string& speaker) const;
};

// Throws InputError naming the file and line for: a missing file, invalid UTF-8, a line longer
// than kMaxLineLength, a malformed tag (a field given twice included) or shot header, a shot
// name longer than kMaxShotNameLength, a second or late shot header, a malformed [pause] (not
// [pause NUMBERs] or [pause NUMBERms], or not in (0, kMaxPauseSeconds]), a mid-line emotion tag
// with no dialogue after it, a malformed [gaze] or [target] (an unknown or reserved name, not
// three numbers, a point not in front of the eyes), a script with no dialogue, a malformed or
// late [cast] entry or one naming a speaker without a line, a line without a speaker in a
// script whose other lines name theirs, a second [face] or one naming no speaker.
Script load_script(const std::filesystem::path& path);
Script parse_script(const std::string& bytes, const std::string& path);

}  // namespace mien::anim
