// Trains anim/emotion/data/zh_emotion_classifier.tsv on the TRAIN split (id % 5 != 0) of
// CLUEmotion valid.jsonl: softmax regression over the analyzer's clause features (character
// n-grams 1-3 and their negated copies, EmotionAnalyzer::clause_features), a post being the sum
// of its clauses' features weighted as the analyzer weighs them (contrast), divided by the square
// root of the number of known features in the post (EmotionAnalyzer::analyze does the same). Features seen in fewer than MIN train posts are dropped.
// With --nb-power P (NB-weighted, Wang & Manning 2012) each weight of feature f for class c is
// |r_fc|^P times a penalised parameter, r being the naive-Bayes log-count ratio of f for c against
// the other classes on the posts fitted, so a feature that tells one class from the rest may take
// a large weight for it at little cost; P = 0 (the default) is the plain regression. The L2
// penalty, P and the Chinese lexicon's share in the logits are chosen together by 5-fold
// cross-validation on the train split alone (fold (id / 5) % 5; the lexicon recounted without
// each fold), then the model is fitted on the whole train split (docs/emotion.md, "Classifier").
// Deterministic.
//   mien_emotion_classifier_train valid.jsonl OUT.tsv [--min-posts N] [--l2 L1,L2,...] [--lexicon-share S1,S2,...]
//                                 [--nb-power P1,P2,...]
#include <cmath>
#include <filesystem>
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
#include "anim/emotion/tools/zh_lexicon_counts.h"
#include "base/data_path.h"
#include "base/temporary_file.h"

#include <unistd.h>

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

// The scale of each weight is |r|^power (power 0: the plain softmax regression).
SoftmaxModel fit(const std::vector<SparseExample>& examples, std::size_t feature_count, double l2, double power) {
  SoftmaxTraining settings;
  settings.l2 = l2;
  settings.scale = log_count_ratios(examples, feature_count);
  for (double& r : settings.scale) r = std::pow(std::abs(r), power);
  return train_softmax(examples, feature_count, settings);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: mien_emotion_classifier_train valid.jsonl OUT.tsv [--min-posts N] [--l2 L1,L2,...] [--lexicon-share S1,S2,...] [--nb-power P1,P2,...]\n";
    return 2;
  }
  int min_posts = 2;  // a feature of one post only is that post's, not the emotion's
  std::vector<double> l2_grid = {1e-3, 3e-4, 1e-4, 3e-5};
  // The Chinese lexicon's evidence share in the logits (AnalyzerParams::lexicon_share).
  std::vector<double> share_grid = {0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.75, 1};
  // The power of the naive-Bayes scale |r|^power (0: no scaling, 1: Wang & Manning's). 0 by
  // default: NB-weighted models cross-validate a point better on CLUE but read clear lines worse
  // (the angry paper sentence a quarter happy, 今天真是美好啊 sad; docs/emotion.md).
  std::vector<double> power_grid = {0};
  for (int a = 3; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--min-posts") {
      min_posts = std::stoi(argv[a + 1]);
    } else if (k == "--l2" || k == "--lexicon-share" || k == "--nb-power") {
      std::vector<double>& grid = k == "--l2" ? l2_grid : k == "--nb-power" ? power_grid : share_grid;
      grid.clear();
      std::stringstream list(argv[a + 1]);
      for (std::string v; std::getline(list, v, ',');) grid.push_back(std::stod(v));
    } else {
      std::cerr << "unknown option " << k << "\n";
      return 2;
    }
  }
  // The modifiers (negators, contrast words) shape the features; the lexicons play no part in them.
  const EmotionAnalyzer an = EmotionAnalyzer::load_default_lexicon();
  const auto data = clue_data::read(argv[1]);
  std::vector<PostFeatures> posts;
  std::vector<std::size_t> labels, folds;
  std::map<std::string, int> post_count;
  std::vector<const clue_data::Example*> train;
  for (const auto& ex : data) {
    if (clue_data::is_test(ex.id)) continue;
    train.push_back(&ex);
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

  // The lexicon's evidence of each train post, from a lexicon counted on the other four folds
  // (mien_emotion_train's rule, its minimum of 3 posts): the evidence the analyzer adds to the
  // classifier's logits, measured as it would be on unseen posts.
  std::vector<std::array<double, kEmotionCount>> other_evidence(posts.size()), zh_evidence(posts.size());
  for (std::size_t fold = 0; fold < 5; ++fold) {
    std::vector<const clue_data::Example*> part;
    for (std::size_t i = 0; i < train.size(); ++i)
      if (folds[i] != fold) part.push_back(train[i]);
    const auto lexicon = std::filesystem::temp_directory_path() /
                         ("mien_fold_lexicon." + std::to_string(::getpid()) + "." + std::to_string(fold) + ".tsv");
    clue_data::write_zh_lexicon(part, 3, argv[1], lexicon);
    const auto d = [](const char* f) { return data_path(std::string("anim/emotion/data/") + f); };
    const EmotionAnalyzer fold_lexicon = EmotionAnalyzer::load(lexicon, d("en_emotion_lexicon.tsv"), d("emotion_modifiers.tsv"));
    std::filesystem::remove(lexicon);
    for (std::size_t i = 0; i < train.size(); ++i) {
      if (folds[i] != fold) continue;
      const EmotionAnalysis a = fold_lexicon.analyze(train[i]->content);
      for (const ClauseEmotion& c : a.clauses)
        for (std::size_t e = 0; e < kEmotionCount; ++e) zh_evidence[i][e] += c.weight * c.zh_evidence[e];
      for (std::size_t e = 0; e < kEmotionCount; ++e) other_evidence[i][e] = a.evidence[e] - zh_evidence[i][e];
    }
  }

  // Cross-validation on the train split: the held-out split is never seen here. Each L2 penalty
  // and lexicon share is scored on the logits the analyzer would compute (EmotionAnalyzer::finish):
  // the classifier's, plus beta times the other evidence (English, symbols) and the share times
  // the Chinese lexicon's.
  const double beta = an.params.beta;
  double best_l2 = l2_grid.front(), best_share = share_grid.front(), best_power = power_grid.front(), best_accuracy = -1;
  for (double power : power_grid)
  for (double l2 : l2_grid) {
    std::vector<std::array<double, kEmotionCount>> logits(examples.size());
    for (std::size_t fold = 0; fold < 5; ++fold) {
      std::vector<SparseExample> part;
      for (std::size_t i = 0; i < examples.size(); ++i)
        if (folds[i] != fold) part.push_back(examples[i]);
      const SoftmaxModel m = fit(part, vocab.size(), l2, power);
      for (std::size_t i = 0; i < examples.size(); ++i)
        if (folds[i] == fold) logits[i] = m.scores(examples[i].features);
    }
    for (double share : share_grid) {
      int correct = 0;
      for (std::size_t i = 0; i < examples.size(); ++i) {
        std::array<double, kEmotionCount> z = logits[i];
        for (std::size_t e = 0; e < kEmotionCount; ++e) z[e] += beta * (other_evidence[i][e] + share * zh_evidence[i][e]);
        correct += top(z) == examples[i].label;
      }
      const double accuracy = static_cast<double>(correct) / static_cast<double>(examples.size());
      std::fprintf(stderr, "  NB power %-4g l2 %-8g lexicon share %-5g cross-validated accuracy %.2f %%\n", power, l2, share,
                   100 * accuracy);
      if (accuracy > best_accuracy) best_accuracy = accuracy, best_l2 = l2, best_share = share, best_power = power;
    }
  }
  const SoftmaxModel model = fit(examples, vocab.size(), best_l2, best_power);
  std::fprintf(stderr, "chosen NB power %g, l2 %g, lexicon share %g -> %s\n", best_power, best_l2, best_share, argv[2]);

  write_file_atomically(argv[2], [&](std::ofstream& out) {
    out << "# Mien Chinese emotion classifier. Generated by mien_emotion_classifier_train from the\n"
           "# train split (id % 5 != 0) of CLUEmotionAnalysis2020 valid.txt (CLUEbenchmark; corpus of\n"
           "# Li, Long, Lu & Li, LREC 2016). Labels mapped like->happiness, disgust->anger.\n"
           "# Softmax regression; features in >= " << min_posts << " train posts; L2 " << best_l2
        << ", NB power " << best_power << " and lexicon share " << best_share << " chosen by 5-fold cross-validation (" << best_accuracy * 100 << " %).\n"
           "# Schema: kind<TAB>n-gram<TAB>happiness<TAB>anger<TAB>sadness<TAB>fear<TAB>surprise.\n"
           "# kind: bias (n-gram '-'), fusion (n-gram lexicon_share: the share of the Chinese lexicon's\n"
           "# evidence added to each emotion's logit), gram (a clause's character n-gram, '^' and '$'\n"
           "# marking its ends) or negated (the n-gram starting within a Chinese negator's scope).\n"
           "# See docs/emotion.md.\n";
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
    row("fusion", "lexicon_share", std::array<double, kEmotionCount>{best_share, best_share, best_share, best_share, best_share});
    for (const auto& [k, i] : vocab) row(k[0] == 'g' ? "gram" : "negated", k.substr(2), model.weights[i]);
  });
  return 0;
}
