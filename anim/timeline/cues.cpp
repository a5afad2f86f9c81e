#include "anim/timeline/cues.h"

#include "anim/text/utf8.h"

#include <algorithm>

namespace mien::anim {
namespace {

// True when something is said from `position` on before the next pause mark or the end, or
// back from it to the one before. ends_clause(text, i) reads from i + 1: for position 0, i wraps
// to the largest size_t and it reads from the start.
bool speech_after(std::u32string_view text, std::size_t position) { return !ends_clause(text, position - 1); }
bool speech_before(std::u32string_view text, std::size_t position) {
  return speech_after(std::u32string(text.rbegin(), text.rend()), text.size() - position);
}

// A clause with evidence of its own: one the analyser would name a dominant emotion for.
bool has_evidence(const ClauseEmotion& clause) {
  EmotionAnalysis alone;
  alone.weights = clause.weights;
  alone.neutral = clause.neutral;
  return alone.dominant().has_value();
}

// When what stands at `position` is said: the line's start for 0, else the first spoken
// segment's at or after it; none after the last.
std::optional<double> spoken_time(std::size_t position, double start, const std::vector<SpokenStart>& starts) {
  if (position == 0) return start;
  for (const SpokenStart& s : starts)
    if (s.position >= position) return s.time;
  return std::nullopt;
}

}  // namespace

std::vector<ExplicitPause> pauses_with_tag_breaks(const ScriptLine& line) {
  std::vector<ExplicitPause> pauses = line.pauses;
  if (line.emotion_tags.empty() && line.gazes.empty()) return pauses;
  const std::u32string text = decode_utf8(line.text, "", line.line_number);
  const auto add_break = [&](std::size_t position) {
    if (speech_before(text, position) && speech_after(text, position)) pauses.push_back({position, 0.0});
  };
  for (const PlacedEmotionTag& tag : line.emotion_tags) add_break(tag.position);
  for (const PlacedGaze& gaze : line.gazes) add_break(gaze.position);
  std::stable_sort(pauses.begin(), pauses.end(),
                   [](const ExplicitPause& a, const ExplicitPause& b) { return a.position < b.position; });
  return pauses;
}

std::vector<SpokenStart> spoken_starts(const std::vector<TextRun>& runs, const std::vector<SpeechSegment>& segments,
                                       const Utterance& spoken) {
  std::vector<SpokenStart> starts;
  std::size_t segment = !segments.empty() && segments.front().text.empty() ? 1 : 0;  // after a leading pause's
  std::size_t phoneme = 0;
  for (const TextRun& run : runs) {
    if (run.kind == RunKind::pause) continue;
    // Its phonemes follow the segment before it and that segment's pause.
    const double after = segment == 0 ? 0.0 : spoken.segment_ends[segment - 1];
    while (phoneme < spoken.phonemes.size() &&
           (spoken.phonemes[phoneme].start < after || is_pause_symbol(spoken.phonemes[phoneme].symbol)))
      ++phoneme;
    if (phoneme == spoken.phonemes.size()) break;
    starts.push_back({static_cast<std::size_t>(run.column - 1), spoken.phonemes[phoneme].start});
    ++segment;
  }
  return starts;
}

std::vector<TimedExpression> line_expressions(const ScriptLine& line, const EmotionAnalysis& analysis,
                                              const EmotionWeights& emotion, double intensity, double start,
                                              const std::vector<SpokenStart>& starts) {
  std::vector<TimedExpression> out{{0, start, emotion, intensity, ExpressionSource::line}};
  const auto time_of = [&](std::size_t position) { return spoken_time(position, start, starts); };
  const auto add = [&](std::size_t position, const EmotionWeights& w, double i, ExpressionSource source) {
    const std::optional<double> at = time_of(position);
    if (!at) return;
    TimedExpression& last = out.back();
    if (*at <= last.start) {  // the first clause, or keys that meet: the later one replaces it
      last = {position, last.start, w, i, source};
      return;
    }
    if (w == last.emotion && i == last.intensity) return;
    out.push_back({position, *at, w, i, source});
  };
  const std::size_t first_tag = line.emotion_tags.empty() ? SIZE_MAX : line.emotion_tags.front().position;
  if (!line.tag)
    for (const ClauseEmotion& clause : analysis.clauses)
      if (clause.begin < first_tag && has_evidence(clause)) add(clause.begin, clause.weights, clause.intensity, ExpressionSource::clause);
  for (const PlacedEmotionTag& placed : line.emotion_tags) {
    // What the tag does not give stays as it was just before it.
    const TimedExpression& before = out.back();
    add(placed.position, placed.tag.weights.value_or(before.emotion), placed.tag.intensity.value_or(before.intensity),
        ExpressionSource::tag);
  }
  return out;
}

std::vector<TimedGaze> line_gazes(const ScriptLine& line, double start, double end, const std::vector<SpokenStart>& starts) {
  std::vector<TimedGaze> out;
  for (const PlacedGaze& g : line.gazes)
    out.push_back({g.position, spoken_time(g.position, start, starts).value_or(end + g.delay), g.target});
  return out;
}

}  // namespace mien::anim
