#pragma once
// The script's cues within a line, timed from the speech (the first phoneme at or after where
// each applies): the expressions a line shows in turn, from the analysis of each clause and the
// mid-line emotion tags (docs/timeline.md, "Emotion within a line"), and its [gaze] targets.
#include "anim/emotion/analyzer.h"
#include "anim/script/script.h"
#include "anim/speech/speech.h"
#include "anim/text/segment.h"
#include "anim/timeline/timeline.h"

#include <vector>

namespace mien::anim {

// The line's [pause] tags, with a silence of 0 s (a break: one more espeak segment, no pause)
// where a mid-line emotion or [gaze] tag stands between two spoken words, so that its first word starts a
// segment whose time is known. A tag beside punctuation needs none: the punctuation's pause
// already starts a segment. In position order.
std::vector<ExplicitPause> pauses_with_tag_breaks(const ScriptLine& line);

// Where each spoken segment of a line begins: its first code point in the line's text and its
// first phoneme's start (seconds from the line's first sample). `segments` are the speech
// segments made from `runs` (one per Hanzi or Latin run, after an empty one when the line starts
// with a pause), `spoken` what Speaker::speak made of them.
struct SpokenStart {
  std::size_t position;
  double time;
};
std::vector<SpokenStart> spoken_starts(const std::vector<TextRun>& runs, const std::vector<SpeechSegment>& segments,
                                       const Utterance& spoken);

// The expressions `line` shows, the first at `start` (the line's emotion and intensity, or its
// first clause's), then one where each later clause with evidence of its own begins (an
// untagged line; a clause without evidence holds the expression before it) and one at each
// mid-line tag (the tag holds to the line's end). `starts` are spoken_starts moved to the shot's
// time. An expression equal to the one before it, or after the last spoken word, is left out.
std::vector<TimedExpression> line_expressions(const ScriptLine& line, const EmotionAnalysis& analysis,
                                              const EmotionWeights& emotion, double intensity, double start,
                                              const std::vector<SpokenStart>& starts);

// The line's [gaze] targets, timed (TimedGaze) from `starts` and the line's `start` and `end`.
std::vector<TimedGaze> line_gazes(const ScriptLine& line, double start, double end, const std::vector<SpokenStart>& starts);

}  // namespace mien::anim
