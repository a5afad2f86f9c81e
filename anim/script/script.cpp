#include "anim/script/script.h"

#include "base/input_error.h"
#include "base/read_file.h"
#include "anim/text/utf8.h"

#include <algorithm>
#include <cctype>
#include <charconv>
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

// `text` without its [pause] tags, each recorded at the code-point position it stood at; the
// spaces around a tag collapse to one, and none is left at the start.
std::string take_pauses(std::string_view text, std::vector<ExplicitPause>& pauses, const std::string& path, int line) {
  std::string out;
  std::size_t code_points = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    if (text.substr(pos).starts_with(kPauseOpen)) {
      std::size_t size = 0;
      pauses.push_back({code_points, parse_pause_tag(text.substr(pos), size, path, line)});
      pos += size;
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
  const auto length = static_cast<std::size_t>(
      std::count_if(text_left.begin(), text_left.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
  for (ExplicitPause& p : pauses) p.position = std::min(p.position, length);  // a tag after the last word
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
    if (line.starts_with(kPauseOpen)) {
      std::vector<ExplicitPause> pauses;
      if (take_pauses(line, pauses, path, line_number).empty()) {  // a silence between lines
        for (const ExplicitPause& p : pauses) pending_pause += p.seconds;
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

    ScriptLine dialogue{{}, line_number, std::nullopt, {}, pending_pause, {}};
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
    dialogue.text = take_pauses(line, dialogue.pauses, path, line_number);
    if (dialogue.text.empty()) throw InputError(path, line_number, "emotion tag without dialogue text");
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
