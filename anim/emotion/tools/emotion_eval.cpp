// Measures the analyzer on the held-out split (id % 5 == 0) of CLUEmotion valid.jsonl:
// accuracy of the dominant emotion, the confusion matrix, and the majority-class baseline.
// Then prints the analysis of the paper's two sentences and a few English / neutral lines.
// The shipped analyzer (the trained classifier), or with --lexicon the lexicon sum without it.
//   mien_emotion_eval valid.jsonl [--lexicon] [--tau T] [--beta B] [--alpha A]
// With --lines, a labelled line file instead (anim/emotion/eval/en_emotion_lines.tsv: label, line):
// top-emotion accuracy on its emotional lines (a tie at the top is wrong) and dominant() accuracy
// on all of them, `neutral` included.
//   mien_emotion_eval --lines FILE [--lexicon]
#include <algorithm>
#include <array>
#include <cstdio>
#include <iostream>
#include <string>

#include "base/data_path.h"
#include "base/input_error.h"
#include "base/tsv.h"
#include "anim/emotion/analyzer.h"
#include "anim/emotion/tools/clue_data.h"

using namespace mien;
using namespace mien::anim;

namespace {

int eval_lines(const std::string& file, bool lexicon) {
  const EmotionAnalyzer an = lexicon ? EmotionAnalyzer::load_default_lexicon() : EmotionAnalyzer::load_default();
  int emotional = 0, top_right = 0, all = 0, dominant_right = 0;
  std::array<int, kEmotionCount + 1> count{}, right{};
  read_tsv(file, "labelled lines", 2, [&](const std::vector<std::string>& cols, int n) {
    const auto gold = emotion_from_name(cols[0]);
    if (!gold && cols[0] != "neutral") throw InputError(file, n, "unknown label '" + cols[0] + "'");
    const auto r = an.analyze(cols[1], file, n);
    std::array<double, kEmotionCount> w = r.weights;
    const auto top = static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
    std::sort(w.begin(), w.end());
    const bool strict = w[kEmotionCount - 1] - w[kEmotionCount - 2] >= 1e-9;
    const std::size_t g = gold ? static_cast<std::size_t>(*gold) : kEmotionCount;
    ++all, ++count[g];
    const bool dominant_ok = r.dominant() ? gold && *r.dominant() == *gold : !gold;
    dominant_right += dominant_ok;
    right[g] += dominant_ok;
    if (gold) ++emotional, top_right += strict && top == g;
  });
  std::printf("%s: %d lines (%d emotional), analyzer %s\n", file.c_str(), all, emotional, lexicon ? "lexicon" : "shipped");
  std::printf("  top emotion on the emotional lines: %6.2f %%\n", 100.0 * top_right / std::max(1, emotional));
  std::printf("  dominant (neutral included), all lines: %6.2f %%\n", 100.0 * dominant_right / std::max(1, all));
  for (std::size_t g = 0; g <= kEmotionCount; ++g)
    std::printf("    %-10s dominant right %d of %d\n", g < kEmotionCount ? std::string(kEmotionNames[g]).c_str() : "neutral",
                right[g], count[g]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: mien_emotion_eval --lines FILE [--lexicon] | valid.jsonl [--lexicon] [--tau T] [--beta B] [--alpha A] [--negation-scope N] [--contrast C]\n";
    return 2;
  }
  if (std::string(argv[1]) == "--lines") return argc < 3 ? 2 : eval_lines(argv[2], argc > 3 && std::string(argv[3]) == "--lexicon");
  int a = 2;
  const bool lexicon = a < argc && std::string(argv[a]) == "--lexicon";
  a += lexicon;
  EmotionAnalyzer an = lexicon ? EmotionAnalyzer::load_default_lexicon() : EmotionAnalyzer::load_default();
  for (; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    const double v = std::stod(argv[a + 1]);
    if (k == "--tau") an.params.tau = v;
    else if (k == "--beta") an.params.beta = v;
    else if (k == "--alpha") an.params.alpha = v;
    else if (k == "--negation-scope") an.params.zh_negation_scope = static_cast<int>(v);
    else if (k == "--lexicon-share") an.params.lexicon_share = v;
    else if (k == "--contrast") an.params.contrast = v, an.params.before_contrast = 1 / v;
  }
  const auto data = clue_data::read(argv[1]);
  std::array<std::array<int, kEmotionCount>, kEmotionCount> conf{};
  std::array<int, kEmotionCount> train_count{}, test_count{};
  int n = 0, correct = 0;
  double intensity_sum = 0;
  int neutral_count = 0;
  for (const auto& ex : data) {
    const auto g = static_cast<std::size_t>(ex.label);
    if (!clue_data::is_test(ex.id)) {
      ++train_count[g];
      continue;
    }
    ++test_count[g];
    const auto r = an.analyze(ex.content);
    // Top emotion: the largest of the five weights (CLUE has no neutral label); how many posts
    // the analyser calls neutral is counted beside it.
    const auto p = static_cast<std::size_t>(std::max_element(r.weights.begin(), r.weights.end()) - r.weights.begin());
    neutral_count += !r.dominant().has_value();
    ++conf[g][p];
    ++n;
    correct += p == g;
    intensity_sum += r.intensity;
  }
  std::size_t majority = 0;
  for (std::size_t c = 1; c < kEmotionCount; ++c)
    if (train_count[c] > train_count[majority]) majority = c;
  std::printf("held-out split (id %% 5 == 0): %d posts, 5 classes (like->happiness, disgust->anger)\n", n);
  std::printf("  majority class of train (%s): %6.2f %%\n", std::string(kEmotionNames[majority]).c_str(),
              100.0 * test_count[majority] / n);
  std::printf("  analyzer top emotion:            %6.2f %%   (mean intensity %.2f; %d posts dominant neutral)\n",
              100.0 * correct / n, intensity_sum / n, neutral_count);
  std::printf("  confusion (rows gold, columns predicted):\n  %-10s", "");
  for (auto nm : kEmotionNames) std::printf("%10s", std::string(nm).c_str());
  std::printf("\n");
  for (std::size_t g = 0; g < kEmotionCount; ++g) {
    std::printf("  %-10s", std::string(kEmotionNames[g]).c_str());
    for (std::size_t p = 0; p < kEmotionCount; ++p) std::printf("%10d", conf[g][p]);
    std::printf("   recall %5.1f %%\n", test_count[g] ? 100.0 * conf[g][g] / test_count[g] : 0.0);
  }
  const char* lines[] = {"今天的一天真是美好啊，我度过了一个充实而有趣的周末",
                         "这个服务真是太差了！这种态度简直让人无法忍受！",
                         "我明天上午九点去公司开会。",
                         "I am so happy to see you again!",
                         "This is not good at all.",
                         "I am terrified of the dark.",
                         "The meeting is on Tuesday at nine.",
                         "你好，我很好，展览馆，我想买雨伞",
                         "How dare you walk in here and lie to my face!",
                         "我不开心",
                         "虽然下雨了，但是我很开心",
                         "我今天很开心，但是后来我非常生气。",
                         "但是后来我非常生气。"};
  std::printf("\nexamples: weights (happiness anger sadness fear surprise), intensity\n");
  for (const char* l : lines) {
    const auto r = an.analyze(l);
    std::printf("  %.2f %.2f %.2f %.2f %.2f  neutral=%.2f i=%.2f  %s\n", r.weights[0], r.weights[1], r.weights[2],
                r.weights[3], r.weights[4], r.neutral, r.intensity, l);
  }
  return 0;
}
