#include "anim/timeline/motion.h"

#include "anim/timeline/timeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace mien::anim {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// A pause phoneme at least this long inside a line is a clause end (espeak's comma and
// sentence pauses; its 12-40 ms word boundaries are not).
constexpr double kClausePause = 0.1;

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double between(double low, double high) { return low + (high - low) * uniform(); }
  double exponential(double mean) { return -mean * std::log1p(-uniform()); }

 private:
  std::mt19937_64 engine_;  // its sequence is fixed by the standard
};

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

bool is_vowel(const LipShapeTable& lips, const PhonemeTiming& p) {
  if (is_pause_symbol(p.symbol)) return false;
  const std::string& group = lips.lookup(p.language, p.symbol).group.name;
  return group == "vowel" || group == "rounded";
}

double envelope_at(const std::vector<double>& envelope, double fps, double t) {
  if (envelope.empty()) return 0.0;
  return envelope[std::clamp<std::size_t>(static_cast<std::size_t>(std::max(0.0, std::round(t * fps))), 0, envelope.size() - 1)];
}

// The loudest envelope value over a phoneme's frames.
double loudness(const PhonemeTiming& p, const std::vector<double>& envelope, double fps) {
  double loud = envelope_at(envelope, fps, (p.start + p.end) / 2);
  for (double t = p.start; t <= p.end; t += 1.0 / fps) loud = std::max(loud, envelope_at(envelope, fps, t));
  return loud;
}

// Where the eyes fixate: the line of sight and how near the fixated point lies (1 / its distance
// in metres from between the eyes: the vergence angle is nearly proportional to it, so a move
// changes it evenly).
struct Fixation {
  GazeDirection direction;
  double nearness;
};

GazeDirection mix(const GazeDirection& a, const GazeDirection& b, double u) {
  return {a.yaw + u * (b.yaw - a.yaw), a.pitch + u * (b.pitch - a.pitch)};
}
Fixation mix(const Fixation& a, const Fixation& b, double u) {
  return {mix(a.direction, b.direction, u), a.nearness + u * (b.nearness - a.nearness)};
}

// A path of directions (or fixations) that holds between moves, each a smoothstep from where the
// one before ended; sampled at increasing times.
template <class Point>
class Turns {
 public:
  explicit Turns(Point from) : at_(from), from_(from) {}
  void add(double start, double duration, Point to) {
    // A move begins where the one before has ended, so the path never jumps.
    if (!moves_.empty()) start = std::max(start, moves_.back().start + moves_.back().duration);
    moves_.push_back({start, duration, to});
    at_ = to;
  }
  const Point& last() const { return at_; }  // where the moves so far end
  Point sample(double t) {
    while (next_ < moves_.size() && moves_[next_].start + moves_[next_].duration <= t) from_ = moves_[next_++].to;
    if (next_ == moves_.size() || t <= moves_[next_].start) return from_;
    const Move& m = moves_[next_];
    return mix(from_, m.to, smoothstep((t - m.start) / m.duration));
  }

 private:
  struct Move {
    double start, duration;
    Point to;
  };
  std::vector<Move> moves_;
  Point at_, from_;
  std::size_t next_ = 0;
};

Imath::V3d point_of(const GazeTarget& target) { return {target.point[0], target.point[1], target.point[2]}; }

}  // namespace

GazeDirection gaze_direction(const GazeTarget& target, const PerformanceRig& rig, const Imath::V3d& camera) {
  const double named = rig.gaze_named_degrees * kDegree;
  switch (target.kind) {
    case GazeTarget::Kind::camera: return direction_of(camera);
    case GazeTarget::Kind::left: return {named, 0.0};
    case GazeTarget::Kind::right: return {-named, 0.0};
    case GazeTarget::Kind::up: return {0.0, named};
    case GazeTarget::Kind::down: return {0.0, -named};
    case GazeTarget::Kind::point: break;
  }
  return direction_of(point_of(target));  // the script's points lie in front (Z > 0)
}

double gaze_distance(const GazeTarget& target, const PerformanceRig& rig, const Imath::V3d& camera) {
  switch (target.kind) {
    case GazeTarget::Kind::camera: return camera.length();
    case GazeTarget::Kind::point: return point_of(target).length();
    default: return rig.gaze_named_distance_m;
  }
}

GazeDirection head_share(const GazeDirection& gaze, const PerformanceRig& rig) {
  const double amplitude = std::hypot(gaze.yaw, gaze.pitch), eye_only = rig.gaze_eye_only_degrees * kDegree;
  if (amplitude <= eye_only) return {};
  const double share = rig.gaze_head_slope * (amplitude - eye_only) / amplitude;
  return {share * gaze.yaw, share * gaze.pitch};
}

std::uint64_t shot_seed(const std::string& shot) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : shot) h = (h ^ c) * 1099511628211ull;
  return h;
}

double blink_closure(const Blink& b, double t) {
  if (t <= b.start || t >= b.end) return 0.0;
  if (t < b.shut) return smoothstep((t - b.start) / (b.shut - b.start));
  if (t <= b.open) return 1.0;
  return 1.0 - smoothstep((t - b.open) / (b.end - b.open));
}

std::vector<Blink> plan_blinks(const Timeline& timeline, const std::vector<double>& envelope, const PerformanceRig& rig,
                               const LipShapeTable& lips, std::uint64_t seed) {
  Random random(seed);
  const double fps = timeline.fps;
  // Clause ends: long pauses inside lines and each line's end.
  std::vector<double> clause_ends;
  for (const PhonemeTiming& p : timeline.audio.phonemes)
    if (is_pause_symbol(p.symbol) && p.end - p.start >= kClausePause) clause_ends.push_back(p.start);
  for (const TimedLine& l : timeline.lines) clause_ends.push_back(l.end);
  std::sort(clause_ends.begin(), clause_ends.end());
  // Loud vowels: a blink's shut moment waits until such a vowel ends.
  std::vector<std::pair<double, double>> stressed;
  for (const PhonemeTiming& p : timeline.audio.phonemes)
    if (is_vowel(lips, p) && loudness(p, envelope, fps) > rig.blink_stress_envelope) stressed.emplace_back(p.start, p.end);

  std::vector<Blink> blinks;
  const auto place = [&](double start) {
    const double duration = random.between(rig.blink_duration_min_s, rig.blink_duration_max_s);
    const double moving = std::max(duration - rig.blink_shut_s, 0.02);
    double close = rig.blink_close_share * moving;
    for (const auto& [a, b] : stressed)
      if (start + close > a && start + close < b) start = b - close;
    if (!blinks.empty() && start < blinks.back().end) start = blinks.back().end;
    const double shut = start + close, open = shut + rig.blink_shut_s;
    blinks.push_back({start, shut, open, open + moving - close});
    return start;
  };
  double last = -1e30;
  double next = random.exponential(rig.blink_gap_mean_s) + rig.blink_gap_min_s / 2;  // the first comes early-ish
  std::size_t clause = 0;
  while (true) {
    const double clause_at = clause < clause_ends.size() ? clause_ends[clause] : timeline.duration;
    if (next < clause_at && next < timeline.duration) {
      last = place(next);
      next = last + rig.blink_gap_min_s + random.exponential(rig.blink_gap_mean_s);
      continue;
    }
    if (clause >= clause_ends.size()) break;
    ++clause;
    if (clause_at - last >= rig.blink_gap_min_s && random.uniform() < rig.blink_clause_end_chance) {
      last = place(clause_at);
      next = last + rig.blink_gap_min_s + random.exponential(rig.blink_gap_mean_s);
    }
  }
  while (!blinks.empty() && blinks.back().end > timeline.duration) blinks.pop_back();
  return blinks;
}

void add_motion(Timeline& timeline, const std::vector<double>& envelope, bool still, const PerformanceRig& rig,
                const LipShapeTable& lips, const Imath::V3d& camera, const Imath::V3d& eyes_from_pivot) {
  // Two shots of one dialogue, each on another speaker's face, blink and look differently.
  const std::uint64_t seed = shot_seed(timeline.face.empty() ? timeline.shot : timeline.shot + "/" + timeline.face);
  const double fps = timeline.fps;
  const std::vector<Blink> blinks = plan_blinks(timeline, envelope, rig, lips, seed);

  // Gaze: the line of sight's path of targets (yaw, pitch from straight ahead) with saccades
  // between them; the head takes part in a large shift (head_share), after the eyes and slower.
  Random gaze_random(seed ^ 0x9e3779b97f4a7c15ull);
  // The script's [gaze] targets move the point the eyes fixate (the camera until the first):
  // a saccade to each as it applies, the small saccades and looks away around it.
  std::vector<std::pair<double, Fixation>> targets;
  for (const TimedLine& line : timeline.lines)
    for (const TimedGaze& g : line.gazes)
      targets.emplace_back(g.start, Fixation{gaze_direction(g.target, rig, camera), 1.0 / gaze_distance(g.target, rig, camera)});
  std::stable_sort(targets.begin(), targets.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Fixation centre{direction_of(camera), 1.0 / camera.length()};  // the camera
  std::size_t target = 0;  // the next target to apply
  for (; target < targets.size() && targets[target].first <= 0; ++target) centre = targets[target].second;  // held from the start
  const Fixation opening = centre;
  Turns<Fixation> gaze(opening);
  Turns<GazeDirection> head_turn(head_share(opening.direction, rig));
  // A change of fixation distance goes with the saccade: vergence changes mostly during the
  // saccade that accompanies it (Enright 1984, J. Physiol. 350: 9-31), so the distance moves over
  // the saccade's duration (our simplification of the slower vergence tail).
  const auto saccade = [&](double start, const Fixation& to) {
    const GazeDirection& from = gaze.last().direction;
    const double amplitude = std::hypot(to.direction.yaw - from.yaw, to.direction.pitch - from.pitch) / kDegree;
    gaze.add(start, (rig.gaze_saccade_base_ms + rig.gaze_saccade_ms_per_degree * amplitude) * 1e-3, to);
  };
  // A new centre of fixation: a saccade there, and the head's share of it.
  const auto shift = [&](double start, const Fixation& to) {
    saccade(start, to);
    const GazeDirection head = head_share(to.direction, rig);
    const double amplitude = std::hypot(head.yaw - head_turn.last().yaw, head.pitch - head_turn.last().pitch) / kDegree;
    if (amplitude > 0)
      head_turn.add(start + rig.gaze_head_lag_s, (rig.gaze_head_base_ms + rig.gaze_head_ms_per_degree * amplitude) * 1e-3, head);
  };
  // Each silence between two lines (a thought pause) is a look away, unless a target applies in
  // it (the script says where the eyes go); fixations fill the rest.
  std::size_t gap = 0;  // the next pause between lines: after lines[gap], before lines[gap + 1]
  constexpr double kNever = std::numeric_limits<double>::infinity();
  for (double t = gaze_random.between(rig.gaze_fixation_min_s, rig.gaze_fixation_max_s); t < timeline.duration;) {
    const double change_at = target < targets.size() ? targets[target].first : kNever;
    const double gap_at = gap + 1 < timeline.lines.size() ? timeline.lines[gap].end : kNever;
    if (change_at <= t && change_at <= gap_at) {
      centre = targets[target++].second;
      shift(change_at, centre);
      // A target at the start of a pause (a [gaze] line right after a line) replaces its look away.
      if (gap_at <= change_at && gap + 1 < timeline.lines.size() && change_at <= timeline.lines[gap + 1].start) ++gap;
      t = change_at + gaze_random.between(rig.gaze_fixation_min_s, rig.gaze_fixation_max_s);
      continue;
    }
    if (gap_at <= t) {
      const double back_at = timeline.lines[gap + 1].start;
      ++gap;
      if (change_at <= back_at) continue;  // the target's saccade replaces the look away
      const double side = gaze_random.uniform() < 0.5 ? -1.0 : 1.0;
      const double away = rig.gaze_away_degrees * kDegree;
      saccade(gap_at, {{centre.direction.yaw + side * away, centre.direction.pitch - 0.5 * away}, 1.0 / rig.gaze_away_distance_m});
      saccade(back_at, centre);
      t = back_at + gaze_random.between(rig.gaze_fixation_min_s, rig.gaze_fixation_max_s);
      continue;
    }
    const double amplitude =
        std::min(gaze_random.exponential(rig.gaze_saccade_mean_degrees), rig.gaze_saccade_max_degrees) * kDegree;
    const double direction = gaze_random.between(0.0, 2.0 * std::numbers::pi);
    saccade(t, {{centre.direction.yaw + amplitude * std::cos(direction), centre.direction.pitch + amplitude * std::sin(direction)},
                centre.nearness});
    t += gaze_random.between(rig.gaze_fixation_min_s, rig.gaze_fixation_max_s);
  }
  // A target applied after the last fixation (late in the tail).
  for (; target < targets.size() && targets[target].first < timeline.duration; ++target)
    shift(targets[target].first, targets[target].second);

  // Nods on stressed vowels.
  std::vector<std::pair<double, double>> nods;  // start, depth (radians)
  for (const PhonemeTiming& p : timeline.audio.phonemes) {
    if (!is_vowel(lips, p)) continue;
    const double loud = loudness(p, envelope, fps);
    const double start = p.start - 0.1;  // the head leads the stressed syllable (performance.json)
    if (loud > rig.blink_stress_envelope && (nods.empty() || start - nods.back().first >= rig.head_nod_gap_min_s))
      nods.emplace_back(start, rig.head_nod_degrees * loud * kDegree);
  }
  Random head_random(seed ^ 0xbf58476d1ce4e5b9ull);
  double phase[4];
  for (double& p : phase) p = head_random.between(0.0, 2.0 * std::numbers::pi);

  std::size_t b = 0, n = 0;
  const double eye_range = rig.gaze_target_max_degrees * kDegree;
  for (FrameState& f : timeline.frames) {
    const double t = f.t;
    while (b < blinks.size() && blinks[b].end <= t) ++b;
    f.blink = b < blinks.size() ? blink_closure(blinks[b], t) : 0.0;

    // The eyes hold the fixated point as the head moves (the vestibulo-ocular reflex): they turn
    // towards where it lies in the turned head's frame, from the eyes its turn about the pivot
    // has carried, within their range.
    const Fixation fixation = gaze.sample(t);
    const Imath::V3d fixated = (1.0 / fixation.nearness) * front_of(fixation.direction);  // from between the eyes
    const GazeDirection turn = head_turn.sample(t);
    const auto eyes = [&] {
      const Imath::V3d in_head =
          Head::unturn(fixated + eyes_from_pivot, f.head_pitch, f.head_yaw, f.head_roll) - eyes_from_pivot;
      const GazeDirection sight = direction_of(in_head);
      f.gaze_yaw = std::clamp(sight.yaw, -eye_range, eye_range);
      f.gaze_pitch = std::clamp(sight.pitch, -eye_range, eye_range);
      f.gaze_distance = in_head.length();
    };
    if (still) {
      f.head_pitch = f.head_yaw = f.head_roll = 0.0;
      eyes();
      continue;
    }
    double head = 0;
    for (std::size_t e = 0; e < kEmotionCount; ++e) head += f.intensity * f.emotion[e] * rig.head_emotion_degrees[e] * kDegree;
    while (n < nods.size() && nods[n].first + rig.head_nod_s <= t) ++n;
    for (std::size_t k = n; k < nods.size() && nods[k].first < t; ++k) {
      const double x = (t - nods[k].first) / rig.head_nod_s;
      head -= nods[k].second * std::sin(std::numbers::pi * x) * std::sin(std::numbers::pi * x);
    }
    const double sway = rig.head_drift_degrees * kDegree / 2;  // two sines of half the amplitude each
    constexpr double kSlow = 7.1, kFast = 4.3;                 // seconds (performance.json head_drift_degrees)
    f.head_pitch = head + turn.pitch;
    f.head_yaw = turn.yaw + sway * (std::sin(2 * std::numbers::pi * t / kSlow + phase[0]) +
                                    std::sin(2 * std::numbers::pi * t / kFast + phase[1]));
    f.head_roll = sway * (std::sin(2 * std::numbers::pi * t / kFast + phase[2]) + std::sin(2 * std::numbers::pi * t / kSlow + phase[3]));
    eyes();
  }
}

}  // namespace mien::anim
