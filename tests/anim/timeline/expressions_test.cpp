// Emotion within a line (issue 7): clause boundaries and mid-line tags change the expression,
// timed from the speech, and no simplified AU steps more than the limit between frames.
#include "anim/timeline/cues.h"

#include <gtest/gtest.h>

#include "tests/anim/timeline/loaded_timeline_models.h"

#include <algorithm>
#include <cmath>

namespace mien::anim {
namespace {

std::optional<Emotion> dominant(const FrameState& f) {
  EmotionAnalysis a;
  a.weights = f.emotion;
  a.neutral = f.intensity > 0 ? 0.0 : 1.0;
  return a.dominant();
}

const FrameState& frame_at(const Timeline& t, double time) {
  return t.frames.at(static_cast<std::size_t>(std::floor(time * t.fps)));
}

// The first spoken phoneme that starts at or after `time`.
const PhonemeTiming& first_phoneme_from(const Timeline& t, double time) {
  for (const PhonemeTiming& p : t.audio.phonemes)
    if (!is_pause_symbol(p.symbol) && p.start >= time - 1e-9) return p;
  throw std::logic_error("no phoneme after the time");
}

double largest_au_step(const Timeline& t) {
  double largest = 0;
  for (std::size_t f = 1; f < t.frames.size(); ++f) {
    const auto a = t.frames[f - 1].simple_au.as_array(), b = t.frames[f].simple_au.as_array();
    for (std::size_t i = 0; i < a.size(); ++i) largest = std::max(largest, std::abs(a[i] - b[i]));
  }
  return largest;
}

constexpr const char* kHappyButSad = "I am so happy and glad today, but now I feel sad and lonely.";

TEST(LineExpressions, AClauseChangesTheDominantEmotionAtItsFirstPhoneme) {
  // The analyser's own reading of the two clauses, which the timeline must follow.
  const EmotionAnalysis analysis = timeline_models().analyzer.analyze(kHappyButSad);
  ASSERT_EQ(analysis.clauses.size(), 2u);
  const auto clause_dominant = [&](std::size_t c) {
    EmotionAnalysis alone;
    alone.weights = analysis.clauses[c].weights, alone.neutral = analysis.clauses[c].neutral;
    return alone.dominant();
  };
  ASSERT_EQ(clause_dominant(0), Emotion::happiness);
  ASSERT_EQ(clause_dominant(1), Emotion::sadness);

  const Timeline t = plan_timeline(timeline_models(), parse_script(std::string("[shot c]\n") + kHappyButSad + "\n", "c.script"));
  const TimedLine& line = t.lines.at(0);
  ASSERT_EQ(line.expressions.size(), 2u);
  EXPECT_EQ(line.expressions[0].source, ExpressionSource::clause);
  EXPECT_DOUBLE_EQ(line.expressions[0].start, line.start);
  EXPECT_EQ(line.expressions[0].emotion, analysis.clauses[0].weights);
  const TimedExpression& sad = line.expressions[1];
  EXPECT_EQ(sad.source, ExpressionSource::clause);
  EXPECT_EQ(sad.position, analysis.clauses[1].begin);
  EXPECT_EQ(sad.emotion, analysis.clauses[1].weights);
  EXPECT_DOUBLE_EQ(sad.intensity, analysis.clauses[1].intensity);
  // Timed from the speech: the first phoneme after the comma's pause.
  ASSERT_EQ(line.pauses.size(), 2u);  // the comma, the full stop
  EXPECT_EQ(line.pauses[0].kind, PauseKind::comma);
  EXPECT_DOUBLE_EQ(sad.start, first_phoneme_from(t, line.pauses[0].end).start);
  EXPECT_LT(sad.start - line.pauses[0].end, 0.05);

  // Happy through the first clause, sad from the second's first phoneme, easing in before it.
  EXPECT_EQ(dominant(frame_at(t, (line.start + line.pauses[0].start) / 2)), Emotion::happiness);
  EXPECT_EQ(dominant(frame_at(t, sad.start - TimelineSettings{}.emotion_transition - 0.05)), Emotion::happiness);
  EXPECT_EQ(dominant(frame_at(t, sad.start + 1.0 / t.fps)), Emotion::sadness);
  EXPECT_EQ(dominant(frame_at(t, (sad.start + line.end) / 2)), Emotion::sadness);
  const FrameState& easing = frame_at(t, sad.start - TimelineSettings{}.emotion_transition / 2);
  EXPECT_GT(easing.emotion[static_cast<int>(Emotion::sadness)], 0.1);
  EXPECT_GT(easing.emotion[static_cast<int>(Emotion::happiness)], 0.1);
  EXPECT_LE(largest_au_step(t), TimelineSettings{}.max_au_step);
}

TEST(LineExpressions, ATaggedLineHoldsItsTagAcrossClauses) {
  const Timeline t =
      plan_timeline(timeline_models(), parse_script(std::string("{anger=1} ") + kHappyButSad + "\n", "c.script"));
  ASSERT_EQ(t.lines[0].expressions.size(), 1u);
  EXPECT_EQ(t.lines[0].expressions[0].source, ExpressionSource::line);
}

TEST(LineExpressions, AClauseWithoutEvidenceHoldsTheExpressionBeforeIt) {
  const char* text = "I am so happy and glad today, and then we went to the station.";
  const EmotionAnalysis analysis = timeline_models().analyzer.analyze(text);
  ASSERT_EQ(analysis.clauses.size(), 2u);
  ASSERT_GE(analysis.clauses[1].neutral, 0.5);  // no evidence of its own
  const Timeline t = plan_timeline(timeline_models(), parse_script(std::string("[shot n]\n") + text + "\n", "n.script"));
  ASSERT_EQ(t.lines[0].expressions.size(), 1u);
  EXPECT_EQ(t.lines[0].expressions[0].emotion, analysis.clauses[0].weights);
  EXPECT_EQ(dominant(frame_at(t, t.lines[0].end - 0.2)), Emotion::happiness);
}

TEST(LineExpressions, AMidLineTagAppliesFromTheWordItStandsBefore) {
  // No punctuation: the tag breaks the line into two espeak segments, and its expression starts
  // where espeak's rendition of the words before it ends.
  const Timeline t = plan_timeline(
      timeline_models(), parse_script("[shot m]\n{happiness=1 intensity=1} I was fine {sadness=1} until you came\n", "m.script"));
  const TimedLine& line = t.lines.at(0);
  EXPECT_TRUE(line.pauses.empty());  // a break is no pause
  ASSERT_EQ(line.expressions.size(), 2u);
  const TimedExpression& tag = line.expressions[1];
  EXPECT_EQ(tag.source, ExpressionSource::tag);
  EXPECT_EQ(tag.position, 11u);
  EXPECT_DOUBLE_EQ(tag.intensity, 1.0);  // kept from before the tag
  const Utterance before = Speaker::shared().speak({{SpeechSegment::Language::english, "I was fine", 0.0}});
  EXPECT_NEAR(tag.start - line.start, before.segment_ends[0], 0.03);
  EXPECT_EQ(dominant(frame_at(t, (line.start + tag.start) / 2 - 0.2)), Emotion::happiness);
  EXPECT_EQ(dominant(frame_at(t, tag.start + 1.0 / t.fps)), Emotion::sadness);

  // Inside a run of Hanzi too: 我很好 | 你呢.
  const Timeline zh = plan_timeline(timeline_models(), parse_script("[shot z]\n{happiness=1} 我很好{fear=1}你呢\n", "z.script"));
  ASSERT_EQ(zh.lines[0].expressions.size(), 2u);
  EXPECT_EQ(zh.lines[0].expressions[1].position, 3u);
  EXPECT_EQ(zh.lines[0].pinyin, "wo3 hen3 hao3 ni3 ne5");  // the break leaves the reading alone
  const std::vector<TextRun> runs = segment_line(timeline_models().text, "我很好你呢", "z.script", 2);
  ASSERT_EQ(runs.size(), 1u);
  const std::string said = runs[0].spoken[0] + " " + runs[0].spoken[1] + " " + runs[0].spoken[2];
  const Utterance wo_hen_hao = Speaker::shared().speak({{SpeechSegment::Language::mandarin, said, 0.0}});
  EXPECT_NEAR(zh.lines[0].expressions[1].start - zh.lines[0].start, wo_hen_hao.segment_ends[0], 0.03);
  EXPECT_EQ(dominant(frame_at(zh, zh.lines[0].expressions[1].start + 1.0 / zh.fps)), Emotion::fear);

  // Beside punctuation no break is needed: the tag's expression starts after the comma's pause.
  const Timeline comma = plan_timeline(timeline_models(), parse_script("[shot p]\n{happiness=1} Fine, {anger=1} go.\n", "p.script"));
  ASSERT_EQ(comma.lines[0].pauses.size(), 2u);
  EXPECT_EQ(comma.lines[0].pauses[0].kind, PauseKind::comma);
  EXPECT_NEAR(comma.lines[0].pauses[0].end - comma.lines[0].pauses[0].start, TimelineSettings{}.comma_pause, 1e-3);
  ASSERT_EQ(comma.lines[0].expressions.size(), 2u);
  EXPECT_DOUBLE_EQ(comma.lines[0].expressions[1].start, first_phoneme_from(comma, comma.lines[0].pauses[0].end).start);
}

TEST(LineExpressions, ChangesTooCloseForTheirTransitionsKeepTheStepLimit) {
  // Full-intensity opposites a syllable apart: no transition fits, the step limit still holds,
  // and every frame's AUs are still the model's of its emotion and intensity.
  const Timeline t = plan_timeline(
      timeline_models(),
      parse_script("[shot s]\n{anger=1 intensity=1} 不{happiness=1}好{sadness=1}是{surprise=1}吗{anger=1}对\n", "s.script"));
  ASSERT_EQ(t.lines[0].expressions.size(), 5u);
  for (std::size_t k = 1; k < 5; ++k)
    EXPECT_LT(t.lines[0].expressions[k].start - t.lines[0].expressions[k - 1].start, 0.4) << k;
  const double largest = largest_au_step(t);
  EXPECT_LE(largest, TimelineSettings{}.max_au_step);
  EXPECT_GT(largest, 0.1);
  for (const FrameState& f : t.frames) {
    const SimpleAU expected = timeline_models().emotion.simple_au(f.emotion, f.intensity);
    for (std::size_t a = 0; a < 5; ++a) EXPECT_NEAR(f.simple_au.as_array()[a], expected.as_array()[a], 1e-9) << f.t;
  }
}

}  // namespace
}  // namespace mien::anim
