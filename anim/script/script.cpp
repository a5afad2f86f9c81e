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

// `text` without its [pause] tags (and, given `placed`, its mid-line {...} emotion tags, into
// placed->emotion_tags), each recorded at the code-point position it stood at; the spaces around
// a tag collapse to one, and none is left at the start.
std::string take_pauses(std::string_view text, std::vector<ExplicitPause>& pauses, const std::string& path, int line,
                        ScriptLine* placed = nullptr) {
  std::string out;
  std::size_t code_points = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const bool emotion_tag = placed && text[pos] == '{';
    if (text.substr(pos).starts_with(kPauseOpen) || emotion_tag) {
      if (emotion_tag) {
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
  const auto length = static_cast<std::size_t>(
      std::count_if(text_left.begin(), text_left.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
  for (ExplicitPause& p : pauses) p.position = std::min(p.position, length);  // a tag after the last word
  if (placed && !placed->emotion_tags.empty() && placed->emotion_tags.back().position >= length)
    throw InputError(path, line, "emotion tag with no dialogue after it");
  return text_left;
}

}  // namespace

Script parse_script(const std::string& bytes, const std::string& path) {
  Script script{path, std::filesystem::path(path).stem().string(), {}};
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
    dialogue.text = take_pauses(line, dialogue.pauses, path, line_number, &dialogue);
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
  return script;
}

Script load_script(const std::filesystem::path& path) {
  return parse_script(read_file(path, "script file"), path.string());
}

}  // namespace mien::anim
