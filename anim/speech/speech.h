#pragma once
// Speech (paper sec. 3.4.2, "generate the audio signal from the text and sample it to get each
// syllable's time points"): segments of numbered pinyin or English are spoken by libespeak-ng
// and come back as 16-bit mono samples plus the phonemes espeak emitted, with their times.
// docs/speech.md has the method, the determinism argument and measured figures.
#include "base/input_error.h"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace mien::anim {

inline constexpr std::string_view kMandarinVoice = "cmn-latn-pinyin";
inline constexpr std::string_view kEnglishVoice = "en-us";

// How espeak speaks a segment; the defaults are Speaker's fixed settings. A speaker's voice
// (the script's cast, docs/script.md) is one of these.
struct SpeechVoice {
  int rate = 175;   // words a minute, 80-450 (espeak's range); espeak's default
  int pitch = 50;   // base pitch, 0-100; espeak's default
  // espeak-ng voice for English segments; Mandarin is always kMandarinVoice, the voice that reads
  // the numbered pinyin the text stage makes.
  std::string english = std::string(kEnglishVoice);
  // espeak-ng voice variant (a file in espeak-ng-data/voices/!v: "f3", "m1", "klatt"), applied in
  // both languages; empty: none.
  std::string variant;
};

// Voices for speakers without a cast entry: the k-th speaker of a script takes row k (mod the
// rows). Row 0 is espeak's default, so a script without names sounds as before. Schema and
// reasons: anim/speech/data/default_voices.tsv, docs/speech.md ("Voices").
std::vector<SpeechVoice> load_voice_table(const std::filesystem::path& tsv);
std::vector<SpeechVoice> load_default_voice_table();

struct SpeechSegment {
  enum class Language { mandarin, english } language;
  // mandarin: numbered pinyin syllables separated by spaces ("wan3 shang4 hao3"); the tokens
  // , . ! ? ; : may stand between syllables. english: plain text.
  std::string text;
  double pause_after;  // seconds of silence after the segment
  SpeechVoice voice = {};
};

struct PhonemeTiming {
  std::string symbol;    // espeak-ng mnemonic ("A", "s.", "tsh"); pauses begin with '_'
  std::string language;  // "mandarin" or "english"
  double start, end;     // seconds from the utterance's first sample; end > start
};

struct Utterance {
  int sample_rate = 0;
  std::vector<int16_t> samples;         // mono; includes every segment's pause_after
  std::vector<PhonemeTiming> phonemes;  // in time order, contiguous within a segment
  // Speaker::speak: seconds at which each segment's speech ends and its pause_after begins.
  std::vector<double> segment_ends;
};

std::string_view language_name(SpeechSegment::Language language);  // "mandarin" / "english"

// espeak's pause mnemonics ("_", "_:", "_!", "_|" word boundary) and our pause_after "_".
inline bool is_pause_symbol(std::string_view symbol) { return !symbol.empty() && symbol.front() == '_'; }

// The one door to libespeak-ng. espeak keeps global synthesis state (pitch flutter, filter
// memories) that espeak_Initialize does not reset, so the same text spoken twice in one process
// gives different samples. speak() therefore synthesises in a forked child that starts from the
// parent's untouched espeak state and pipes the result back: the same segments always give
// identical samples. Calls are serialised by a mutex. Throws InputError for text it cannot speak
// or a voice espeak-ng does not have, and std::runtime_error when espeak fails, the child dies or runs out of memory, or no reply
// comes within the timeout (the child is then killed).
class Speaker {
 public:
  static Speaker& shared();
  Utterance speak(const std::vector<SpeechSegment>& segments);  // with reply_timeout(segments)
  Utterance speak(const std::vector<SpeechSegment>& segments, std::chrono::milliseconds timeout);

  // kBaseTimeout plus kTimeoutPerByte for each byte of text: espeak speaks about 3 bytes of
  // text a millisecond here (docs/speech.md), so this is 30 times that, and a minute more.
  // Throws InputError("speech", 0, ...) when espeak-ng has no such English voice or variant
  // (espeak itself ignores an unknown variant silently).
  void check_voice(const SpeechVoice& voice);

  static std::chrono::milliseconds reply_timeout(const std::vector<SpeechSegment>& segments);
  static constexpr std::chrono::milliseconds kBaseTimeout{60000}, kTimeoutPerByte{10};

  // Fixed synthesis settings (espeak defaults made explicit so a changed default cannot move
  // the output; rate and pitch are the segment's SpeechVoice): pitch range 0-100, volume 0-200
  // (85, not the default 100: at 100 the paper's Mandarin sentence peaks at 0.997 of full
  // scale, at 85 at 0.954).
  static constexpr int kRange = 50, kVolume = 85;

 private:
  Speaker() = default;
  std::mutex mutex_;
};

// W(t) of eq. 17 per film frame: RMS of the samples in a window centred on frame f's time
// f / fps, over the utterance's peak RMS (5 ms hop), clamped to [0, 1], then smoothed with a
// fast attack and a slower release. frame_count values; frames past the audio are 0 before
// smoothing.
struct EnvelopeSettings {
  double window = 0.030;   // seconds; widened to one frame period when fps is lower
  double attack = 0.015;   // seconds, one-pole time constant while the level rises
  double release = 0.080;  // seconds, while it falls
};
std::vector<double> amplitude_envelope(const Utterance& audio, double fps, int frame_count,
                                       const EnvelopeSettings& settings = {});
// The unsmoothed normalised RMS at time t (seconds); the envelope's input.
double normalised_rms(const Utterance& audio, double t, double window = 0.030);

}  // namespace mien::anim
