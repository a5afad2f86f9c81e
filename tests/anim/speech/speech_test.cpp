#include "base/input_error.h"
#include "anim/speech/speech.h"
#include "anim/speech/wav.h"
#include "tests/anim/speech/median_f0.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <stdexcept>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace mien;
using namespace mien::anim;
using Lang = SpeechSegment::Language;

namespace {

double duration(const Utterance& u) { return static_cast<double>(u.samples.size()) / u.sample_rate; }

int peak(const Utterance& u) {
  int p = 0;
  for (int16_t s : u.samples) p = std::max(p, std::abs(static_cast<int>(s)));
  return p;
}

double rms(const Utterance& u) {
  double sum = 0;
  for (int16_t s : u.samples) sum += (s / 32768.0) * (s / 32768.0);
  return std::sqrt(sum / u.samples.size());
}

void expect_well_timed(const Utterance& u) {
  ASSERT_FALSE(u.phonemes.empty());
  for (std::size_t i = 0; i < u.phonemes.size(); ++i) {
    const PhonemeTiming& p = u.phonemes[i];
    EXPECT_LT(p.start, p.end) << p.symbol;
    EXPECT_GE(p.start, 0.0);
    EXPECT_LE(p.end, duration(u) + 1e-9);
    if (i > 0) {
      EXPECT_GE(p.start, u.phonemes[i - 1].end - 1e-12) << "overlap at " << i;
    }
  }
}

std::vector<std::string> symbols(const Utterance& u) {
  std::vector<std::string> s;
  for (const PhonemeTiming& p : u.phonemes) s.push_back(p.symbol);
  return s;
}

}  // namespace

TEST(Speaker, WanShangHaoPhonemesAreTimedInsideTheAudio) {
  const Utterance u = Speaker::shared().speak({{Lang::mandarin, "wan3 shang4 hao3", 0.0}});
  EXPECT_EQ(u.sample_rate, 22050);
  EXPECT_GT(duration(u), 0.5);
  EXPECT_LT(duration(u), 3.0);
  expect_well_timed(u);
  // espeak's reading of the paper's example (sec. 3.4.2): w A n | s. a N | X Au
  std::vector<std::string> spoken;
  for (const std::string& s : symbols(u))
    if (!is_pause_symbol(s)) spoken.push_back(s);
  EXPECT_EQ(spoken, (std::vector<std::string>{"w", "A", "n", "s.", "a", "N", "X", "Au"}));
  for (const PhonemeTiming& p : u.phonemes) EXPECT_EQ(p.language, "mandarin");
  // Contiguous within the segment: each phoneme ends where the next begins.
  for (std::size_t i = 1; i < u.phonemes.size(); ++i)
    EXPECT_DOUBLE_EQ(u.phonemes[i - 1].end, u.phonemes[i].start);
}

TEST(Speaker, AudioIsNotSilentAndNotClipped) {
  const Utterance u = Speaker::shared().speak({{Lang::mandarin, "wan3 shang4 hao3", 0.0}});
  EXPECT_GT(peak(u), 32768 * 0.3);
  EXPECT_LT(peak(u), 32767);
  EXPECT_GT(rms(u), 0.02);
}

TEST(Speaker, EnglishWorks) {
  const Utterance u = Speaker::shared().speak({{Lang::english, "Good evening, everyone.", 0.0}});
  expect_well_timed(u);
  const auto s = symbols(u);
  EXPECT_NE(std::find(s.begin(), s.end(), "g"), s.end());
  EXPECT_NE(std::find(s.begin(), s.end(), "i:"), s.end());
  for (const PhonemeTiming& p : u.phonemes) EXPECT_EQ(p.language, "english");
  EXPECT_GT(peak(u), 32768 * 0.3);
}

TEST(Speaker, MixedSegmentsFollowEachOtherWithTheirPauses) {
  const Utterance a = Speaker::shared().speak({{Lang::mandarin, "ni3 hao3", 0.0}});
  const Utterance b = Speaker::shared().speak({{Lang::english, "Hello.", 0.0}});
  const Utterance u = Speaker::shared().speak({{Lang::mandarin, "ni3 hao3", 0.25}, {Lang::english, "Hello.", 0.1}});
  const std::size_t pause1 = std::llround(0.25 * u.sample_rate), pause2 = std::llround(0.1 * u.sample_rate);
  // The first segment starts from espeak's fresh state, as `a` did, so its samples are a's; the
  // second follows the first's state, so only its length is close to b's.
  ASSERT_GT(u.samples.size(), a.samples.size() + pause1 + pause2);
  EXPECT_TRUE(std::equal(a.samples.begin(), a.samples.end(), u.samples.begin()));
  EXPECT_NEAR(static_cast<double>(u.samples.size()), static_cast<double>(a.samples.size() + pause1 + b.samples.size() + pause2),
              0.02 * u.sample_rate);
  for (std::size_t i = u.samples.size() - pause2; i < u.samples.size(); ++i) ASSERT_EQ(u.samples[i], 0);
  // The pause is digital silence and is marked "_".
  for (std::size_t i = a.samples.size(); i < a.samples.size() + pause1; ++i) ASSERT_EQ(u.samples[i], 0);
  expect_well_timed(u);
  const double pause_start = static_cast<double>(a.samples.size()) / u.sample_rate;
  const auto p = std::find_if(u.phonemes.begin(), u.phonemes.end(),
                              [&](const PhonemeTiming& t) { return t.symbol == "_" && std::abs(t.start - pause_start) < 1e-9; });
  ASSERT_NE(p, u.phonemes.end());
  EXPECT_NEAR(p->end - p->start, 0.25, 1.0 / u.sample_rate);
  EXPECT_EQ(u.phonemes.back().language, "english");
}

TEST(Speaker, SameInputGivesIdenticalSamples) {
  const std::vector<SpeechSegment> in = {{Lang::mandarin, "wan3 shang4 hao3", 0.1}, {Lang::english, "Good evening.", 0.0}};
  const Utterance first = Speaker::shared().speak(in);
  Speaker::shared().speak({{Lang::english, "Something else in between, to disturb any state.", 0.0}});
  const Utterance second = Speaker::shared().speak(in);
  EXPECT_EQ(first.samples, second.samples);
  ASSERT_EQ(first.phonemes.size(), second.phonemes.size());
  for (std::size_t i = 0; i < first.phonemes.size(); ++i) {
    EXPECT_EQ(first.phonemes[i].symbol, second.phonemes[i].symbol);
    EXPECT_EQ(first.phonemes[i].start, second.phonemes[i].start);
    EXPECT_EQ(first.phonemes[i].end, second.phonemes[i].end);
  }
}

TEST(Speaker, RejectsWhatIsNotNumberedPinyin) {
  try {
    Speaker::shared().speak({{Lang::mandarin, "wan3 晚 hao3", 0.0}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("晚"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Speaker::shared().speak({{Lang::mandarin, "hao37", 0.0}}), InputError);
  EXPECT_THROW(Speaker::shared().speak({{Lang::english, "ok", -1.0}}), InputError);
  // The paper's sentence has a comma token, and lü / neutral tones are fine.
  EXPECT_NO_THROW(Speaker::shared().speak({{Lang::mandarin, "hao3 a5 , lü4 ma", 0.0}}));
}

std::vector<SpeechSegment> long_mandarin(int syllables) {
  SpeechSegment s{Lang::mandarin, "", 0.0};
  for (int i = 0; i < syllables; ++i) s.text += i % 2 ? "shang4 " : "wan3 ";
  return {s};
}

// A child that does not answer is stopped and reported, and the next call works.
TEST(Speaker, NoReplyWithinTheTimeoutIsReportedAndTheChildStopped) {
  try {
    Speaker::shared().speak(long_mandarin(2000), std::chrono::milliseconds(1));
    FAIL() << "expected a timeout";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("espeak child gave no reply within 1 ms"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(Speaker::shared().speak({{Lang::mandarin, "hao3", 0.0}}).samples.empty());
  EXPECT_EQ(Speaker::reply_timeout(long_mandarin(1)).count(), 60000 + 10 * 5);
}

// Out of memory in the espeak child (std::bad_alloc inside espeak's callback) used to unwind
// into the caller's code in the child, where the CLI's error handler ran and exit() hung in a
// finalizer while the parent waited. Now the child reports and _exits: run in a process of its
// own with its address space capped a little above its size, so the child runs out and the
// process must come back with an error, not with code run by the child.
TEST(Speaker, ChildOutOfMemoryIsReportedAndNeverRunsTheCallersCode) {
  Speaker::shared().speak({{Lang::mandarin, "hao3", 0.0}});  // espeak's data paged in once
  const auto escaped = std::filesystem::temp_directory_path() / ("mien_speech_escaped_" + std::to_string(::getpid()));
  std::filesystem::remove(escaped);
  const pid_t tester = ::fork();
  if (tester == 0) {
    ::alarm(120);  // a hang fails the test rather than the suite
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    const rlim_t cap = static_cast<rlim_t>(pages) * ::sysconf(_SC_PAGESIZE) + (48u << 20);
    const rlimit limit{cap, cap};
    ::setrlimit(RLIMIT_AS, &limit);
    const pid_t me = ::getpid();
    int code = 1;
    try {
      Speaker::shared().speak(long_mandarin(12000));  // about 50 minutes, 130 MB of samples
      code = 2;
    } catch (const std::runtime_error& e) {
      code = std::string(e.what()).find("ran out of memory") != std::string::npos ? 0 : 3;
    } catch (...) {
      code = 4;
    }
    if (::getpid() != me) std::ofstream(escaped) << "the espeak child ran the caller's code\n";
    ::_exit(code);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(tester, &status, 0), tester);
  EXPECT_FALSE(std::filesystem::exists(escaped));
  std::filesystem::remove(escaped);
  ASSERT_TRUE(WIFEXITED(status)) << "status " << status;
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

TEST(Wav, HeaderAndSamplesReadBack) {
  const Utterance u = Speaker::shared().speak({{Lang::mandarin, "ni3 hao3", 0.0}});
  const auto dir = std::filesystem::temp_directory_path() / ("mien_wav_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "out.wav";
  write_wav(u, file);
  std::ifstream in(file, std::ios::binary);
  std::vector<unsigned char> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(b.size(), 44 + 2 * u.samples.size());
  auto u32 = [&](std::size_t o) { return b[o] | b[o + 1] << 8 | b[o + 2] << 16 | static_cast<uint32_t>(b[o + 3]) << 24; };
  auto u16 = [&](std::size_t o) { return b[o] | b[o + 1] << 8; };
  EXPECT_EQ(std::string(b.begin(), b.begin() + 4), "RIFF");
  EXPECT_EQ(u32(4), 36 + 2 * u.samples.size());
  EXPECT_EQ(std::string(b.begin() + 8, b.begin() + 16), "WAVEfmt ");
  EXPECT_EQ(u32(16), 16u);
  EXPECT_EQ(u16(20), 1);   // PCM
  EXPECT_EQ(u16(22), 1);   // mono
  EXPECT_EQ(u32(24), 22050u);
  EXPECT_EQ(u32(28), 44100u);
  EXPECT_EQ(u16(32), 2);
  EXPECT_EQ(u16(34), 16);
  EXPECT_EQ(std::string(b.begin() + 36, b.begin() + 40), "data");
  EXPECT_EQ(u32(40), 2 * u.samples.size());
  const Utterance back = read_wav(file);
  EXPECT_EQ(back.sample_rate, u.sample_rate);
  EXPECT_EQ(back.samples, u.samples);
  // Only the renamed file is left: no temporary beside it.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  std::filesystem::remove_all(dir);
  EXPECT_THROW(write_wav(u, dir / "missing" / "x.wav"), std::runtime_error);
}

// A WAV file's bytes: a fmt chunk (format, channels, rate, bits) and a data chunk.
std::string wav_bytes(uint16_t format, uint16_t channels, uint32_t rate, uint16_t bits, const std::string& data) {
  std::string b;
  const auto u32 = [&](uint32_t v) { for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>(v >> (8 * i))); };
  const auto u16 = [&](uint16_t v) { b.push_back(static_cast<char>(v)), b.push_back(static_cast<char>(v >> 8)); };
  b += "RIFF";
  u32(static_cast<uint32_t>(36 + data.size()));
  b += "WAVEfmt ";
  u32(16), u16(format), u16(channels), u32(rate), u32(rate * channels * bits / 8), u16(static_cast<uint16_t>(channels * bits / 8)), u16(bits);
  b += "data";
  u32(static_cast<uint32_t>(data.size()));
  return b + data;
}

std::string read_error(const std::string& bytes) {
  const auto file = std::filesystem::temp_directory_path() / ("mien_wav_bad_" + std::to_string(::getpid()) + ".wav");
  std::ofstream(file, std::ios::binary) << bytes;
  std::string message;
  try {
    read_wav(file);
  } catch (const InputError& e) {
    message = e.what();
  }
  std::filesystem::remove(file);
  return message.substr(message.find(": ") + 2);
}

TEST(Wav, RecordingsIn24BitStereoAndFloatAreReadAsMono16Bit) {
  const auto file = std::filesystem::temp_directory_path() / ("mien_wav_formats_" + std::to_string(::getpid()) + ".wav");
  // 24-bit stereo: left 0.5, right 0.25 of full scale: the mix is 0.375.
  std::string frames;
  for (int i = 0; i < 4; ++i)
    for (int32_t v : {0x400000, 0x200000}) frames += std::string{char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff)};
  std::ofstream(file, std::ios::binary) << wav_bytes(1, 2, 48000, 24, frames);
  Utterance u = read_wav(file);
  EXPECT_EQ(u.sample_rate, 48000);
  EXPECT_EQ(u.samples, std::vector<int16_t>(4, 12288));
  // 32-bit float mono, clipped beyond full scale.
  std::string floats;
  for (float f : {0.5f, -1.5f, 1.0f}) floats.append(reinterpret_cast<const char*>(&f), 4);
  std::ofstream(file, std::ios::binary) << wav_bytes(3, 1, 44100, 32, floats);
  u = read_wav(file);
  EXPECT_EQ(u.samples, (std::vector<int16_t>{16384, -32768, 32767}));
  std::filesystem::remove(file);
}

TEST(Wav, MalformedFilesAreInputErrorsNamingWhatIsWrong) {
  EXPECT_EQ(read_error("RIFX0000WAVE"), "not a RIFF/WAVE file");
  EXPECT_EQ(read_error("hello"), "not a RIFF/WAVE file");
  EXPECT_EQ(read_error(wav_bytes(2, 1, 22050, 4, "abcd")), "format 2 with 4 bits is not 8/16/24/32-bit PCM or 32/64-bit float");
  EXPECT_EQ(read_error(wav_bytes(1, 1, 1000, 16, "abcd")), "sample rate 1000 Hz is outside 8000-192000 Hz");
  EXPECT_EQ(read_error(wav_bytes(1, 1, 22050, 16, "")), "no samples");
  std::string truncated = wav_bytes(1, 1, 22050, 16, std::string(100, '\0'));
  truncated.resize(truncated.size() - 10);
  EXPECT_EQ(read_error(truncated), "the 'data' chunk at byte 36 is truncated");
  EXPECT_EQ(read_error(std::string("RIFF\4\0\0\0WAVE", 12)), "no fmt chunk");
  std::string nan_sample;
  const float nan = std::nanf("");
  nan_sample.append(reinterpret_cast<const char*>(&nan), 4);
  EXPECT_EQ(read_error(wav_bytes(3, 1, 22050, 32, nan_sample)), "sample 0 is not a number");
  EXPECT_THROW(read_wav("/nonexistent/take.wav"), InputError);
}

TEST(Envelope, FollowsSpeechAndSilence) {
  const Utterance u = Speaker::shared().speak({{Lang::mandarin, "wan3 shang4 hao3", 1.0}});
  const double fps = 24;
  const int frames = static_cast<int>(std::ceil(duration(u) * fps)) + 10;
  const std::vector<double> w = amplitude_envelope(u, fps, frames);
  ASSERT_EQ(w.size(), static_cast<std::size_t>(frames));
  for (double v : w) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  const double speech_max = *std::max_element(w.begin(), w.begin() + static_cast<int>(0.9 * fps));
  EXPECT_GT(speech_max, 0.6);
  // 0.6 s into the 1 s pause the release has brought W near 0; past the audio it decays further.
  EXPECT_LT(w[static_cast<std::size_t>((duration(u) - 0.4) * fps)], 0.02);
  EXPECT_LT(w.back(), 1e-3);
}

TEST(Envelope, SteadyToneReachesOneAndSilenceStaysZero) {
  Utterance tone{8000, std::vector<int16_t>(8000), {}, {}};
  for (std::size_t i = 0; i < tone.samples.size(); ++i)
    tone.samples[i] = static_cast<int16_t>(10000 * std::sin(2 * M_PI * 200 * i / 8000.0));
  const std::vector<double> w = amplitude_envelope(tone, 25, 20);
  EXPECT_NEAR(w[12], 1.0, 0.01);
  EXPECT_LT(w[0], w[1]);  // attack is smoothed, not a jump
  EXPECT_NEAR(normalised_rms(tone, 0.5), 1.0, 0.02);
  Utterance silence{8000, std::vector<int16_t>(8000, 0), {}, {}};
  for (double v : amplitude_envelope(silence, 25, 30)) EXPECT_EQ(v, 0.0);
}

namespace {

Utterance say(Lang language, const std::string& text, const SpeechVoice& voice) {
  return Speaker::shared().speak({{language, text, 0.0, voice}});
}

}  // namespace

TEST(Voices, TwoCastVoicesDifferMeasurablyInPitch) {
  SpeechVoice low, high;
  low.pitch = 30;
  high.variant = "f3";
  high.pitch = 70;
  for (const auto& [language, text] : {std::pair{Lang::mandarin, std::string("wo3 men5 ming2 tian1 zai4 jian4 ba5 , hao3 bu5 hao3")},
                                       std::pair{Lang::english, std::string("Where were you last night? I waited for an hour.")}}) {
    const double f_low = test::median_f0(say(language, text, low)), f_high = test::median_f0(say(language, text, high));
    std::printf("%s: median F0 %.1f Hz (pitch 30) and %.1f Hz (f3, pitch 70)\n", std::string(language_name(language)).c_str(),
                f_low, f_high);
    EXPECT_GT(f_low, 60.0);
    EXPECT_GT(f_high, 1.5 * f_low);  // more than half an octave apart
  }
  // The estimate itself: a 200 Hz tone reads as 200 Hz.
  Utterance tone{22050, std::vector<int16_t>(22050), {}, {}};
  for (std::size_t i = 0; i < tone.samples.size(); ++i) tone.samples[i] = static_cast<int16_t>(8000 * std::sin(2 * M_PI * 200 * i / 22050.0));
  EXPECT_NEAR(test::median_f0(tone), 200.0, 2.0);
}

TEST(Voices, RateAndVariantChangeTheRenditionAndDefaultsAreEspeaks) {
  const std::string text = "Where were you last night? I waited for an hour.";
  SpeechVoice slow;
  slow.rate = 120;
  EXPECT_GT(duration(say(Lang::english, text, slow)), 1.3 * duration(say(Lang::english, text, {})));
  SpeechVoice varied;
  varied.variant = "m3";
  EXPECT_NE(say(Lang::english, text, varied).samples, say(Lang::english, text, {}).samples);
  // Row 0 of the default table is espeak's defaults: a script without names sounds as before.
  const std::vector<SpeechVoice> table = load_default_voice_table();
  ASSERT_GE(table.size(), 2u);
  EXPECT_EQ(say(Lang::english, text, table[0]).samples, say(Lang::english, text, {}).samples);
  for (const SpeechVoice& v : table) EXPECT_NO_THROW(Speaker::shared().check_voice(v)) << v.variant;
}

TEST(Voices, AVoiceEspeakLacksIsAnInputError) {
  SpeechVoice v;
  v.variant = "nosuch";
  EXPECT_THROW(Speaker::shared().check_voice(v), InputError);
  v = {};
  v.english = "xx-nosuch";
  try {
    say(Lang::english, "hello", v);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "speech: espeak-ng has no voice 'xx-nosuch'");
  }
}
