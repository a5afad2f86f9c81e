#include "anim/script/script.h"

#include "base/input_error.h"
#include "base/read_file.h"
#include "anim/text/utf8.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

namespace mien::anim {
namespace {

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

bool valid_shot_name(std::string_view name) {
  // Shot names become file names (<shot>.####.exr), so keep them portable, and short enough
  // that the longest name made from one (a frame's hidden temporary) fits in 255 bytes.
  if (name.empty() || name.size() > kMaxShotNameLength) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

double parse_number(std::string_view value, std::string_view key, const std::string& path, int line) {
  double number = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), number);
  if (error != std::errc() || end != value.data() + value.size() || !(number >= 0 && number <= 1))
    throw InputError(path, line, "tag value for '" + std::string(key) + "' must be a number in [0, 1], got '" +
                                     std::string(value) + "'");
  return number;
}

EmotionTag parse_tag(std::string_view body, const std::string& path, int line) {
  EmotionTag tag;
  EmotionWeights weights{};
  bool any_weight = false;
  std::set<std::string> seen;
  std::istringstream fields{std::string(body)};
  std::string field;
  while (fields >> field) {
    const auto eq = field.find('=');
    if (eq == std::string::npos)
      throw InputError(path, line, "tag field '" + field + "' is not NAME=VALUE");
    const std::string key = field.substr(0, eq);
    if (!seen.insert(key).second) throw InputError(path, line, "tag field '" + key + "' given twice");
    const double value = parse_number(std::string_view(field).substr(eq + 1), key, path, line);
    if (key == "intensity") {
      tag.intensity = value;
    } else if (const auto emotion = emotion_from_name(key)) {
      weights[static_cast<std::size_t>(*emotion)] = value;
      any_weight = true;
    } else {
      throw InputError(path, line,
                       "unknown tag field '" + key +
                           "' (expected happiness, anger, sadness, fear, surprise or intensity)");
    }
  }
  if (!any_weight) {
    if (!tag.intensity) throw InputError(path, line, "emotion tag is empty (give weights or an intensity)");
    return tag;
  }
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  if (sum <= 0) throw InputError(path, line, "emotion tag needs at least one weight above 0");
  for (double& w : weights) w /= sum;
  tag.weights = weights;
  return tag;
}

constexpr std::string_view kPauseOpen = "[pause";

// The length of the "[pause 0.8s]" or "[pause 800ms]" that `s` starts with; its bytes in `size`.
double parse_pause_tag(std::string_view s, std::size_t& size, const std::string& path, int line) {
  const auto close = s.find(']');
  if (close == std::string_view::npos) throw InputError(path, line, "pause tag '[pause' is not closed with ']'");
  const std::string_view tag = s.substr(0, close + 1);
  const auto malformed = [&] {
    return InputError(path, line, "malformed pause '" + std::string(tag) +
                                      "', expected [pause SECONDSs] or [pause MILLISECONDSms], above 0 and at most " +
                                      std::to_string(static_cast<int>(kMaxPauseSeconds)) + " s");
  };
  if (!tag.starts_with("[pause ")) throw malformed();
  std::string_view number = tag.substr(7, tag.size() - 8);
  double unit = 1.0;
  if (number.ends_with("ms")) number.remove_suffix(2), unit = 0.001;
  else if (number.ends_with("s")) number.remove_suffix(1);
  else throw malformed();
  double value = 0;
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (number.empty() || error != std::errc() || end != number.data() + number.size() || !(value > 0) ||
      !(value * unit <= kMaxPauseSeconds))
    throw malformed();
  size = close + 1;
  return value * unit;
}

std::size_t code_point_count(std::string_view utf8) {
  return static_cast<std::size_t>(
      std::count_if(utf8.begin(), utf8.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

constexpr std::string_view kGazeOpen = "[gaze", kTargetOpen = "[target";
using NamedTargets = std::map<std::string, GazeTarget, std::less<>>;
constexpr std::array<std::pair<std::string_view, GazeTarget::Kind>, 5> kGazeWords = {{
    {"camera", GazeTarget::Kind::camera}, {"left", GazeTarget::Kind::left}, {"right", GazeTarget::Kind::right},
    {"up", GazeTarget::Kind::up}, {"down", GazeTarget::Kind::down}}};

// "X Y Z" in metres from between the eyes, in front of them (z > 0); nullopt if it is not that.
std::optional<GazeTarget> parse_gaze_point(const std::vector<std::string>& words) {
  if (words.size() != 3) return std::nullopt;
  GazeTarget target{GazeTarget::Kind::point, {}};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string& w = words[k];
    const auto [end, error] = std::from_chars(w.data(), w.data() + w.size(), target.point[k]);
    if (error != std::errc() || end != w.data() + w.size() || !std::isfinite(target.point[k])) return std::nullopt;
  }
  if (!(target.point[2] > 0)) return std::nullopt;
  return target;
}

std::vector<std::string> words_of(std::string_view s) {
  std::istringstream in{std::string(s)};
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// The tag `open` ("[gaze" or "[target") that `s` starts with, up to its ']', and its words.
std::vector<std::string> tag_words(std::string_view s, std::string_view open, std::size_t& size, const std::string& path,
                                   int line) {
  const auto close = s.find(']');
  if (close == std::string_view::npos)
    throw InputError(path, line, std::string(open.substr(1)) + " tag '" + std::string(open) + "' is not closed with ']'");
  size = close + 1;
  return words_of(s.substr(open.size(), close - open.size()));
}

// The target of the "[gaze ...]" that `s` starts with; its bytes in `size`.
GazeTarget parse_gaze_tag(std::string_view s, const NamedTargets& targets, std::size_t& size, const std::string& path,
                          int line) {
  const std::vector<std::string> words = tag_words(s, kGazeOpen, size, path, line);
  const std::string tag(s.substr(0, size));
  if (!s.starts_with("[gaze ") && !s.starts_with("[gaze]")) throw InputError(path, line, "unknown tag '" + tag + "'");
  if (words.size() == 1) {
    for (const auto& [word, kind] : kGazeWords)
      if (words[0] == word) return {kind, {}};
    if (const auto named = targets.find(words[0]); named != targets.end()) return named->second;
    throw InputError(path, line, "unknown gaze target '" + words[0] +
                                     "' (expected camera, left, right, up, down, X Y Z or a name from an earlier [target NAME X Y Z])");
  }
  if (const auto point = parse_gaze_point(words)) return *point;
  throw InputError(path, line, "malformed gaze '" + tag +
                                   "', expected [gaze camera], [gaze left|right|up|down], [gaze NAME] or [gaze X Y Z] "
                                   "(metres from between the eyes, Z > 0 in front)");
}

// `text` without its [pause] tags (and, given `placed`, its mid-line {...} emotion tags and
// [gaze] tags, into placed->emotion_tags and placed->gazes), each recorded at the code-point
// position it stood at; the spaces around a tag collapse to one, and none is left at the start.
std::string take_pauses(std::string_view text, std::vector<ExplicitPause>& pauses, const std::string& path, int line,
                        ScriptLine* placed = nullptr, const NamedTargets* targets = nullptr) {
  std::string out;
  std::size_t code_points = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const bool emotion_tag = placed && text[pos] == '{';
    const bool gaze_tag = placed && text.substr(pos).starts_with(kGazeOpen);
    if (text.substr(pos).starts_with(kPauseOpen) || emotion_tag || gaze_tag) {
      if (gaze_tag) {
        std::size_t size = 0;
        placed->gazes.push_back({code_points, parse_gaze_tag(text.substr(pos), *targets, size, path, line)});
        pos += size;
      } else if (emotion_tag) {
        const auto close = text.find('}', pos);
        if (close == std::string_view::npos) throw InputError(path, line, "emotion tag opened with '{' is not closed");
        placed->emotion_tags.push_back({code_points, parse_tag(text.substr(pos + 1, close - pos - 1), path, line)});
        pos = close + 1;
      } else {
        std::size_t size = 0;
        pauses.push_back({code_points, parse_pause_tag(text.substr(pos), size, path, line)});
        pos += size;
      }
      if ((out.empty() || out.back() == ' ') && pos < text.size() && text[pos] == ' ') ++pos;
      continue;
    }
    if (out.empty() && text[pos] == ' ') {
      ++pos;
      continue;
    }
    if ((static_cast<unsigned char>(text[pos]) & 0xC0) != 0x80) ++code_points;  // not a continuation byte
    out.push_back(text[pos++]);
  }
  const std::string text_left(trim(out));
  const std::size_t length = code_point_count(text_left);
  for (ExplicitPause& p : pauses) p.position = std::min(p.position, length);  // a tag after the last word
  if (placed)
    for (PlacedGaze& g : placed->gazes) g.position = std::min(g.position, length);
  if (placed && !placed->emotion_tags.empty() && placed->emotion_tags.back().position >= length)
    throw InputError(path, line, "emotion tag with no dialogue after it");
  return text_left;
}

// Speaker names: letters of any script, digits, '_' or '-'; no spaces or punctuation, so that a
// clause ending in a colon ("Well, then: ...") is not taken for a name.
bool speaker_char(char32_t c) {
  if (c < 0x80) return std::isalnum(static_cast<int>(c)) || c == '_' || c == '-';
  const bool punctuation = c <= 0xBF || (c >= 0x2000 && c <= 0x206F) || (c >= 0x3000 && c <= 0x303F) ||
                           (c >= 0xFF00 && c <= 0xFF0F) || (c >= 0xFF1A && c <= 0xFF20) || (c >= 0xFF3B && c <= 0xFF40) ||
                           (c >= 0xFF5B && c <= 0xFF65);
  return !punctuation;
}

bool valid_speaker_name(std::string_view name, const std::string& path, int line) {
  const std::u32string code_points = decode_utf8(name, path, line);
  // It starts with a letter, so that a time ("10:30", "１０：３０") is no name.
  const auto digit = [](char32_t c) { return (c >= '0' && c <= '9') || (c >= 0xFF10 && c <= 0xFF19) || c == '_' || c == '-'; };
  return !code_points.empty() && code_points.size() <= kMaxSpeakerNameLength && !digit(code_points.front()) &&
         std::all_of(code_points.begin(), code_points.end(), speaker_char);
}

std::string speaker_name_rule() {
  return "1 to " + std::to_string(kMaxSpeakerNameLength) + " letters, digits, '_' or '-', starting with a letter";
}

// The NAME of a line "NAME: text" (ASCII or full-width colon), taken off the front of `line`;
// empty when the line does not start with a name and a colon.
std::string take_speaker(std::string_view& line, const std::string& path, int line_number) {
  constexpr std::string_view kFullWidthColon = "\xEF\xBC\x9A";  // U+FF1A
  const std::size_t ascii = line.find(':'), full = line.find(kFullWidthColon);
  const std::size_t colon = std::min(ascii, full);
  if (colon == std::string_view::npos || !valid_speaker_name(line.substr(0, colon), path, line_number)) return {};
  std::string name(line.substr(0, colon));
  line = trim(line.substr(colon + (colon == full ? kFullWidthColon.size() : 1)));
  if (line.empty()) throw InputError(path, line_number, "speaker '" + name + "' without dialogue text");
  return name;
}

int parse_cast_number(std::string_view value, std::string_view key, int low, int high, const std::string& path, int line) {
  int number = 0;
  const auto [end, error] = std::from_chars(value.data(), value.data() + value.size(), number);
  if (value.empty() || error != std::errc() || end != value.data() + value.size() || number < low || number > high)
    throw InputError(path, line, "cast field '" + std::string(key) + "' must be a whole number from " + std::to_string(low) +
                                     " to " + std::to_string(high) + ", got '" + std::string(value) + "'");
  return number;
}

// espeak-ng voice and variant names are file names in espeak-ng-data: letters, digits, '-', '_'.
std::string parse_voice_name(std::string_view value, std::string_view key, const std::string& path, int line) {
  const bool ok = !value.empty() && value.size() <= 64 && std::all_of(value.begin(), value.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
  });
  if (!ok)
    throw InputError(path, line, "cast field '" + std::string(key) + "' must be an espeak-ng name (letters, digits, '-' or '_'), got '" +
                                     std::string(value) + "'");
  return std::string(value);
}

// "[cast NAME voice=.. variant=.. pitch=.. rate=..]".
CastEntry parse_cast(std::string_view tag, const std::string& path, int line) {
  if (!tag.starts_with("[cast ") || tag.back() != ']')
    throw InputError(path, line, "malformed cast entry, expected '[cast NAME voice=V variant=V pitch=P rate=R]'");
  std::istringstream fields{std::string(tag.substr(6, tag.size() - 7))};
  CastEntry entry{{}, line, {}, {}, {}, {}};
  if (!(fields >> entry.name) || !valid_speaker_name(entry.name, path, line))
    throw InputError(path, line, "cast name '" + entry.name + "' must be " + speaker_name_rule());
  std::set<std::string> seen;
  std::string field;
  while (fields >> field) {
    const auto eq = field.find('=');
    if (eq == std::string::npos) throw InputError(path, line, "cast field '" + field + "' is not NAME=VALUE");
    const std::string key = field.substr(0, eq);
    const std::string_view value = std::string_view(field).substr(eq + 1);
    if (!seen.insert(key).second) throw InputError(path, line, "cast field '" + key + "' given twice");
    if (key == "voice") entry.voice = parse_voice_name(value, key, path, line);
    else if (key == "variant") entry.variant = parse_voice_name(value, key, path, line);
    else if (key == "pitch") entry.pitch = parse_cast_number(value, key, 0, 100, path, line);  // espeak's range
    else if (key == "rate") entry.rate = parse_cast_number(value, key, 80, 450, path, line);   // espeak's range
    else throw InputError(path, line, "unknown cast field '" + key + "' (expected voice, variant, pitch or rate)");
  }
  return entry;
}

// After the last line: the speakers in order, the cast and the face checked against them.
void resolve_speakers(Script& script) {
  const std::string& path = script.path;
  const ScriptLine* named = nullptr;
  for (const ScriptLine& l : script.lines) {
    if (!l.speaker.empty() && !named) named = &l;
    if (std::find(script.speakers.begin(), script.speakers.end(), l.speaker) == script.speakers.end())
      script.speakers.push_back(l.speaker);
  }
  if (named)
    for (const ScriptLine& l : script.lines)
      if (l.speaker.empty())
        throw InputError(path, l.line_number, "line names no speaker, but line " + std::to_string(named->line_number) +
                                                  " is " + named->speaker + "'s: in a dialogue every line begins 'NAME: '");
  for (const CastEntry& c : script.cast)
    if (!script.has_speaker(c.name))
      throw InputError(path, c.line_number, "cast entry for unknown speaker '" + c.name + "': no line begins '" + c.name + ": '");
  if (script.face_line == 0) script.face = script.speakers.front();
  else if (!script.has_speaker(script.face))
    throw InputError(path, script.face_line, "face of unknown speaker '" + script.face + "': no line begins '" + script.face + ": '");
}

}  // namespace

const CastEntry* Script::cast_entry(const std::string& speaker) const {
  for (const CastEntry& c : cast)
    if (c.name == speaker) return &c;
  return nullptr;
}

bool Script::has_speaker(const std::string& speaker) const {
  return std::find(speakers.begin(), speakers.end(), speaker) != speakers.end();
}

Script parse_script(const std::string& bytes, const std::string& path) {
  Script script;
  script.path = path;
  script.shot = std::filesystem::path(path).stem().string();
  bool named = false;
  double pending_pause = 0.0;  // [pause] lines since the last dialogue line
  NamedTargets targets;        // [target NAME X Y Z] lines so far
  std::istringstream stream(bytes);
  std::string raw;
  int line_number = 0;
  while (std::getline(stream, raw)) {
    ++line_number;
    // Validates; the text stages decode again as they need.
    if (decode_utf8(raw, path, line_number).size() > kMaxLineLength)
      throw InputError(path, line_number,
                       "line is longer than " + std::to_string(kMaxLineLength) + " characters; split it into several lines");
    std::string_view line = trim(raw);
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line = trim(line.substr(3));
    if (line.empty() || line.front() == '#') continue;

    if (line == "[still]") {  // issue 7: the head keeps still (docs/script.md)
      script.still = true;
      continue;
    }
    if (line.starts_with(kTargetOpen)) {  // a named gaze target (docs/script.md, "Gaze")
      std::size_t size = 0;
      std::vector<std::string> words = tag_words(line, kTargetOpen, size, path, line_number);
      const auto reserved = [&](const std::string& name) {
        return std::any_of(kGazeWords.begin(), kGazeWords.end(), [&](const auto& w) { return w.first == name; });
      };
      const std::optional<GazeTarget> point =
          words.size() == 4 ? parse_gaze_point({words.begin() + 1, words.end()}) : std::nullopt;
      if (size != line.size() || !line.starts_with("[target ") || !point || !valid_shot_name(words[0]) || reserved(words[0]))
        throw InputError(path, line_number, "malformed target '" + std::string(line) +
                                                "', expected [target NAME X Y Z] on a line of its own: NAME letters, digits, "
                                                "'_' or '-' (not camera, left, right, up or down), X Y Z metres from "
                                                "between the eyes, Z > 0 in front");
      if (!targets.emplace(words[0], *point).second)
        throw InputError(path, line_number, "gaze target '" + words[0] + "' is named twice");
      continue;
    }
    if (line.starts_with("[cast ") || line == "[cast]") {  // issue 8: a speaker's voice
      if (!script.lines.empty())
        throw InputError(path, line_number, "cast entries come before the dialogue");
      CastEntry entry = parse_cast(line, path, line_number);
      if (script.cast_entry(entry.name))
        throw InputError(path, line_number, "cast entry for '" + entry.name + "' given twice");
      script.cast.push_back(std::move(entry));
      continue;
    }
    if (line.starts_with("[face ") || line == "[face]") {  // issue 8: whose face the shot renders
      const std::string_view name = line.size() > 7 ? trim(line.substr(6, line.size() - 7)) : std::string_view();
      if (line.back() != ']' || !valid_speaker_name(name, path, line_number))
        throw InputError(path, line_number, "malformed face tag, expected '[face NAME]', NAME " + speaker_name_rule());
      if (script.face_line != 0) throw InputError(path, line_number, "a shot has one face: '[face NAME]' only once");
      script.face = std::string(name);
      script.face_line = line_number;
      continue;
    }
    if (line.starts_with(kPauseOpen) || line.starts_with(kGazeOpen)) {
      ScriptLine tags{};
      if (take_pauses(line, tags.pauses, path, line_number, &tags, &targets).empty()) {  // between lines
        for (const ExplicitPause& p : tags.pauses) pending_pause += p.seconds;
        // A [gaze] line applies from the end of the line before it (after the [pause] lines
        // between), or from the shot's start.
        for (PlacedGaze& g : tags.gazes) {
          if (script.lines.empty()) {
            script.opening_gaze = g.target;
            continue;
          }
          ScriptLine& before = script.lines.back();
          before.gazes.push_back({code_point_count(before.text), g.target, pending_pause});
        }
        continue;
      }
    } else if (line.front() == '[') {
      if (line.back() != ']' || !line.starts_with("[shot "))
        throw InputError(path, line_number, "malformed shot header, expected '[shot NAME]'");
      if (named || !script.lines.empty())
        throw InputError(path, line_number, "a script is one shot: '[shot NAME]' only once, before the dialogue");
      script.shot = std::string(trim(line.substr(6, line.size() - 7)));
      if (!valid_shot_name(script.shot))
        throw InputError(path, line_number, "shot name '" + script.shot + "' must be 1 to " + std::to_string(kMaxShotNameLength) +
                                                    " letters, digits, '_' or '-'");
      named = true;
      continue;
    }

    ScriptLine dialogue{{}, line_number, std::nullopt, {}, pending_pause, {}, {}, {}};
    pending_pause = 0.0;
    dialogue.speaker = take_speaker(line, path, line_number);
    if (line.front() == '{') {
      const auto close = line.find('}');
      if (close == std::string_view::npos)
        throw InputError(path, line_number, "emotion tag opened with '{' is not closed");
      dialogue.tag = parse_tag(line.substr(1, close - 1), path, line_number);
      line = trim(line.substr(close + 1));
      if (line.empty()) throw InputError(path, line_number, "emotion tag without dialogue text");
    }
    if (!named && !valid_shot_name(script.shot))
      throw InputError(path, line_number, "the file name is no valid shot name; add '[shot NAME]'");
    dialogue.text = take_pauses(line, dialogue.pauses, path, line_number, &dialogue, &targets);
    if (dialogue.text.empty()) throw InputError(path, line_number, "emotion tag without dialogue text");
    // A tag before the first word (after a [pause]) is the line's, when it has none.
    if (!dialogue.tag && !dialogue.emotion_tags.empty() && dialogue.emotion_tags.front().position == 0) {
      dialogue.tag = dialogue.emotion_tags.front().tag;
      dialogue.emotion_tags.erase(dialogue.emotion_tags.begin());
    }
    script.lines.push_back(std::move(dialogue));
  }
  if (script.lines.empty()) throw InputError(path, 0, "script has no dialogue lines");
  script.tail_pause = pending_pause;
  resolve_speakers(script);
  return script;
}

Script load_script(const std::filesystem::path& path) {
  return parse_script(read_file(path, "script file"), path.string());
}

}  // namespace mien::anim
