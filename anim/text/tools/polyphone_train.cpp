// Trains the polyphone model (anim/text/data/polyphone_weights.tsv, docs/text.md) on the TRAIN
// split (cpp_split: line index % 10 in 0..8) of the CPP dev data: one logistic regression per
// polyphonic character over PolyphoneModel::features, with shared weights for the readings the
// three phrase dictionaries name. The penalties, the shared weights, the bias of a dictionary
// reading that a character's train sentences never have and the features' least count are chosen
// by 4-fold cross-validation on the train split (fold_of), then the model is refitted on the
// whole train split. The held-out lines are never read.
//   mien_polyphone_train DEV.sent DEV.lb OUT.tsv [--l2 0.3,1,...] [--phrase 1,2,...]
//       [--toneless 1,2,...] [--mainland 4,6,...] [--unseen -4.5,...] [--phrase-l2 10,...]
//       [--min-count 1,2,...] [--cv-readings OUT_OF_FOLD.tsv]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "anim/base/pinyin_syllable.h"
#include "anim/text/pinyin.h"
#include "anim/text/tools/cpp_data.h"
#include "anim/text/utf8.h"
#include "anim/text/words.h"
#include "base/temporary_file.h"
#include "base/tsv.h"

using namespace mien;
using namespace mien::anim;

namespace {

struct Example {
  std::size_t line = 0;               // 0-based line of dev.sent (its fold)
  std::vector<std::string> features;  // PolyphoneModel::features
  std::string label;
};

struct Settings {
  double l2 = 0;       // lambda of the L2 penalty
  double phrase = 0;    // weight of the reading Terra's phrase reading names, shared by all characters
  double toneless = 0;  // the same for Luna's toneless phrase reading
  int min_count = 0;   // features seen in fewer train sentences of the character are dropped
  double mainland = 0;  // the same for pinyin-pro's mainland phrase reading
  double phrase_l2 = 0;  // lambda of the L2 penalty on what a character adds to the shared weights
  double unseen = 0;    // bias of a dictionary reading that no train sentence of the character has
                        // (the seen readings' biases centred on 0)
  int iterations = 300;
};

// One weight of the trained model: (feature, reading) -> weight, for one character.
using CharModel = std::map<std::pair<std::string, std::string>, double>;

// Folds interleaved as the split itself is (the held-out lines are every tenth line of a file
// sorted by character): lines with index % 10 in {0, 1}, {2, 3}, {4, 5}, {6, 7, 8}.
constexpr int kFolds = 4;
// "zhang3" -> "zhang", as Luna writes it.
std::string toneless(const std::string& reading) { return reading.substr(0, reading.size() - 1); }

int fold_of(std::size_t line) { return std::min(static_cast<int>(line % 10 / 2), kFolds - 1); }

// The dictionary's readings of a character that its train sentences never have, after the seen
// ones: a fixed bias `unseen` and the shared phrase weights, so that a phrase reading can name
// them (种植 zhong4 where the train split has only zhong3).
void add_unseen(std::vector<std::string>& readings, CharModel& out, const std::vector<std::string>& dictionary,
                const Settings& s) {
  for (const auto& r : dictionary) {
    if (std::find(readings.begin(), readings.end(), r) != readings.end()) continue;
    readings.push_back(r);
    out[{"*", r}] = s.unseen;
    out[{"PR:" + r, r}] = s.phrase;
    out[{"PT:" + toneless(r), r}] = s.toneless;
    out[{"PM:" + r, r}] = s.mainland;
  }
}

// Multinomial logistic regression for one character over `examples`: the summed cross-entropy
// plus (l2 / 2) |W|^2 (the "*" bias not penalised, so that an unseen context falls back to the
// training prior), minimised by Nesterov's accelerated gradient descent (FISTA without the
// proximal step) with the step 1 / L, L bounding the gradient's Lipschitz constant. From zeros,
// a fixed number of iterations: the file is the same on every run. Readings are ordered by
// training count (ties: spelling), so that a tie of scores goes to the more frequent one, as
// PolyphoneModel::reading does.
std::pair<std::vector<std::string>, CharModel> train_char(const std::vector<const Example*>& examples,
                                                          const std::vector<std::string>& dictionary,
                                                          const Settings& s) {
  std::map<std::string, int> reading_count, feature_count;
  for (const Example* e : examples) {
    ++reading_count[e->label];
    for (const auto& f : e->features) ++feature_count[f];
  }
  std::vector<std::string> readings;
  for (const auto& [r, n] : reading_count) readings.push_back(r);
  std::stable_sort(readings.begin(), readings.end(),
                   [&](const auto& a, const auto& b) { return reading_count[a] > reading_count[b]; });
  std::map<std::string, std::size_t> index;  // kept features; "*" is index 0
  std::vector<std::string> names = {"*"};
  index.emplace("*", 0);
  for (const auto& [f, n] : feature_count)
    if (n >= s.min_count && f != "*") index.emplace(f, names.size()), names.push_back(f);
  const std::size_t nr = readings.size(), nf = names.size();
  std::vector<std::vector<std::size_t>> x;
  // The shared offsets of each example's readings: phrase for the one Terra's phrase reading
  // names, toneless for those whose syllable Luna's names.
  std::vector<std::size_t> y;
  std::vector<std::vector<double>> offsets;
  for (const Example* e : examples) {
    std::vector<std::size_t> row;
    std::vector<double> offset(nr, 0);
    for (const auto& f : e->features) {
      if (const auto k = index.find(f); k != index.end()) row.push_back(k->second);
      for (std::size_t r = 0; r < nr; ++r) {
        if (f == "PR:" + readings[r]) offset[r] += s.phrase;
        if (f == "PT:" + toneless(readings[r])) offset[r] += s.toneless;
        if (f == "PM:" + readings[r]) offset[r] += s.mainland;
      }
    }
    offsets.push_back(std::move(offset));
    x.push_back(std::move(row));
    y.push_back(static_cast<std::size_t>(std::find(readings.begin(), readings.end(), e->label) - readings.begin()));
  }
  CharModel out;
  // The shared phrase weights, offsets in training, are written as the weight of each reading
  // for the feature naming it ("PR:zhang3" for zhang3), on top of what the character learned.
  for (const auto& r : readings) out[{"PR:" + r, r}] = s.phrase, out[{"PT:" + toneless(r), r}] = s.toneless, out[{"PM:" + r, r}] = s.mainland;
  if (nr <= 1) {  // one reading seen, or none: nothing to learn
    if (nr == 1) out[{"*", readings[0]}] = 0;
    add_unseen(readings, out, dictionary, s);
    return {readings, out};
  }
  // L: the softmax's Hessian is at most 1/2 (X^T X) per reading, and X^T X's largest eigenvalue
  // is found by power iteration (30 steps from all ones, then a 10 % margin).
  double top = 0;
  {
    std::vector<double> v(nf, 1), xv(x.size()), next(nf);
    for (int it = 0; it < 30; ++it) {
      for (std::size_t n = 0; n < x.size(); ++n) {
        xv[n] = 0;
        for (const std::size_t f : x[n]) xv[n] += v[f];
      }
      std::fill(next.begin(), next.end(), 0);
      for (std::size_t n = 0; n < x.size(); ++n)
        for (const std::size_t f : x[n]) next[f] += xv[n];
      double norm = 0;
      for (const double t : next) norm += t * t;
      norm = std::sqrt(norm);
      top = norm / std::sqrt(std::inner_product(v.begin(), v.end(), v.begin(), 0.0));
      for (std::size_t f = 0; f < nf; ++f) v[f] = next[f] / norm;
    }
  }
  // The phrase features' own weights (what a character adds to the shared ones) have a penalty of
  // their own.
  std::vector<double> lambda(nf, s.l2);
  for (std::size_t f = 0; f < nf; ++f)
    if (names[f].rfind("PR:", 0) == 0 || names[f].rfind("PT:", 0) == 0 || names[f].rfind("PM:", 0) == 0) lambda[f] = s.phrase_l2;
  const double step = 1 / (1.1 * 0.5 * top + *std::max_element(lambda.begin(), lambda.end()));
  std::vector<double> w(nf * nr, 0), previous = w, z = w, gradient(nf * nr);
  std::vector<double> score(nr);
  for (int it = 1; it <= s.iterations; ++it) {
    std::fill(gradient.begin(), gradient.end(), 0);
    for (std::size_t n = 0; n < x.size(); ++n) {
      std::fill(score.begin(), score.end(), 0);
      for (const std::size_t f : x[n])
        for (std::size_t r = 0; r < nr; ++r) score[r] += z[f * nr + r];
      for (std::size_t r = 0; r < nr; ++r) score[r] += offsets[n][r];
      const double top_score = *std::max_element(score.begin(), score.end());
      double sum = 0;
      for (double& t : score) sum += (t = std::exp(t - top_score));
      for (std::size_t r = 0; r < nr; ++r) {
        const double g = score[r] / sum - (r == y[n] ? 1.0 : 0.0);
        for (const std::size_t f : x[n]) gradient[f * nr + r] += g;
      }
    }
    for (std::size_t k = 0; k < w.size(); ++k) {
      const double penalty = k < nr ? 0 : lambda[k / nr] * z[k];  // the first nr weights are the bias
      previous[k] = w[k];
      w[k] = z[k] - step * (gradient[k] + penalty);
    }
    const double momentum = (it - 1.0) / (it + 2.0);
    for (std::size_t k = 0; k < w.size(); ++k) z[k] = w[k] + momentum * (w[k] - previous[k]);
  }
  // The biases centred (softmax is unchanged by a common shift), so that the unseen readings'
  // bias below is relative to the seen ones' mean.
  const double mean_bias = std::accumulate(w.begin(), w.begin() + static_cast<long>(nr), 0.0) / static_cast<double>(nr);
  for (std::size_t r = 0; r < nr; ++r) w[r] -= mean_bias;
  for (std::size_t f = 0; f < nf; ++f)
    for (std::size_t r = 0; r < nr; ++r)
      // Kept to 4 significant digits in the file; smaller weights change no decision.
      if (std::abs(w[f * nr + r]) >= 1e-3 || f == 0) out[{names[f], readings[r]}] += w[f * nr + r];
  add_unseen(readings, out, dictionary, s);
  return {readings, out};
}

// The highest-scoring reading as PolyphoneModel::reading computes it.
std::string predict(const std::vector<std::string>& readings, const CharModel& m, const Example& e) {
  std::vector<double> score(readings.size(), 0);
  for (const auto& f : e.features)
    for (std::size_t r = 0; r < readings.size(); ++r)
      if (const auto k = m.find({f, readings[r]}); k != m.end()) score[r] += k->second;
  return readings[static_cast<std::size_t>(std::max_element(score.begin(), score.end()) - score.begin())];
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> out;
  for (const auto& f : split_fields(s, ',')) out.push_back(std::stod(f));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: mien_polyphone_train dev.sent dev.lb out.tsv [--l2 L,...] [--phrase W,...] [--toneless W,...]\n"
                 "    [--mainland W,...] [--unseen B,...] [--phrase-l2 L,...] [--min-count N,...] [--cv-readings FILE]\n";
    return 2;
  }
  // Grids around a penalty of one sentence's worth of evidence (the loss is summed, not
  // averaged, so l2 acts as a prior whatever a character's number of sentences).
  // The grid around the best settings of a wider search (docs/text.md); about 25 s of CPU.
  std::vector<double> l2s = {0.3, 1}, min_counts = {1}, phrases = {1, 2}, tonelesses = {1, 2}, mainlands = {4, 6},
                      unseens = {-4.5, -6.5}, phrase_l2s = {10};
  std::string cv_readings;  // where the chosen settings' out-of-fold readings go, if anywhere
  for (int a = 4; a + 1 < argc; a += 2) {
    const std::string flag = argv[a];
    if (flag == "--l2") l2s = parse_list(argv[a + 1]);
    else if (flag == "--min-count") min_counts = parse_list(argv[a + 1]);
    else if (flag == "--phrase") phrases = parse_list(argv[a + 1]);
    else if (flag == "--toneless") tonelesses = parse_list(argv[a + 1]);
    else if (flag == "--unseen") unseens = parse_list(argv[a + 1]);
    else if (flag == "--mainland") mainlands = parse_list(argv[a + 1]);
    else if (flag == "--phrase-l2") phrase_l2s = parse_list(argv[a + 1]);
    else if (flag == "--cv-readings") cv_readings = argv[a + 1];
    else {
      std::cerr << "mien_polyphone_train: unknown option " << flag << "\n";
      return 2;
    }
  }
  const auto data = cpp_data::read(argv[1], argv[2]);
  const Lexicon lexicon = Lexicon::load();
  std::map<char32_t, std::vector<Example>> by_char;  // ordered: a reproducible file
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (cpp_split(i) != CppSplit::train) continue;
    const auto& e = data[i];
    const auto words = lexicon.segment(e.sentence);
    const auto w = std::find_if(words.begin(), words.end(),
                                [&](const Word& x) { return x.start <= e.index && e.index < x.start + x.length; });
    if (w == words.end()) continue;  // not a Hanzi: no polyphone to read
    Example ex{i, PolyphoneModel::features(lexicon, e.sentence, words, static_cast<std::size_t>(w - words.begin()), e.index), e.label};
    // A tab or line break of the text would break the file's rows.
    ex.features.erase(std::remove_if(ex.features.begin(), ex.features.end(),
                                     [](const std::string& f) { return f.find_first_of("\t\r\n") != std::string::npos; }),
                      ex.features.end());
    by_char[e.sentence[e.index]].push_back(std::move(ex));
  }
  // The dictionary readings of each character that the model can write (numbered pinyin, as
  // PolyphoneModel::load requires).
  std::map<char32_t, std::vector<std::string>> dictionary;
  for (const auto& [c, examples] : by_char)
    for (const auto& r : dictionary_readings(c))
      if (tone_of(r) != 0 && is_numbered_pinyin_syllable(r)) dictionary[c].push_back(r);
  // Cross-validated correct count of settings `s`; `report` sees each out-of-fold reading.
  std::size_t total = 0;
  auto cross_validate = [&](const Settings& s, auto&& report) {
    std::size_t correct = 0;
    total = 0;
    for (const auto& [c, examples] : by_char)
      for (int fold = 0; fold < kFolds; ++fold) {
        std::vector<const Example*> train;
        for (const auto& e : examples)
          if (fold_of(e.line) != fold) train.push_back(&e);
        const auto [readings, model] = train_char(train, dictionary[c], s);
        for (const auto& e : examples) {
          if (fold_of(e.line) != fold) continue;
          ++total;
          const std::string read = readings.empty() ? std::string() : predict(readings, model, e);
          correct += read == e.label;
          report(e, read);
        }
      }
    return correct;
  };
  Settings best{};
  std::size_t best_correct = 0;
  for (const double phrase_l2 : phrase_l2s)
  for (const double mainland : mainlands)
  for (const double unseen : unseens)
  for (const double tl : tonelesses)
  for (const double phrase : phrases)
  for (const double l2 : l2s)
    for (const double mc : min_counts) {
      Settings s{l2, phrase, tl, static_cast<int>(mc), mainland, phrase_l2, unseen};
      const std::size_t correct = cross_validate(s, [](const Example&, const std::string&) {});
      std::fprintf(stderr, "phrase l2 %g, mainland %g, unseen %g, toneless %g, phrase %g, l2 %g, min count %d: cross-validated %.2f %%\n", s.phrase_l2, mainland, unseen, tl, phrase, l2, s.min_count, 100.0 * correct / total);
      // Ties go to the first setting of the grid.
      if (correct > best_correct) best_correct = correct, best = s;
    }
  std::fprintf(stderr, "chosen: phrase l2 %g, mainland %g, unseen %g, toneless %g, phrase %g, l2 %g, min count %d: %.2f %%\n",
               best.phrase_l2, best.mainland, best.unseen, best.toneless, best.phrase, best.l2, best.min_count,
               100.0 * best_correct / total);
  if (!cv_readings.empty()) {
    // The chosen settings' out-of-fold readings of the train split, for error analysis that
    // leaves the held-out lines alone: line, character, read, labelled, sentence, features.
    write_atomically(cv_readings, [&](const std::filesystem::path& temporary) {
      std::ofstream out(temporary);
      cross_validate(best, [&](const Example& e, const std::string& read) {
        const auto& sentence = data[e.line].sentence;
        out << e.line << '\t' << encode_utf8(sentence[data[e.line].index]) << '\t' << read << '\t' << e.label << '\t'
            << encode_utf8(sentence);
        for (const auto& f : e.features) out << '\t' << f;
        out << '\n';
      });
      if (!out.flush()) throw std::runtime_error("cannot write " + temporary.string());
    });
  }
  std::size_t rows = 0;
  write_atomically(argv[3], [&](const std::filesystem::path& temporary) {
  std::ofstream out(temporary);
  out << "# Mien polyphone weights: logistic regression per character, trained by mien_polyphone_train\n"
         "# (shared phrase weights: Terra " << best.phrase << ", Luna " << best.toneless << ", pinyin-pro " << best.mainland
      << "; unseen reading bias " << best.unseen << "; l2 " << best.l2 << ", phrase-feature l2 " << best.phrase_l2
      << "; features in at least " << best.min_count << " train sentences; chosen by 4-fold cross-validation)\n"
         "# on the train split (line index % 10 in 0..8) of the CPP dataset dev data (Park & Lee 2020,\n"
         "# kakaobrain/g2pM, Apache-2.0). Schema: char<TAB>feature<TAB>reading<TAB>weight; docs/text.md.\n";
  for (const auto& [c, examples] : by_char) {
    std::vector<const Example*> all;
    for (const auto& e : examples) all.push_back(&e);
    const auto [readings, model] = train_char(all, dictionary[c], best);
    const std::string ch = encode_utf8(c);
    char weight[32];
    auto write = [&](const std::string& feature, const std::string& reading, double v) {
      std::snprintf(weight, sizeof weight, "%.4g", v);
      out << ch << '\t' << feature << '\t' << reading << '\t' << weight << '\n';
      ++rows;
    };
    // The "*" rows first, one per reading in the order ties go to, then the other features.
    for (const auto& r : readings) write("*", r, model.at({"*", r}));
    for (const auto& [key, v] : model)
      if (key.first != "*") write(key.first, key.second, v);
  }
  if (!out.flush()) throw std::runtime_error("cannot write " + temporary.string());
  });
  std::cerr << "characters: " << by_char.size() << ", rows: " << rows << " -> " << argv[3] << "\n";
  return 0;
}
