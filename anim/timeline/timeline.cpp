#include "anim/timeline/timeline.h"

#include "base/temporary_file.h"
#include "anim/timeline/cues.h"
#include "anim/timeline/motion.h"
#include "anim/text/segment.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

namespace mien::anim {
namespace {

double pause_seconds(const TextRun& pause, const TimelineSettings& settings) {
  switch (pause.pause) {
    case PauseKind::comma: return settings.comma_pause;
    case PauseKind::sentence_end: return settings.sentence_pause;
    case PauseKind::ellipsis: return settings.ellipsis_pause;
    case PauseKind::spelled: return pause.seconds;
    case PauseKind::none: break;
  }
  return 0.0;
}

// The line's speech segments; pause_kinds[k] is what made segment k's pause_after (none: no pause).
std::vector<SpeechSegment> speech_segments(const std::vector<TextRun>& runs, const TimelineSettings& settings,
                                           std::string& pinyin, std::vector<PauseKind>& pause_kinds) {
  std::vector<SpeechSegment> segments;
  for (const TextRun& run : runs) {
    if (run.kind == RunKind::pause) {
      if (run.pause == PauseKind::spelled && run.seconds == 0) continue;  // a tag's break (cues.h)
      // A pause before anything is said ([pause] at the line's start) follows an empty segment.
      if (segments.empty()) {
        segments.push_back({SpeechSegment::Language::mandarin, {}, 0.0});
        pause_kinds.push_back(PauseKind::none);
      }
      segments.back().pause_after += pause_seconds(run, settings);
      pause_kinds.back() = std::max(pause_kinds.back(), run.pause);
      continue;
    }
    SpeechSegment segment;
    if (run.kind == RunKind::hanzi) {
      segment.language = SpeechSegment::Language::mandarin;
      // espeak says the spoken layer (sandhi, neutral tones); the line keeps the lexical pinyin.
      for (std::size_t k = 0; k < run.spoken.size(); ++k) {
        segment.text += (k ? " " : "") + run.spoken[k];
        pinyin += (pinyin.empty() ? "" : " ") + run.pinyin[k];
      }
    } else {
      segment.language = SpeechSegment::Language::english;
      segment.text = run.text;
    }
    segment.pause_after = 0.0;
    segments.push_back(std::move(segment));
    pause_kinds.push_back(PauseKind::none);
  }
  return segments;
}

constexpr double kDegree = 3.14159265358979323846 / 180.0;  // timeline.json gives angles in degrees

// Each of the script's speakers' voice, in script.speakers' order: its cast entry's fields over
// espeak's defaults, or row k of the voice table for the k-th speaker (docs/speech.md, "Voices").
// A voice espeak-ng does not have is an error naming the cast entry.
std::vector<SpeechVoice> speaker_voices(const Script& script, const std::vector<SpeechVoice>& table, Speaker& speaker) {
  std::vector<SpeechVoice> voices;
  for (std::size_t k = 0; k < script.speakers.size(); ++k) {
    const CastEntry* cast = script.cast_entry(script.speakers[k]);
    if (!cast) {
      voices.push_back(table[k % table.size()]);
      continue;
    }
    SpeechVoice voice;
    voice.english = cast->voice.value_or(voice.english);
    voice.variant = cast->variant.value_or(voice.variant);
    voice.pitch = cast->pitch.value_or(voice.pitch);
    voice.rate = cast->rate.value_or(voice.rate);
    try {
      speaker.check_voice(voice);
    } catch (const InputError& e) {
      throw InputError(script.path, cast->line_number, "cast entry for '" + cast->name + "': " + std::string(e.what()).substr(std::string_view("speech: ").size()));
    }
    voices.push_back(voice);
  }
  return voices;
}

// The sound the face speaks to: the other speakers' lines silenced, their phonemes made pauses
// (face_phonemes), so eq. 17's weight is 0 and the lips rest while the face listens.
Utterance face_audio(const Timeline& timeline) {
  Utterance own = timeline.audio;
  own.phonemes = face_phonemes(timeline);
  for (const TimedLine& line : timeline.lines) {
    if (line.speaker == timeline.face) continue;
    const auto at = [&](double t) {
      return std::min(own.samples.size(), static_cast<std::size_t>(std::llround(t * own.sample_rate)));
    };
    std::fill(own.samples.begin() + static_cast<std::ptrdiff_t>(at(line.start)),
              own.samples.begin() + static_cast<std::ptrdiff_t>(at(line.end)), int16_t{0});
  }
  return own;
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// The largest change of any simplified AU from `a` to `b`: what max_au_step bounds.
double largest_au_change(const SimpleAU& a, const SimpleAU& b) {
  const std::array<double, 5> from = a.as_array(), to = b.as_array();
  double change = 0;
  for (std::size_t u = 0; u < from.size(); ++u) change = std::max(change, std::abs(to[u] - from[u]));
  return change;
}

// Where expressions come closer than their transitions need (short clauses, tags that meet),
// the blend could step a simplified AU more than `max_step` from `previous`: then the frame goes
// only that far towards its blend, on the intensity-scaled weights (where the AUs are linear,
// so they stay the model's AUs of the frame's emotion and intensity), and catches up after.
void limit_au_step(const EmotionModel& model, const FrameState& previous, double max_step, FrameState& state) {
  const double step = largest_au_change(previous.simple_au, state.simple_au);
  if (step <= max_step) return;
  const double share = max_step / step * (1.0 - 1e-9);  // rounding must not carry it over the limit
  std::array<double, kEmotionCount> scaled{};
  double intensity = 0;
  for (std::size_t e = 0; e < kEmotionCount; ++e) {
    const double from = previous.intensity * previous.emotion[e];
    scaled[e] = from + share * (state.intensity * state.emotion[e] - from);
    intensity += scaled[e];
  }
  if (intensity > 0)
    for (std::size_t e = 0; e < kEmotionCount; ++e) state.emotion[e] = scaled[e] / intensity;
  state.intensity = intensity;
  state.simple_au = model.simple_au(state.emotion, state.intensity);
}

}  // namespace

std::string_view expression_source_name(ExpressionSource source) {
  switch (source) {
    case ExpressionSource::line: return "line";
    case ExpressionSource::clause: return "clause";
    case ExpressionSource::tag: return "tag";
  }
  return "line";
}

std::string_view gaze_kind_name(GazeTarget::Kind kind) {
  switch (kind) {
    case GazeTarget::Kind::camera: return "camera";
    case GazeTarget::Kind::left: return "left";
    case GazeTarget::Kind::right: return "right";
    case GazeTarget::Kind::up: return "up";
    case GazeTarget::Kind::down: return "down";
    case GazeTarget::Kind::point: break;
  }
  return "point";
}

std::vector<PhonemeTiming> face_phonemes(const Timeline& timeline) {
  std::vector<PhonemeTiming> own = timeline.audio.phonemes;
  for (const TimedLine& line : timeline.lines)
    if (line.speaker != timeline.face)
      for (PhonemeTiming& p : own)
        if (p.start >= line.start && p.start < line.end) p.symbol = "_";
  return own;
}

std::string_view pause_kind_name(PauseKind kind) {
  switch (kind) {
    case PauseKind::comma: return "comma";
    case PauseKind::sentence_end: return "sentence_end";
    case PauseKind::ellipsis: return "ellipsis";
    case PauseKind::spelled: return "spelled";
    case PauseKind::none: break;
  }
  return "none";
}

std::vector<Silence> long_silences(const std::vector<PhonemeTiming>& phonemes, const TimelineSettings& settings) {
  std::vector<std::pair<double, double>> spoken;
  for (const PhonemeTiming& p : phonemes)
    if (!is_pause_symbol(p.symbol) && p.end > p.start) spoken.emplace_back(p.start, p.end);
  std::sort(spoken.begin(), spoken.end());
  std::vector<Silence> silences;
  double end = spoken.empty() ? 0.0 : spoken.front().second;
  for (std::size_t i = 1; i < spoken.size(); ++i) {
    if (spoken[i].first - end >= settings.long_pause) silences.push_back({end, spoken[i].first});
    end = std::max(end, spoken[i].second);
  }
  return silences;
}

double rest_fade(const Silence& silence, const TimelineSettings& settings, double t) {
  if (t <= silence.start || t >= silence.end) return 0.0;
  const double letting_go = smoothstep((t - silence.start - settings.rest_hold) / settings.rest_ease);
  const double coming_back = smoothstep((t - (silence.end - settings.rest_return)) / settings.rest_return);
  return letting_go * (1.0 - coming_back);
}

TimelineModels TimelineModels::load_default() {
  LipShapeTable lips = LipShapeTable::load_default();
  return {TextModels::load_default(), EmotionAnalyzer::load_default(), EmotionModel::load_default(), std::move(lips),
          load_default_performance_rig(), load_default_voice_table()};
}

Timeline plan_timeline(const TimelineModels& models, const Script& script, const TimelineSettings& settings) {
  Timeline timeline{script.shot, settings.fps, settings.lip_mode, 0.0, {}, {}, {}, {}, settings.face.value_or(script.face)};
  const EmotionAnalyzer& analyzer = models.analyzer;
  Speaker& speaker = Speaker::shared();
  if (!script.has_speaker(timeline.face))
    throw InputError(script.path, 0, "no line is spoken by '" + timeline.face + "', the face asked for");
  const std::vector<SpeechVoice> voices = speaker_voices(script, models.voices, speaker);

  // One sound track, assembled as the lines are spoken: silence where nobody speaks.
  Utterance& audio = timeline.audio;
  std::optional<Resampler> resampler;  // espeak's rate to the shot's, made once
  double cursor = settings.lead_in;
  if (!settings.recordings.empty() && settings.recordings.size() != script.lines.size())
    throw InputError(script.path, 0, std::to_string(script.lines.size()) + " dialogue lines but " +
                                         std::to_string(settings.recordings.size()) + " recordings (--audio): give one a line, in order");
  for (std::size_t index = 0; index < script.lines.size(); ++index) {
    const ScriptLine& line = script.lines[index];
    TimedLine timed{line.text, line.line_number, {}, {}, 0.0, line.tag.has_value(), 0.0, 0.0, {}, {}, {}, line.speaker};
    const EmotionAnalysis analysis = analyzer.analyze(line.text, script.path, line.line_number);
    timed.emotion = line.tag && line.tag->weights ? *line.tag->weights : analysis.weights;
    timed.intensity = line.tag && line.tag->intensity ? *line.tag->intensity : analysis.intensity;

    const std::vector<TextRun> runs = segment_line(models.text, line.text, script.path, line.line_number,
                                                   pauses_with_tag_breaks(line));
    std::vector<PauseKind> pause_kinds;
    std::vector<SpeechSegment> segments = speech_segments(runs, settings, timed.pinyin, pause_kinds);
    if (std::none_of(segments.begin(), segments.end(), [](const SpeechSegment& s) { return !s.text.empty(); }))
      throw InputError(script.path, line.line_number, "line has nothing to speak");
    const auto who = std::find(script.speakers.begin(), script.speakers.end(), line.speaker) - script.speakers.begin();
    for (SpeechSegment& s : segments) s.voice = voices[static_cast<std::size_t>(who)];
    Utterance spoken = speaker.speak(segments);
    // Another English voice may say phonemes that en-us does not; the lips need each one's shape.
    for (const PhonemeTiming& p : spoken.phonemes)
      if (!is_pause_symbol(p.symbol) && !models.lips.knows(p.language, p.symbol))
        throw InputError(script.path, line.line_number,
                         "espeak-ng voice '" + segments.front().voice.english + "' says the " + p.language + " phoneme '" + p.symbol +
                             "', which has no lip shape (anim/lips/data/lip_shapes.json); cast another voice");
    std::vector<SpokenStart> starts = spoken_starts(runs, segments, spoken);
    cursor += line.pause_before;
    timed.start = cursor;
    for (std::size_t k = 0; k < segments.size(); ++k)
      if (pause_kinds[k] != PauseKind::none)
        timed.pauses.push_back({pause_kinds[k], spoken.segment_ends[k],
                                spoken.segment_ends[k] + std::llround(segments[k].pause_after * spoken.sample_rate) /
                                                             static_cast<double>(spoken.sample_rate)});
    if (!settings.recordings.empty()) {
      // The actor's take: espeak's phonemes and pauses moved onto it, and its sound.
      const LineRecording& take = settings.recordings[index];
      const Alignment alignment(spoken, take.audio, take.file, settings.alignment);
      timeline.warnings.insert(timeline.warnings.end(), alignment.warnings().begin(), alignment.warnings().end());
      const double length = static_cast<double>(take.audio.samples.size()) / take.audio.sample_rate;
      spoken.phonemes = alignment.phonemes(spoken.phonemes, length);
      for (TimedPause& p : timed.pauses) {
        p.start = std::min(alignment.to_recording(p.start), length);
        p.end = std::min(alignment.to_recording(p.end), length);
      }
      for (SpokenStart& s : starts) s.time = std::min(alignment.to_recording(s.time), length);
      spoken.samples = take.audio.samples;
      spoken.sample_rate = take.audio.sample_rate;
    }
    for (TimedPause& p : timed.pauses) p.start += cursor, p.end += cursor;
    for (SpokenStart& s : starts) s.time += cursor;
    timed.expressions = line_expressions(line, analysis, timed.emotion, timed.intensity, timed.start, starts);
    timed.end = cursor + static_cast<double>(spoken.samples.size()) / spoken.sample_rate;
    if (index == 0 && script.opening_gaze) timed.gazes.push_back({0, 0.0, *script.opening_gaze});
    for (const TimedGaze& g : line_gazes(line, timed.start, timed.end, starts)) timed.gazes.push_back(g);
    for (PhonemeTiming p : spoken.phonemes) {
      p.start += cursor;
      p.end += cursor;
      timeline.audio.phonemes.push_back(std::move(p));
    }
    cursor = timed.end + settings.line_gap;
    // The line's sound at the shot's rate, placed at its start; its timing is the line's own
    // (espeak's or the take's) at any rate.
    if (audio.sample_rate == 0) audio.sample_rate = settings.sample_rate > 0 ? settings.sample_rate : spoken.sample_rate;
    if (!resampler || resampler->in_rate() != spoken.sample_rate) resampler.emplace(spoken.sample_rate, audio.sample_rate);
    const std::vector<int16_t> samples = resampler->run(spoken.samples, resampler->out_count(spoken.samples.size()));
    const auto offset = static_cast<std::size_t>(std::llround(timed.start * audio.sample_rate));
    if (audio.samples.size() < offset + samples.size()) audio.samples.resize(offset + samples.size());
    std::copy(samples.begin(), samples.end(), audio.samples.begin() + static_cast<std::ptrdiff_t>(offset));
    timeline.lines.push_back(std::move(timed));
  }
  timeline.duration = timeline.lines.back().end + settings.tail + script.tail_pause;
  audio.samples.resize(static_cast<std::size_t>(std::llround(timeline.duration * audio.sample_rate)));

  const int frame_count = static_cast<int>(std::ceil(timeline.duration * settings.fps));
  const bool listens = std::any_of(timeline.lines.begin(), timeline.lines.end(),
                                   [&](const TimedLine& l) { return l.speaker != timeline.face; });
  std::optional<Utterance> own;  // a copy of the track only where the face listens
  if (listens) own = face_audio(timeline);
  const Utterance& spoken_by_face = own ? *own : audio;
  std::vector<double> weight = amplitude_envelope(spoken_by_face, settings.fps, frame_count);
  // The envelope's release would leave a trace of the face's last words in another's line.
  for (const TimedLine& l : timeline.lines)
    if (l.speaker != timeline.face)
      for (int f = std::max(0, static_cast<int>(std::ceil(l.start * settings.fps))); f < frame_count && f / settings.fps < l.end; ++f)
        weight[static_cast<std::size_t>(f)] = 0.0;
  const LipTrack lips(spoken_by_face.phonemes, models.lips, {}, settings.lip_mode);

  // Each expression (every line's, in turn: docs/timeline.md, "Emotion within a line") holds
  // from its start to the next one's, reached over its transition's seconds that end as it
  // begins (the face leads the voice). The blend runs on intensity-scaled weights
  // (intensity * w_e), in which the emotion model is linear, so a frame's simple AUs are exactly
  // the blend of the two expressions' and agree with its emotion and intensity; before the first
  // line the face comes from neutral (intensity 0).
  // Frames run forward in time, so the expression each blends towards only moves on: one pass
  // over them for the whole shot, not one per frame.
  // Each transition: emotion_transition, or longer where its largest AU change would step more
  // than max_au_step a frame (smoothstep's steepest slope is 1.5 over its length).
  std::vector<const TimedExpression*> keys;
  std::vector<bool> heard;  // the key is another speaker's line: the face listens to it
  for (const TimedLine& line : timeline.lines)
    for (const TimedExpression& e : line.expressions) {
      keys.push_back(&e);
      heard.push_back(line.speaker != timeline.face);
    }
  // The intensity the face shows for a key: its own, or the listener's reaction to another's.
  const auto shown = [&](std::size_t i) {
    return heard[i] ? settings.listener_reaction * keys[i]->intensity : keys[i]->intensity;
  };
  std::vector<double> transition(keys.size());
  SimpleAU before{};
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const TimedExpression& key = *keys[i];
    const SimpleAU after = models.emotion.simple_au(key.emotion, shown(i));
    const double change = largest_au_change(before, after);
    const double room = i == 0 ? key.start : key.start - keys[i - 1]->start;
    transition[i] = std::min(std::max(settings.emotion_transition, 1.5 * change / (settings.max_au_step * settings.fps)), room);
    before = after;
  }
  // When each expression is reached. A listener reacts to what it hears: its reaction to
  // another's line (or clause) begins as that is heard (the face leads only its own voice), and
  // is reached before the next key's change begins.
  std::vector<double> reached(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const double start = keys[i]->start;
    reached[i] = start;
    if (!heard[i]) continue;
    const double limit = i + 1 < keys.size() ? keys[i + 1]->start - transition[i + 1] : timeline.duration;
    reached[i] = std::max(start, std::min(start + transition[i], limit));
    transition[i] = reached[i] - start;
  }
  timeline.frames.reserve(static_cast<std::size_t>(frame_count));
  const std::vector<Silence> silences = long_silences(audio.phonemes, settings);
  std::size_t silence = 0;  // the first silence that has not ended
  std::size_t next = 1;  // the first expression whose transition has not begun
  for (int f = 0; f < frame_count; ++f) {
    const double t = f / settings.fps;
    FrameState state{};
    state.t = t;
    while (next < keys.size() && t >= reached[next] - transition[next]) ++next;
    const TimedExpression* from = next > 1 ? keys[next - 2] : nullptr;
    const TimedExpression* to = keys[next - 1];
    const double length = transition[next - 1];
    const double s = length > 0 ? smoothstep((t - (reached[next - 1] - length)) / length) : 1.0;
    const double from_intensity = from ? shown(next - 2) : 0.0;
    state.intensity = from_intensity + s * (shown(next - 1) - from_intensity);
    for (std::size_t e = 0; e < kEmotionCount; ++e) {
      const double scaled_from = from ? from_intensity * from->emotion[e] : 0.0;
      const double scaled = scaled_from + s * (shown(next - 1) * to->emotion[e] - scaled_from);
      state.emotion[e] = state.intensity > 0 ? scaled / state.intensity : to->emotion[e];
    }
    // A long silence rests the face: the emotion's mix stays, its intensity eases to 0.
    while (silence < silences.size() && silences[silence].end <= t) ++silence;
    if (silence < silences.size()) state.intensity *= 1.0 - rest_fade(silences[silence], settings, t);
    state.simple_au = models.emotion.simple_au(state.emotion, state.intensity);
    if (!timeline.frames.empty()) limit_au_step(models.emotion, timeline.frames.back(), settings.max_au_step, state);
    state.lip = lips.sample(t);
    state.speech_weight = weight[f];
    timeline.frames.push_back(state);
  }
  add_motion(timeline, weight, script.still, models.performance, models.lips,
             settings.camera_from_eyes ? Imath::V3d(*settings.camera_from_eyes)
                                       : Imath::V3d(0.0, 0.0, models.performance.gaze_camera_distance_m),
             Imath::V3d(settings.eyes_from_head_pivot.value_or(Imath::V3f(0.0f))));
  return timeline;
}

FaceAnimator::FaceAnimator(const Character& character, ExpressionRig rig, FacialActions actions,
                           PerformanceRig performance)
    : character_(character), rig_(rig), neutral_(keypoint_positions(character)),
      follows_(resolve_follows(character.follows, neutral_.index)), actions_(actions, neutral_, rig_),
      deformer_(character), rest_closure_(rest_closure(neutral_, follows_, performance)),
      jaw_(Jaw::of(character, performance)),
      eyes_(Eyes::of(character, performance)), upper_teeth_(UpperTeeth::of(character, performance)),
      tongue_(Tongue::of(character, performance)), head_(character, performance),
      lid_seal_(eyes_ ? LidSeal::of(character, performance) : std::nullopt) {}

KeypointOffsets FaceAnimator::blended_offsets(const FrameState& frame) const {
  // A blink closes the lids fully (eq. 9 with the closure at 1) on top of the expression's
  // eye_close; the facial actions keep the expression's own.
  // The lips' hold (a b p m, a pause) takes back the expression's jaw drop as it closes the lips:
  // lips cannot meet under a dropped chin, and eq. 17 replaces only the lips and the chin point,
  // so the drop (eq. 4's, its AU27 on the jaw line, and surprise's own) would stretch the lower face.
  const double jaw_free = 1.0 - std::clamp(frame.lip.hold, 0.0, 1.0);
  SimpleAU expressed = frame.simple_au;
  if (expressed.mouth_open > 0) expressed.mouth_open *= jaw_free;
  SimpleAU eyes = expressed;
  if (rig_.eye_close_gain > 0)
    eyes.eye_close += std::clamp(frame.blink, 0.0, 1.0) * (1.0 / rig_.eye_close_gain - eyes.eye_close);
  KeypointOffsets expression = expression_offsets(eyes, neutral_, rig_);
  apply_follows(follows_, expression);
  actions_.add(expressed, frame.emotion, frame.intensity, jaw_free, expression);
  KeypointOffsets lips = lip_offsets(frame.lip.mouth_open, frame.lip.mouth_rad, neutral_, rig_);
  apply_follows(follows_, lips);
  // Eq. 17, with the lips' hold overriding the speech weight: a b or a pause closes the lips
  // whatever the voice's loudness and the expression's mouth.
  return blend_speech(expression, lips, std::max(frame.speech_weight, frame.lip.hold), neutral_);
}

double FaceAnimator::jaw_angle(const KeypointOffsets& blended) const {
  if (!jaw_) return 0.0;
  return jaw_->angle_for(-blended[Keypoint::lip_lower_top].y);
}

double FaceAnimator::jaw_angle(const FrameState& frame) const { return jaw_angle(blended_offsets(frame)); }

KeypointOffsets FaceAnimator::skin_offsets(const FrameState& frame, double& angle) const {
  KeypointOffsets offsets = blended_offsets(frame);
  // What the rest closure and the jaw add, on the leaders; the followers follow the sum
  // (apply_follows is linear), so what the facial actions gave them directly is kept.
  KeypointOffsets delta = rest_closure_;
  angle = jaw_angle(offsets);
  if (jaw_) jaw_->carry_keypoints(offsets, angle, delta);
  if (upper_teeth_) upper_teeth_->draw_lower_lip(frame.lip.teeth, neutral_, offsets, delta);
  if (eyes_) eyes_->follow_pitch(frame.gaze_pitch, frame.blink, delta);
  apply_follows(follows_, delta);
  offsets += delta;
  return offsets;
}

KeypointOffsets FaceAnimator::skin_offsets(const FrameState& frame) const {
  double angle = 0;
  return skin_offsets(frame, angle);
}

std::vector<Imath::V3f> FaceAnimator::pose_to_jaw(const FrameState& frame) const {
  double angle = 0;
  const KeypointOffsets offsets = skin_offsets(frame, angle);
  std::vector<Imath::V3f> positions;
  deformer_.deform(offsets, positions);
  if (jaw_) jaw_->move_vertices(angle, positions);
  return positions;
}

std::array<Imath::V3f, 2> FaceAnimator::seal_views(const FrameState& frame, const std::optional<Imath::V3f>& camera) const {
  std::array<Imath::V3f, 2> views;
  views.fill(Head::view_direction(frame.head_pitch, frame.head_yaw));
  if (!camera) return views;
  // The camera's point in the head before it turns: each eye is seen along the line from it
  // (half a metre off, the eyes stand a few degrees apart in it, and off the head's axis).
  const Imath::V3f from = head_.unturned(*camera, frame.head_pitch, frame.head_yaw, frame.head_roll);
  for (std::size_t side = 0; side < views.size(); ++side)
    if (const auto& eye = lid_seal_->eye(side)) views[side] = (eye->margins.pivot() - from).normalized();
  return views;
}

std::vector<std::pair<int, Imath::V3f>> FaceAnimator::lid_seal_offsets(const FrameState& frame,
                                                                       const std::optional<Imath::V3f>& camera) const {
  if (!lid_seal_ || !(frame.blink > 0)) return {};
  // Measured on the skin with the eyes turned (the lids close over the cornea where it is); the
  // seal moves neither the eyeballs nor the tongue.
  std::vector<Imath::V3f> positions = pose_to_jaw(frame);
  eyes_->move_vertices(eye_turns(frame), positions);
  return lid_seal_->offsets(frame.blink, seal_views(frame, camera), positions);
}

EyeTurns FaceAnimator::eye_turns(const FrameState& frame) const {
  const GazeDirection gaze{frame.gaze_yaw, frame.gaze_pitch};
  return eyes_ ? eyes_->turns(gaze, frame.gaze_distance) : EyeTurns{gaze, gaze};
}

Tongue::Motion FaceAnimator::tongue_motion(const FrameState& frame) const {
  return tongue_.value().motion(frame.lip.tongue_tip, frame.lip.tongue_low, pose_to_jaw(frame));
}

std::vector<Imath::V3f> FaceAnimator::pose(const FrameState& frame, const std::optional<Imath::V3f>& camera) const {
  std::vector<Imath::V3f> positions = pose_to_jaw(frame);
  if (tongue_) tongue_->move_vertices(frame.lip.tongue_tip, frame.lip.tongue_low, positions);
  if (eyes_) eyes_->move_vertices(eye_turns(frame), positions);
  if (lid_seal_ && frame.blink > 0)
    for (const auto& [v, offset] : lid_seal_->offsets(frame.blink, seal_views(frame, camera), positions)) positions[v] += offset;
  head_.move_vertices(frame.head_pitch, frame.head_yaw, frame.head_roll, positions);
  return positions;
}

double FaceAnimator::lip_gap(const std::vector<Imath::V3f>& positions) const {
  return (positions[character_.keypoint(Keypoint::lip_upper_low)] - positions[character_.keypoint(Keypoint::lip_lower_top)]).length() /
         neutral_.measures.H;
}

FrameState frame_state_from_json(const nlohmann::json& f) {
  FrameState s{};
  s.t = f.at("t");
  for (std::size_t e = 0; e < kEmotionCount; ++e) s.emotion[e] = f.at("emotion").at(std::string(kEmotionNames[e]));
  s.intensity = f.at("intensity");
  const nlohmann::json& au = f.at("simple_au");
  s.simple_au.mouth_open = au.at("mouth_open");
  s.simple_au.mouth_curve = au.at("mouth_curve");
  s.simple_au.eye_close = au.at("eye_close");
  s.simple_au.brow_raise = au.at("brow_raise");
  s.simple_au.brow_close = au.at("brow_close");
  const nlohmann::json& lip = f.at("lip");
  s.lip.mouth_open = lip.at("mouth_open");
  s.lip.mouth_rad = lip.at("mouth_rad");
  s.lip.hold = lip.at("hold");
  s.lip.teeth = lip.at("teeth");
  s.lip.tongue_tip = lip.at("tongue_tip");
  s.lip.tongue_low = lip.at("tongue_low");
  s.speech_weight = f.at("speech_weight");
  s.blink = f.at("blink");
  s.gaze_yaw = f.at("gaze").at("yaw").get<double>() * kDegree;
  s.gaze_pitch = f.at("gaze").at("pitch").get<double>() * kDegree;
  s.gaze_distance = f.at("gaze").at("distance").get<double>();
  s.head_pitch = f.at("head").at("pitch").get<double>() * kDegree;
  s.head_yaw = f.at("head").at("yaw").get<double>() * kDegree;
  s.head_roll = f.at("head").at("roll").get<double>() * kDegree;
  return s;
}

void write_timeline_json(const Timeline& timeline, const std::vector<double>& lip_gaps,
                         const std::filesystem::path& file) {
  using nlohmann::json;
  if (lip_gaps.size() != timeline.frames.size())
    throw std::invalid_argument("write_timeline_json: one lip gap per frame expected");
  const auto emotion_json = [](const EmotionWeights& w) {
    json e = json::object();
    for (std::size_t i = 0; i < kEmotionCount; ++i) e[std::string(kEmotionNames[i])] = w[i];
    return e;
  };
  const auto pauses_json = [](const std::vector<TimedPause>& pauses) {
    json list = json::array();
    for (const TimedPause& p : pauses) list.push_back({{"kind", pause_kind_name(p.kind)}, {"start", p.start}, {"end", p.end}});
    return list;
  };
  const auto expressions_json = [&](const std::vector<TimedExpression>& expressions) {
    json list = json::array();
    for (const TimedExpression& e : expressions)
      list.push_back({{"position", e.position}, {"start", e.start}, {"emotion", emotion_json(e.emotion)},
                      {"intensity", e.intensity}, {"source", expression_source_name(e.source)}});
    return list;
  };
  const auto gazes_json = [](const std::vector<TimedGaze>& gazes) {
    json list = json::array();
    for (const TimedGaze& g : gazes) {
      json entry = {{"position", g.position}, {"start", g.start}, {"target", gaze_kind_name(g.target.kind)}};
      if (g.target.kind == GazeTarget::Kind::point) entry["point"] = g.target.point;
      list.push_back(entry);
    }
    return list;
  };
  // Streamed an element at a time, one per line: a whole-shot JSON tree would cost about a
  // kilobyte per frame, more than the shot itself.
  const auto array = [](std::ofstream& out, const char* key, std::size_t count, const auto& element) {
    out << " \"" << key << "\": [";
    for (std::size_t i = 0; i < count; ++i) out << (i ? ",\n  " : "\n  ") << element(i).dump();
    out << (count ? "\n ]" : "]");
  };
  write_file_atomically(file, [&](std::ofstream& out) {
    out << "{\n \"shot\": " << json(timeline.shot).dump() << ",\n \"face\": " << json(timeline.face).dump()
        << ",\n \"fps\": " << json(timeline.fps).dump()
        << ",\n \"lip_mode\": " << json(lip_mode_name(timeline.lip_mode)).dump()
        << ",\n \"duration\": " << json(timeline.duration).dump() << ",\n";
    array(out, "lines", timeline.lines.size(), [&](std::size_t i) {
      const TimedLine& l = timeline.lines[i];
      return json{{"text", l.text}, {"line", l.line_number}, {"pinyin", l.pinyin},
                  {"emotion", emotion_json(l.emotion)}, {"intensity", l.intensity},
                  {"emotion_source", l.tagged ? "tag" : "analysis"},
                  {"start", l.start}, {"end", l.end}, {"pauses", pauses_json(l.pauses)},
                  {"expressions", expressions_json(l.expressions)}, {"gazes", gazes_json(l.gazes)}, {"speaker", l.speaker}};
    });
    out << ",\n";
    array(out, "phonemes", timeline.audio.phonemes.size(), [&](std::size_t i) {
      const PhonemeTiming& p = timeline.audio.phonemes[i];
      return json{{"symbol", p.symbol}, {"language", p.language}, {"start", p.start}, {"end", p.end}};
    });
    out << ",\n";
    array(out, "frames", timeline.frames.size(), [&](std::size_t f) {
      const FrameState& s = timeline.frames[f];
      return json{{"frame", f + 1}, {"t", s.t}, {"emotion", emotion_json(s.emotion)}, {"intensity", s.intensity},
                  {"simple_au", {{"mouth_open", s.simple_au.mouth_open}, {"mouth_curve", s.simple_au.mouth_curve},
                                 {"eye_close", s.simple_au.eye_close}, {"brow_raise", s.simple_au.brow_raise},
                                 {"brow_close", s.simple_au.brow_close}}},
                  {"lip", {{"mouth_open", s.lip.mouth_open}, {"mouth_rad", s.lip.mouth_rad}, {"hold", s.lip.hold},
                           {"teeth", s.lip.teeth}, {"tongue_tip", s.lip.tongue_tip}, {"tongue_low", s.lip.tongue_low}}},
                  {"speech_weight", s.speech_weight}, {"lip_gap", lip_gaps[f]}, {"blink", s.blink},
                  {"gaze", {{"yaw", s.gaze_yaw / kDegree}, {"pitch", s.gaze_pitch / kDegree}, {"distance", s.gaze_distance}}},
                  {"head", {{"pitch", s.head_pitch / kDegree}, {"yaw", s.head_yaw / kDegree}, {"roll", s.head_roll / kDegree}}}};
    });
    out << "\n}\n";
  });
}

}  // namespace mien::anim
