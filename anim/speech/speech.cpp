#include "anim/speech/speech.h"

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/tsv.h"
#include "anim/base/pinyin_syllable.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace mien::anim {
namespace {

// What the child sends back, per segment: the samples and espeak's phoneme events.
struct RawEvent {
  int32_t sample;          // sample offset within the segment's espeak_Synth call
  int32_t audio_position;  // the same in ms (coarser; used when sample is absent)
  char symbol[8];
};

// ---- child side (single-threaded after fork; writes to the pipe and _exits) ----

std::vector<int16_t>* g_samples = nullptr;
std::vector<RawEvent>* g_events = nullptr;
bool g_out_of_memory = false;

// Called from espeak's C code, which an exception must not cross: a full vector stops the
// synthesis instead, and the child reports it.
int collect(short* wav, int count, espeak_EVENT* events) {
  try {
    if (wav && count > 0) g_samples->insert(g_samples->end(), wav, wav + count);
    for (espeak_EVENT* e = events; e && e->type != espeakEVENT_LIST_TERMINATED; ++e) {
      if (e->type != espeakEVENT_PHONEME) continue;
      RawEvent raw{e->sample, e->audio_position, {}};
      std::memcpy(raw.symbol, e->id.string, sizeof raw.symbol);
      g_events->push_back(raw);
    }
  } catch (const std::bad_alloc&) {
    g_out_of_memory = true;
    return 1;  // abort synthesis
  }
  return 0;  // continue synthesis
}

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n, size -= static_cast<std::size_t>(n);
  }
  return true;
}

template <class T>
void append_value(std::string& out, const T& v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

// Allocates nothing: it also reports running out of memory. Tag 'E': espeak failed; 'I': the
// input asked for what espeak does not have (a voice), an InputError in the parent.
[[noreturn]] void child_fail(int fd, std::string_view message, char tag = 'E') {
  const auto size = static_cast<uint64_t>(message.size());
  if (write_all(fd, &tag, 1) && write_all(fd, &size, sizeof size)) write_all(fd, message.data(), message.size());
  ::_exit(3);
}

// The reply is built whole and written only once every segment is spoken, so a failure on a
// later segment still reaches the parent as 'E' + message rather than behind a partial 'O' reply.
[[noreturn]] void speak_segments(int fd, const std::vector<SpeechSegment>& segments) {
  const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                     espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) child_fail(fd, "espeak_Initialize failed (is espeak-ng-data installed?)");
  espeak_SetSynthCallback(collect);
  std::vector<int16_t> samples;
  std::vector<RawEvent> events;
  g_samples = &samples, g_events = &events;
  std::string reply(1, 'O');
  append_value(reply, static_cast<int32_t>(rate));
  for (const SpeechSegment& s : segments) {
    const std::string voice =
        s.language == SpeechSegment::Language::mandarin ? std::string(kMandarinVoice) : s.voice.english;
    const std::string variant = s.voice.variant.empty() ? "" : "+" + s.voice.variant;
    if (espeak_SetVoiceByName((voice + variant).c_str()) != EE_OK)
      child_fail(fd, "espeak-ng has no voice '" + voice + "'", 'I');
    // espeak loads the voice without a variant it cannot find; its identifier then lacks it.
    const espeak_VOICE* loaded = espeak_GetCurrentVoice();
    if (!variant.empty() && !(loaded && loaded->identifier && std::string_view(loaded->identifier).ends_with(variant)))
      child_fail(fd, "espeak-ng has no voice variant '" + s.voice.variant + "' (espeak-ng-data/voices/!v)", 'I');
    espeak_SetParameter(espeakRATE, s.voice.rate, 0);
    espeak_SetParameter(espeakPITCH, s.voice.pitch, 0);
    espeak_SetParameter(espeakRANGE, Speaker::kRange, 0);
    espeak_SetParameter(espeakVOLUME, Speaker::kVolume, 0);
    espeak_SetParameter(espeakPUNCTUATION, espeakPUNCT_NONE, 0);
    samples.clear(), events.clear();
    if (!s.text.empty() &&
        espeak_Synth(s.text.c_str(), s.text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8,
                     nullptr, nullptr) != EE_OK && !g_out_of_memory)
      child_fail(fd, "espeak_Synth failed on \"" + s.text + "\"");
    if (g_out_of_memory) throw std::bad_alloc();
    append_value(reply, static_cast<uint64_t>(samples.size()));
    reply.append(reinterpret_cast<const char*>(samples.data()), samples.size() * sizeof(int16_t));
    append_value(reply, static_cast<uint64_t>(events.size()));
    reply.append(reinterpret_cast<const char*>(events.data()), events.size() * sizeof(RawEvent));
  }
  ::_exit(write_all(fd, reply.data(), reply.size()) ? 0 : 4);
}

// The child is a copy of the whole process: it must never return into the caller's code (the
// CLI's error handler, then exit()'s finalizers, which can hang in a forked copy of a threaded
// process), so every path out of it is _exit.
[[noreturn]] void child_main(int fd, const std::vector<SpeechSegment>& segments) {
  try {
    speak_segments(fd, segments);
  } catch (const std::bad_alloc&) {
    child_fail(fd, "espeak child ran out of memory (a line too long for this machine?)");
  } catch (const std::exception& e) {
    child_fail(fd, e.what());
  } catch (...) {
    child_fail(fd, "espeak child failed");
  }
}

// ---- parent side ----

class Reader {
 public:
  explicit Reader(const std::string& data) : data_(data) {}
  template <class T>
  T value() {
    T v;
    bytes(&v, sizeof v);
    return v;
  }
  void bytes(void* out, std::size_t n) {
    if (data_.size() - pos_ < n) throw std::runtime_error("speech: espeak child sent a short reply");
    if (n == 0) return;  // an empty segment (a pause alone): its vector's data() may be null
    std::memcpy(out, data_.data() + pos_, n);
    pos_ += n;
  }
  // A count of `element_size`-byte items that must still fit in the reply.
  std::size_t count(std::size_t element_size) {
    const auto n = value<uint64_t>();
    if (n > (data_.size() - pos_) / element_size) throw std::runtime_error("speech: espeak child sent a short reply");
    return static_cast<std::size_t>(n);
  }

 private:
  const std::string& data_;
  std::size_t pos_ = 0;
};

bool pinyin_token_ok(std::string_view token) {
  static constexpr std::string_view punctuation[] = {",", ".", "!", "?", ";", ":"};
  for (std::string_view p : punctuation)
    if (token == p) return true;
  return is_numbered_pinyin_syllable(token);
}

void check_segment(const SpeechSegment& s) {
  if (!(s.pause_after >= 0.0) || s.pause_after > 60.0)
    throw InputError("speech", 0, "pause_after must be 0..60 seconds, got " + std::to_string(s.pause_after));
  if (s.voice.rate < 80 || s.voice.rate > 450 || s.voice.pitch < 0 || s.voice.pitch > 100)
    throw InputError("speech", 0, "voice rate must be 80..450 words a minute and pitch 0..100, got " +
                                      std::to_string(s.voice.rate) + " and " + std::to_string(s.voice.pitch));
  if (s.language != SpeechSegment::Language::mandarin) return;
  std::size_t pos = 0;
  while (pos < s.text.size()) {
    const std::size_t end = std::min(s.text.find(' ', pos), s.text.size());
    const std::string_view token(s.text.data() + pos, end - pos);
    if (!token.empty() && !pinyin_token_ok(token))
      throw InputError("speech", 0,
                       "not a numbered pinyin syllable: '" + std::string(token) + "' in \"" + s.text + "\"");
    pos = end + 1;
  }
}

}  // namespace

std::string_view language_name(SpeechSegment::Language language) {
  return language == SpeechSegment::Language::mandarin ? "mandarin" : "english";
}

Speaker& Speaker::shared() {
  static Speaker speaker;
  return speaker;
}

std::chrono::milliseconds Speaker::reply_timeout(const std::vector<SpeechSegment>& segments) {
  std::size_t bytes = 0;
  for (const SpeechSegment& s : segments) bytes += s.text.size();
  return kBaseTimeout + kTimeoutPerByte * static_cast<long>(bytes);
}

void Speaker::check_voice(const SpeechVoice& voice) {
  // Nothing to say: the child only loads the voice for each language.
  speak({{SpeechSegment::Language::mandarin, {}, 0.0, voice}, {SpeechSegment::Language::english, {}, 0.0, voice}});
}

std::vector<SpeechVoice> load_voice_table(const std::filesystem::path& tsv) {
  std::vector<SpeechVoice> voices;
  read_tsv(tsv, "the voice table", 5, [&](const std::vector<std::string>& cols, int line) {
    SpeechVoice v;
    v.english = cols[0];
    v.variant = cols[1] == "-" ? "" : cols[1];
    const auto number = [&](const std::string& text, int low, int high) {
      int n = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), n);
      if (text.empty() || error != std::errc() || end != text.data() + text.size() || n < low || n > high)
        throw InputError(tsv.string(), line, "'" + text + "' is not a whole number from " + std::to_string(low) + " to " +
                                                 std::to_string(high));
      return n;
    };
    v.pitch = number(cols[2], 0, 100);
    v.rate = number(cols[3], 80, 450);
    voices.push_back(std::move(v));
  });
  if (voices.empty()) throw InputError(tsv.string(), 0, "the voice table has no rows");
  return voices;
}

std::vector<SpeechVoice> load_default_voice_table() {
  return load_voice_table(data_path("anim/speech/data/default_voices.tsv"));
}

Utterance Speaker::speak(const std::vector<SpeechSegment>& segments) { return speak(segments, reply_timeout(segments)); }

Utterance Speaker::speak(const std::vector<SpeechSegment>& segments, std::chrono::milliseconds timeout) {
  for (const SpeechSegment& s : segments) check_segment(s);
  std::lock_guard lock(mutex_);

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("speech: pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]), ::close(fds[1]);
    throw std::runtime_error(std::string("speech: fork: ") + std::strerror(error));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], segments);
  }
  ::close(fds[1]);
  // Closes the read end and reaps the child on every path out of here, exceptions included
  // (reply.append can throw bad_alloc), so no fd or zombie is left behind.
  struct Child {
    int fd;
    pid_t pid;
    int status = 0;
    bool reaped = false;
    int wait() {
      if (fd >= 0) ::close(fd), fd = -1;
      while (!reaped) {
        if (::waitpid(pid, &status, 0) >= 0 || errno != EINTR) reaped = true;
      }
      return status;
    }
    ~Child() { wait(); }
  } child{fds[0], pid};
  std::string reply;
  char buffer[1 << 16];
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd ready{child.fd, POLLIN, 0};
    const int polled = left.count() > 0 ? ::poll(&ready, 1, static_cast<int>(std::min<long>(left.count(), 1 << 30))) : 0;
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) {  // a child that neither answers nor exits
      ::kill(child.pid, SIGKILL);
      throw std::runtime_error("speech: espeak child gave no reply within " + std::to_string(timeout.count()) +
                               " ms; stopped it");
    }
    const ssize_t n = ::read(child.fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  const int status = child.wait();

  Reader in(reply);
  if (reply.empty()) throw std::runtime_error("speech: espeak child died without a reply");
  if (const char tag = in.value<char>(); tag == 'E' || tag == 'I') {
    std::string message(in.count(1), '\0');
    in.bytes(message.data(), message.size());
    if (tag == 'I') throw InputError("speech", 0, message);
    throw std::runtime_error("speech: " + message);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("speech: espeak child failed (status " + std::to_string(status) + ")");

  Utterance u;
  u.sample_rate = in.value<int32_t>();
  const double rate = u.sample_rate;
  for (const SpeechSegment& s : segments) {
    std::vector<int16_t> samples(in.count(sizeof(int16_t)));
    in.bytes(samples.data(), samples.size() * sizeof(int16_t));
    std::vector<RawEvent> events(in.count(sizeof(RawEvent)));
    in.bytes(events.data(), events.size() * sizeof(RawEvent));

    const std::size_t offset = u.samples.size();
    const double seg_start = offset / rate;
    const double seg_end = (offset + samples.size()) / rate;
    u.samples.insert(u.samples.end(), samples.begin(), samples.end());
    const std::string language(language_name(s.language));
    // Event times: the sample offset, or the ms position where espeak gives none; kept
    // monotonic and inside the segment's audio.
    std::vector<double> starts;
    for (const RawEvent& e : events) {
      double t = e.sample > 0 || e.audio_position == 0 ? e.sample / rate : e.audio_position / 1000.0;
      t = std::clamp(seg_start + t, seg_start, seg_end);
      if (!starts.empty()) t = std::max(t, starts.back());
      starts.push_back(t);
    }
    for (std::size_t i = 0; i < events.size(); ++i) {
      const double end = i + 1 < events.size() ? starts[i + 1] : seg_end;
      if (end <= starts[i]) continue;  // zero-length marks (a clause's final "_") carry no time
      u.phonemes.push_back({std::string(events[i].symbol, ::strnlen(events[i].symbol, sizeof events[i].symbol)),
                            language, starts[i], end});
    }
    u.segment_ends.push_back(seg_end);
    const auto pause = static_cast<std::size_t>(std::llround(s.pause_after * rate));
    if (pause > 0) {
      u.samples.insert(u.samples.end(), pause, int16_t{0});
      u.phonemes.push_back({"_", language, seg_end, (offset + samples.size() + pause) / rate});
    }
  }
  return u;
}

}  // namespace mien::anim
