// Trains anim/emotion/data/zh_emotion_classifier.tsv on the TRAIN split (id % 5 != 0) of
// CLUEmotion valid.jsonl: softmax regression over the analyzer's clause features (character
// n-grams 1-3 and their negated copies, EmotionAnalyzer::clause_features), a post being the sum
// of its clauses' features weighted as the analyzer weighs them (contrast), divided by the square
// root of the number of known features in the post (EmotionAnalyzer::analyze does the same). Features seen in fewer than MIN train posts are dropped.
// The L2 penalty is chosen by 5-fold cross-validation on the train split alone (fold
// (id / 5) % 5), then the model is fitted on the whole train split. Deterministic.
//   mien_emotion_classifier_train valid.jsonl OUT.tsv [--min-posts N] [--l2 L1,L2,...]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "anim/emotion/analyzer.h"
#include "anim/emotion/softmax_regression.h"
#include "anim/emotion/tools/clue_data.h"
#include "anim/text/utf8.h"
#include "base/temporary_file.h"

using namespace mien;
using namespace mien::anim;

namespace {

// Per clause: its weight in the post and its feature keys.
using PostFeatures = std::vector<std::pair<double, std::vector<std::string>>>;

PostFeatures post_features(const EmotionAnalyzer& an, const std::string& content, const std::string& file, int line) {
  const std::u32string text = decode_utf8(content, file, line);
  PostFeatures out;
  for (const ClauseEmotion& c : an.split_clauses(text))
    out.emplace_back(c.weight, an.clause_features(std::u32string_view(text).substr(c.begin, c.end - c.begin)));
  return out;
}

SparseExample encode(const PostFeatures& post, const std::map<std::string, std::size_t>& vocab, std::size_t label) {
  std::map<std::size_t, double> x;
  double known = 0;
  for (const auto& [weight, keys] : post)
    for (const std::string& k : keys)
      if (const auto it = vocab.find(k); it != vocab.end()) x[it->second] += weight, ++known;
  for (auto& [f, v] : x) v /= std::sqrt(known);
  return {{x.begin(), x.end()}, label};
}

std::size_t top(const std::array<double, kEmotionCount>& z) {
  return static_cast<std::size_t>(std::max_element(z.begin(), z.end()) - z.begin());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: mien_emotion_classifier_train valid.jsonl OUT.tsv [--min-posts N] [--l2 L1,L2,...]\n";
    return 2;
  }
  int min_posts = 2;  // a feature of one post only is that post's, not the emotion's
  std::vector<double> l2_grid = {1e-3, 3e-4, 1e-4, 3e-5};
  for (int a = 3; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--min-posts") {
      min_posts = std::stoi(argv[a + 1]);
    } else if (k == "--l2") {
      l2_grid.clear();
      std::stringstream list(argv[a + 1]);
      for (std::string v; std::getline(list, v, ',');) l2_grid.push_back(std::stod(v));
    } else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  // The modifiers (negators, contrast words) shape the features; the lexicons play no part.
  const EmotionAnalyzer an = EmotionAnalyzer::load_default_lexicon();
  const auto data = clue_data::read(argv[1]);
  std::vector<PostFeatures> posts;
  std::vector<std::size_t> labels, folds;
  std::map<std::string, int> post_count;
  for (const auto& ex : data) {
    if (clue_data::is_test(ex.id)) continue;
    posts.push_back(post_features(an, ex.content, argv[1], static_cast<int>(ex.id) + 1));
    labels.push_back(static_cast<std::size_t>(ex.label));
    folds.push_back(static_cast<std::size_t>((ex.id / 5) % 5));
    std::set<std::string> seen;
    for (const auto& [w, keys] : posts.back()) seen.insert(keys.begin(), keys.end());
    for (const std::string& k : seen) ++post_count[k];
  }
  std::map<std::string, std::size_t> vocab;
  for (const auto& [k, n] : post_count)
    if (n >= min_posts) vocab.emplace(k, vocab.size());
  std::vector<SparseExample> examples;
  for (std::size_t i = 0; i < posts.size(); ++i) examples.push_back(encode(posts[i], vocab, labels[i]));
  std::fprintf(stderr, "%zu train posts, %zu features (in >= %d posts)\n", examples.size(), vocab.size(), min_posts);

  // Cross-validation on the train split: the held-out split is never seen here.
  double best_l2 = l2_grid.front(), best_accuracy = -1;
  for (double l2 : l2_grid) {
    int correct = 0;
    for (std::size_t fold = 0; fold < 5; ++fold) {
      std::vector<SparseExample> fit, check;
      for (std::size_t i = 0; i < examples.size(); ++i) (folds[i] == fold ? check : fit).push_back(examples[i]);
      SoftmaxTraining settings;
      settings.l2 = l2;
      const SoftmaxModel m = train_softmax(fit, vocab.size(), settings);
      for (const SparseExample& ex : check) correct += top(m.scores(ex.features)) == ex.label;
    }
    const double accuracy = static_cast<double>(correct) / static_cast<double>(examples.size());
    std::fprintf(stderr, "  l2 %-8g cross-validated accuracy %.2f %%\n", l2, 100 * accuracy);
    if (accuracy > best_accuracy) best_accuracy = accuracy, best_l2 = l2;
  }
  SoftmaxTraining settings;
  settings.l2 = best_l2;
  const SoftmaxModel model = train_softmax(examples, vocab.size(), settings);
  std::fprintf(stderr, "chosen l2 %g -> %s\n", best_l2, argv[2]);

  write_file_atomically(argv[2], [&](std::ofstream& out) {
    out << "# Mien Chinese emotion classifier. Generated by mien_emotion_classifier_train from the\n"
           "# train split (id % 5 != 0) of CLUEmotionAnalysis2020 valid.txt (CLUEbenchmark; corpus of\n"
           "# Li, Long, Lu & Li, LREC 2016). Labels mapped like->happiness, disgust->anger.\n"
           "# Softmax regression; features in >= " << min_posts << " train posts; L2 " << best_l2
        << " chosen by 5-fold cross-validation (" << best_accuracy * 100 << " %).\n"
           "# Schema: kind<TAB>n-gram<TAB>happiness<TAB>anger<TAB>sadness<TAB>fear<TAB>surprise.\n"
           "# kind: bias (n-gram '-'), gram (a clause's character n-gram, '^' and '$' marking its ends)\n"
           "# or negated (the n-gram starting within a Chinese negator's scope). See docs/emotion.md.\n";
    char buf[32];
    auto row = [&](const std::string& kind, const std::string& key, const std::array<double, kEmotionCount>& v) {
      out << kind << '\t' << key;
      for (double x : v) {
        std::snprintf(buf, sizeof buf, "%.5g", x);  // 5 digits: far below the model's own error
        out << '\t' << buf;
      }
      out << '\n';
    };
    row("bias", "-", model.bias);
    for (const auto& [k, i] : vocab) row(k[0] == 'g' ? "gram" : "negated", k.substr(2), model.weights[i]);
  });
  return 0;
}
