// mien_speak: speaks one segment per argument and writes a WAV, or lists phoneme inventories.
//   mien_speak [--rate WPM] [--pitch P] OUT.wav mandarin "wan3 shang4 hao3" [english "Hello." ...]
//                                            (prints timed phonemes; rate and pitch as SpeechVoice)
//   mien_speak --inventory mandarin|english [ENGLISH_VOICE] < lines.txt   (prints "symbol count"
//                                            rows; ENGLISH_VOICE as SpeechVoice::english, e.g. en-gb)
#include "anim/speech/speech.h"
#include "anim/speech/wav.h"

#include <cstdio>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

using namespace mien::anim;

namespace {
SpeechSegment::Language parse_language(const std::string& s) {
  if (s == "mandarin") return SpeechSegment::Language::mandarin;
  if (s == "english") return SpeechSegment::Language::english;
  throw std::runtime_error("language must be mandarin or english, got " + s);
}
}  // namespace

int main(int argc, char** argv) try {
  if ((argc == 3 || argc == 4) && std::string(argv[1]) == "--inventory") {
    const auto language = parse_language(argv[2]);
    SpeechVoice voice;
    if (argc == 4) voice.english = argv[3];
    std::map<std::string, int> seen;
    std::vector<SpeechSegment> batch;
    std::string line;
    auto flush = [&] {
      if (batch.empty()) return;
      const Utterance u = Speaker::shared().speak(batch);
      for (const PhonemeTiming& p : u.phonemes) ++seen[p.symbol];
      batch.clear();
    };
    while (std::getline(std::cin, line)) {
      if (line.empty()) continue;
      batch.push_back({language, line, 0.0, voice});
      if (batch.size() == 200) flush();
    }
    flush();
    for (const auto& [symbol, count] : seen) std::printf("%-6s %6d\n", symbol.c_str(), count);
    return 0;
  }
  SpeechVoice voice;
  int first = 1;
  for (; first + 1 < argc && (std::string(argv[first]) == "--rate" || std::string(argv[first]) == "--pitch"); first += 2)
    (std::string(argv[first]) == "--rate" ? voice.rate : voice.pitch) = std::stoi(argv[first + 1]);
  if (argc - first < 3 || (argc - first) % 2 != 1) {
    std::fprintf(stderr, "usage: mien_speak [--rate WPM] [--pitch 0-100] OUT.wav LANGUAGE TEXT [LANGUAGE TEXT ...]\n"
                         "       mien_speak --inventory LANGUAGE [ENGLISH_VOICE] < lines\n");
    return 2;
  }
  std::vector<SpeechSegment> segments;
  for (int i = first + 1; i + 1 < argc; i += 2) segments.push_back({parse_language(argv[i]), argv[i + 1], 0.3, voice});
  const Utterance u = Speaker::shared().speak(segments);
  write_wav(u, argv[first]);
  std::printf("%s: %d Hz, %zu samples, %.3f s, %zu phonemes\n", argv[first], u.sample_rate, u.samples.size(),
              static_cast<double>(u.samples.size()) / u.sample_rate, u.phonemes.size());
  for (const PhonemeTiming& p : u.phonemes)
    std::printf("%-8s %-6s %.4f %.4f\n", p.language.c_str(), p.symbol.c_str(), p.start, p.end);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "mien_speak: %s\n", e.what());
  return 1;
}
