#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/data_path.h"
#include "base/input_error.h"
#include "anim/emotion/analyzer.h"
#include "anim/emotion/simple_au.h"
#include "anim/emotion/softmax_regression.h"
#include "anim/text/utf8.h"

using namespace mien;
using namespace mien::anim;

namespace {

const EmotionAnalyzer& an() {
  static const EmotionAnalyzer analyzer = EmotionAnalyzer::load_default();
  return analyzer;
}
const EmotionModel& model() {
  static const EmotionModel m = EmotionModel::load_default();
  return m;
}
double w(const EmotionAnalysis& r, Emotion e) { return r.weights[static_cast<std::size_t>(e)]; }
double sum(const EmotionWeights& x) { return std::accumulate(x.begin(), x.end(), 0.0); }
EmotionWeights only(Emotion e) {
  EmotionWeights x{};
  x[static_cast<std::size_t>(e)] = 1;
  return x;
}

}  // namespace

TEST(Analyzer, PaperHappySentence) {
  const auto r = an().analyze("今天的一天真是美好啊，我度过了一个充实而有趣的周末");
  EXPECT_EQ(r.dominant(), Emotion::happiness);
  // The classifier's weights are calibrated probabilities of a five-way choice, not a lexicon's
  // near-certainty: the happy line's happiness is its largest by a clear margin.
  EXPECT_GT(w(r, Emotion::happiness), 0.4);
  EXPECT_GT(w(r, Emotion::happiness), w(r, Emotion::sadness) + 0.1);
  EXPECT_GT(r.intensity, 0.4);
}

TEST(Analyzer, PaperAngrySentence) {
  const auto r = an().analyze("这个服务真是太差了！这种态度简直让人无法忍受！");
  EXPECT_EQ(r.dominant(), Emotion::anger);
  EXPECT_GT(w(r, Emotion::anger), 0.4);  // calibrated (above); sadness is its runner-up
  EXPECT_LT(w(r, Emotion::happiness), 0.2);
  EXPECT_GT(r.intensity, 0.6);
}

TEST(Analyzer, EnglishLines) {
  EXPECT_EQ(an().analyze("I am so happy to see you again!").dominant(), Emotion::happiness);
  EXPECT_EQ(an().analyze("I am furious, this is unacceptable.").dominant(), Emotion::anger);
  EXPECT_EQ(an().analyze("I miss her and I feel so lonely.").dominant(), Emotion::sadness);
  EXPECT_EQ(an().analyze("I am terrified of the dark.").dominant(), Emotion::fear);
  EXPECT_EQ(an().analyze("Wow, what an unexpected surprise.").dominant(), Emotion::surprise);
}

TEST(Analyzer, EnglishNegationFlipsHappiness) {
  const auto happy = an().analyze("I am happy.");
  const auto not_happy = an().analyze("I am not happy.");
  EXPECT_EQ(happy.dominant(), Emotion::happiness);
  EXPECT_NE(not_happy.dominant(), Emotion::happiness);
  EXPECT_GT(w(not_happy, Emotion::sadness), w(not_happy, Emotion::happiness));
}

TEST(Analyzer, IntensifiersAndExclamationRaiseIntensity) {
  const double plain = an().analyze("I am happy.").intensity;
  const double very = an().analyze("I am very happy.").intensity;
  const double bang = an().analyze("I am very happy!!").intensity;
  EXPECT_GT(very, plain);
  EXPECT_GT(bang, very);
  EXPECT_LE(bang, 1.0);
  EXPECT_GT(an().analyze("这个服务太差了！").intensity, an().analyze("这个服务差").intensity);
}

TEST(Analyzer, NeutralTextIsNearUniformAndWeak) {
  const auto en = an().analyze("The meeting is on Tuesday at nine.");
  for (double x : en.weights) EXPECT_NEAR(x, 0.2, 0.05);
  EXPECT_LT(en.intensity, 0.15);
  // The weights of a neutral Chinese line lean to CLUE's class prior (happiness), but its neutral
  // share keeps the face neutral.
  const auto zh = an().analyze("我明天上午九点去公司开会。");
  EXPECT_GE(zh.neutral, 0.5);
  EXPECT_FALSE(zh.dominant().has_value());
  EXPECT_LT(zh.intensity, 0.15);
  const auto empty = an().analyze("");
  for (double x : empty.weights) EXPECT_DOUBLE_EQ(x, 0.2);
  EXPECT_DOUBLE_EQ(empty.intensity, 0.0);
}

TEST(Analyzer, WeightsSumToOneAndIntensityInRange) {
  for (const char* s : {"今天的一天真是美好啊", "这个服务真是太差了！", "I am not afraid!!!",
                        "哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈哈！！！！！", "ok", "。"}) {
    const auto r = an().analyze(s);
    EXPECT_NEAR(sum(r.weights), 1.0, 1e-12) << s;
    for (double x : r.weights) EXPECT_GE(x, 0.0);
    EXPECT_GE(r.intensity, 0.0);
    EXPECT_LE(r.intensity, 1.0);
  }
}

TEST(Analyzer, InvalidUtf8Rejected) {
  EXPECT_THROW(an().analyze("ab\xFF", "s.txt", 3), InputError);
}

TEST(EmotionModel, Table1LoadedExactly) {
  const Matrix5 expected = {{{1.00, 0.395, 0.000, 0.56, 0.218},
                             {0.41, 1.000, 0.207, 0.00, 0.390},
                             {0.36, 1.000, 0.02, 0, 0.647},
                             {0.000, 0.759, 0.14, 0.610, 1.000},
                             {1.000, 0.000, 0.00, 0.821, 0.605}}};
  const auto& t = model().table1();
  for (std::size_t r = 0; r < 5; ++r)
    for (std::size_t c = 0; c < 5; ++c) EXPECT_EQ(t[r][c], expected[r][c]) << r << "," << c;
}

// F comes from the published ratings in five_dimensional_values.json through each dimension's
// transform; these are the numbers of docs/emotion.md's table, worked by hand.
TEST(EmotionModel, FiveDimensionalValuesAreThePublishedRatingsOnZeroToOne) {
  const auto& f = model().basic_dims();
  const auto at = [&](Emotion e, std::size_t d) { return f[static_cast<std::size_t>(e)][d]; };
  EXPECT_NEAR(at(Emotion::happiness, 1), (0.81 + 1) / 2, 1e-12);  // pleasure of "happy"
  EXPECT_NEAR(at(Emotion::sadness, 0), (-0.27 + 1) / 2, 1e-12);   // arousal of "sad"
  EXPECT_NEAR(at(Emotion::fear, 2), (-0.43 + 1) / 2, 1e-12);      // dominance of "afraid"
  EXPECT_NEAR(at(Emotion::fear, 3), 0.232695, 1e-6);              // Phi(-0.73): uncertain
  EXPECT_NEAR(at(Emotion::anger, 4), 0.701944, 1e-6);             // Phi(0.53): effortful
  EXPECT_NEAR(at(Emotion::sadness, 3), 0.5, 1e-12);               // Phi(0)
  for (const auto& row : f)
    for (double v : row) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
}

namespace {

// The equation of docs/emotion.md, written out again: for Table 1 t, r = F . t, each emotion
// scaled by its largest moved r, signed, mixed and scaled by the intensity.
std::array<double, 5> expected_au(const Matrix5& t, const EmotionModel& m, const EmotionWeights& w, double s) {
  Matrix5 r{};
  for (std::size_t e = 0; e < kEmotionCount; ++e)
    for (std::size_t j = 0; j < 5; ++j) {
      for (std::size_t i = 0; i < 5; ++i) r[e][j] += m.basic_dims()[e][i] * t[i][j];
    }
  std::array<double, 5> au{};
  for (std::size_t e = 0; e < kEmotionCount; ++e) {
    double apex = 0;
    for (std::size_t j = 0; j < 5; ++j)
      if (m.signs()[e][j] != 0) apex = std::max(apex, r[e][j]);
    for (std::size_t j = 0; j < 5; ++j) au[j] += s * w[e] * m.signs()[e][j] * r[e][j] / apex;
  }
  return au;
}

}  // namespace

TEST(EmotionModel, MagnitudesAreFig2TimesTable1ScaledToTheApex) {
  const auto& m = model();
  for (std::size_t e = 0; e < kEmotionCount; ++e) {
    double apex = 0;
    for (std::size_t j = 0; j < 5; ++j) {
      double sum = 0;
      for (std::size_t i = 0; i < 5; ++i) sum += m.basic_dims()[e][i] * m.table1()[i][j];
      EXPECT_NEAR(m.products()[e][j], sum, 1e-12) << e << "," << j;
      EXPECT_GT(m.products()[e][j], 0.0);
      if (m.signs()[e][j] != 0) apex = std::max(apex, sum);
    }
    EXPECT_NEAR(m.apex()[e], apex, 1e-12);
    double largest = 0;
    for (std::size_t j = 0; j < 5; ++j) {
      EXPECT_NEAR(m.magnitudes()[e][j], m.products()[e][j] / apex, 1e-12);
      // One-hot at full intensity: the magnitude with the FACS sign.
      const double au = m.simple_au(only(static_cast<Emotion>(e)), 1.0).as_array()[j];
      EXPECT_NEAR(au, m.signs()[e][j] * m.magnitudes()[e][j], 1e-12) << e << "," << j;
      largest = std::max(largest, std::abs(au));
    }
    EXPECT_NEAR(largest, 1.0, 1e-12) << e;  // each expression at its apex
  }
  // Table 1 sets the shapes: surprise (aroused, uncertain, effortless) opens the mouth more
  // than it raises the brows; happiness smiles and only narrows its eyes, since Table 1's eye
  // column is a tenth of its mouth-curve column; anger draws its brows together most.
  const auto mag = [&](Emotion e, std::size_t j) { return m.magnitudes()[static_cast<std::size_t>(e)][j]; };
  EXPECT_EQ(mag(Emotion::surprise, 0), 1.0);
  EXPECT_LT(mag(Emotion::surprise, 3), 0.8);
  EXPECT_EQ(mag(Emotion::happiness, 1), 1.0);
  EXPECT_LT(mag(Emotion::happiness, 2), 0.2);
  EXPECT_EQ(mag(Emotion::anger, 4), 1.0);
}

// Two AUs worked by hand from the printed Table 1 and the published ratings (docs/emotion.md).
TEST(EmotionModel, BasicEmotionsWorkedByHand) {
  // Surprise: F = (0.835, 0.700, 0.435, Phi(-0.73) = 0.2327, Phi(-0.66) = 0.2546).
  // brow_raise r = 0.56*0.835 + 0.61*0.2327 + 0.821*0.2546 = 0.8186; its apex is
  // mouth_open r = 0.835 + 0.41*0.700 + 0.36*0.435 + 0.2546 = 1.5332.
  EXPECT_NEAR(model().simple_au(only(Emotion::surprise), 1.0).brow_raise, 0.8186 / 1.5332, 1e-3);
  // Sadness: F = (0.365, 0.185, 0.335, 0.5, Phi(-0.14) = 0.4443).
  // eye_close r = 0.207*0.185 + 0.02*0.335 + 0.14*0.5 = 0.1150; apex brow_close
  // r = 0.218*0.365 + 0.39*0.185 + 0.647*0.335 + 0.5 + 0.605*0.4443 = 1.1373.
  EXPECT_NEAR(model().simple_au(only(Emotion::sadness), 1.0).eye_close, 0.1150 / 1.1373, 1e-3);
  EXPECT_EQ(model().simple_au(only(Emotion::sadness), 1.0).brow_close, 1.0);
}

TEST(EmotionModel, BasicEmotionsMoveTheFacsWay) {
  const auto hap = model().simple_au(only(Emotion::happiness), 1.0);
  EXPECT_GT(hap.mouth_curve, 0.5);
  EXPECT_GT(hap.eye_close, 0.0);
  EXPECT_EQ(hap.brow_raise, 0.0);
  const auto ang = model().simple_au(only(Emotion::anger), 1.0);
  EXPECT_GT(ang.brow_close, 0.0);
  EXPECT_LT(ang.brow_raise, 0.0);
  EXPECT_LT(ang.mouth_curve, 0.0);
  EXPECT_EQ(ang.mouth_open, 0.0);
  const auto sad = model().simple_au(only(Emotion::sadness), 1.0);
  EXPECT_LT(sad.mouth_curve, 0.0);
  EXPECT_GT(sad.brow_raise, 0.0);
  EXPECT_GT(sad.eye_close, 0.0);
  const auto fear = model().simple_au(only(Emotion::fear), 1.0);
  EXPECT_GT(fear.brow_raise, 0.0);
  EXPECT_GT(fear.brow_close, 0.0);
  EXPECT_GT(fear.mouth_open, 0.0);
  EXPECT_LT(fear.eye_close, 0.0);
  const auto sur = model().simple_au(only(Emotion::surprise), 1.0);
  EXPECT_GT(sur.brow_raise, 0.0);
  EXPECT_GT(sur.mouth_open, 0.0);
  EXPECT_LT(sur.eye_close, 0.0);
  EXPECT_EQ(sur.brow_close, 0.0);
}

TEST(EmotionModel, IntensityScalesAndWeightsBlend) {
  const auto& m = model();
  const auto full = m.simple_au(only(Emotion::surprise), 1.0).as_array();
  const auto half = m.simple_au(only(Emotion::surprise), 0.5).as_array();
  const auto zero = m.simple_au(only(Emotion::surprise), 0.0).as_array();
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_NEAR(half[k], 0.5 * full[k], 1e-12);
    EXPECT_EQ(zero[k], 0.0);
  }
  const EmotionWeights mix = {0.24, 0.10, 0.20, 0.15, 0.31};
  const auto au = m.simple_au(mix, 0.8).as_array();
  const auto d = m.dims(mix).as_array();
  for (std::size_t k = 0; k < 5; ++k) {
    double expect = 0, dim = 0;
    for (std::size_t e = 0; e < kEmotionCount; ++e) {
      expect += 0.8 * mix[e] * m.signs()[e][k] * m.magnitudes()[e][k];  // the docs' equation
      dim += mix[e] * m.basic_dims()[e][k];
    }
    EXPECT_NEAR(au[k], expect, 1e-12);
    EXPECT_NEAR(d[k], dim, 1e-12);
  }
  EXPECT_THROW(m.dims({-0.1, 0.5, 0.3, 0.2, 0.1}), std::invalid_argument);
  EXPECT_THROW(m.simple_au({0, 0, 0, 0, 0}, 1.0), std::invalid_argument);
}

namespace {

const std::filesystem::path kTable1 = data_path("anim/emotion/data/simple_au_table1.json");
const std::filesystem::path kDims = data_path("anim/emotion/data/five_dimensional_values.json");
const std::filesystem::path kSigns = data_path("anim/emotion/data/basic_emotion_au_signs.json");

nlohmann::json read(const std::filesystem::path& p) { return nlohmann::json::parse(std::ifstream(p)); }

// Writes j to a temporary file and returns its path.
std::filesystem::path written(const nlohmann::json& j, const char* name) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << j.dump();
  return p;
}

}  // namespace

// The review's mutant: Table 1 changed, AUs unmoved. Here every coefficient is changed in turn
// and the AUs must move as the equation says (expected_au). Away from an apex, the slope is
// d AU_j / d T_ij = s * w_e * sign_ej F_ei / apex_e, checked for fear's brows.
TEST(EmotionModel, EachTable1CoefficientMovesTheAusAsTheEquationSays) {
  const auto& base = model();
  const EmotionWeights mix = {0.24, 0.10, 0.20, 0.15, 0.31};
  const double s = 0.8, h = 1e-4;
  const auto au0 = base.simple_au(mix, s).as_array();
  const auto table = read(kTable1);
  for (std::size_t i = 0; i < 5; ++i)
    for (std::size_t j = 0; j < 5; ++j) {
      auto changed = table;
      Matrix5 t = base.table1();
      t[i][j] += h;
      changed["rows"][i]["values"][j] = t[i][j];
      const auto m = EmotionModel::load(written(changed, "mien_table1_changed.json"), kDims, kSigns);
      ASSERT_EQ(m.table1(), t);
      const auto au = m.simple_au(mix, s).as_array();
      const auto expected = expected_au(t, base, mix, s);
      double moved = 0;
      for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_NEAR(au[k], expected[k], 1e-12) << "T[" << i << "][" << j << "], AU " << k;
        moved += std::abs(au[k] - au0[k]);
      }
      EXPECT_GT(moved, 1e-9) << "T[" << i << "][" << j << "] changed nothing";
    }
  const std::size_t fear = static_cast<std::size_t>(Emotion::fear), brow_close = 4;
  ASSERT_NE(base.magnitudes()[fear][brow_close], 1.0);  // not fear's apex
  for (std::size_t i = 0; i < 5; ++i) {
    auto changed = table;
    changed["rows"][i]["values"][brow_close] = base.table1()[i][brow_close] + h;
    const auto m = EmotionModel::load(written(changed, "mien_table1_changed.json"), kDims, kSigns);
    const double slope = base.signs()[fear][brow_close] * base.basic_dims()[fear][i] / base.apex()[fear];
    EXPECT_NEAR((m.simple_au(only(Emotion::fear), 1.0).brow_close -
                 base.simple_au(only(Emotion::fear), 1.0).brow_close) / h,
                slope, 1e-4)
        << "T[" << i << "][brow_close]";
  }
  // A misprint moves the face visibly: pleasure's mouth-curve coefficient with its decimal point
  // one place off (0.1 for 1.000) turns the sad corners down by more than 0.1 less.
  auto misprinted = table;
  misprinted["rows"][1]["values"][1] = 0.1;
  const auto m = EmotionModel::load(written(misprinted, "mien_table1_changed.json"), kDims, kSigns);
  EXPECT_GT(m.simple_au(only(Emotion::sadness), 1.0).mouth_curve,
            base.simple_au(only(Emotion::sadness), 1.0).mouth_curve + 0.1);
  std::filesystem::remove(std::filesystem::temp_directory_path() / "mien_table1_changed.json");
}

// Changing a published rating moves exactly the dimension it feeds, by its transform.
TEST(EmotionModel, APublishedRatingMovesItsDimension) {
  auto dims = read(kDims);
  dims["emotions"][0]["published"][1] = 0.5;  // happiness's pleasure
  const auto m = EmotionModel::load(kTable1, written(dims, "mien_dims_changed.json"), kSigns);
  const auto& base = model();
  const auto e = static_cast<std::size_t>(emotion_from_name(dims["emotions"][0]["emotion"].get<std::string>()).value());
  EXPECT_NEAR(m.basic_dims()[e][1], 0.75, 1e-12);
  EXPECT_LT(m.products()[e][1], base.products()[e][1]);  // a smile less curved
  const auto au = m.simple_au(only(static_cast<Emotion>(e)), 1.0).as_array();
  const auto expected = expected_au(m.table1(), m, only(static_cast<Emotion>(e)), 1.0);
  const auto before = base.simple_au(only(static_cast<Emotion>(e)), 1.0).as_array();
  for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR(au[k], expected[k], 1e-12);
  EXPECT_NE(au, before);
  std::filesystem::remove(std::filesystem::temp_directory_path() / "mien_dims_changed.json");
}

// Each malformed file is an InputError naming that file and the field.
TEST(EmotionModel, MalformedFilesRejectedWithFileAndField) {
  const auto expect_rejected = [](const nlohmann::json& j, int which, const std::string& field) {
    const auto bad = written(j, "mien_bad_emotion_model.json");
    try {
      EmotionModel::load(which == 0 ? bad : kTable1, which == 1 ? bad : kDims, which == 2 ? bad : kSigns);
      ADD_FAILURE() << "expected InputError for " << j.dump().substr(0, 120);
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), bad.string()) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
    std::filesystem::remove(bad);
  };
  const auto table = read(kTable1), dims = read(kDims), signs = read(kSigns);
  expect_rejected(nlohmann::json::parse(R"({"columns": ["mouth_open"], "rows": []})"), 0, "columns");
  expect_rejected(nlohmann::json::parse(R"({"columns": ["mouth_open","mouth_curve","eye_close","brow_raise","brow_close"], "rows": [1,2,3,4,5]})"), 0, "rows[0]");
  expect_rejected(nlohmann::json::parse(R"({"columns": {"a":1,"b":2,"c":3,"d":4,"e":5}, "rows": []})"), 0, "columns");
  auto t = table;
  t["rows"][2]["values"][4] = -0.1;
  expect_rejected(t, 0, "rows[2].values[4]");
  t = table;
  t["rows"][1]["values"][0] = "0.41";
  expect_rejected(t, 0, "rows[1].values[0]");
  t = table;
  t["rows"][3]["dimension"] = 7;
  expect_rejected(t, 0, "malformed");

  auto d = dims;
  d["dimensions"][3]["transform"] = "logistic";
  expect_rejected(d, 1, "transform 'logistic'");
  d = dims;
  d["emotions"][1]["published"][0] = 1.5;  // outside PAD's -1..+1
  expect_rejected(d, 1, "emotions[1] (anger).published[0]");
  d = dims;
  d["emotions"][2]["emotion"] = "anger";
  expect_rejected(d, 1, "duplicate emotion anger");
  d = dims;
  d["emotions"][4].erase("check");
  expect_rejected(d, 1, "emotions[4] (surprise).check");
  d = dims;
  d["dimensions"][0].erase("study");
  expect_rejected(d, 1, "dimensions[0].study");
  d = dims;
  d["emotions"][3]["emotion"] = "disgust";
  expect_rejected(d, 1, "unknown emotion 'disgust'");

  auto g = signs;
  g["emotions"][0]["sign"][2] = 2;
  expect_rejected(g, 2, "emotions[0] (happiness).sign[2]");
  g = signs;
  g["emotions"][1]["sign"][0] = 0.5;
  expect_rejected(g, 2, "emotions[1] (anger).sign[0]");
  g = signs;
  g["emotions"][3]["why"].erase("brow_close");
  expect_rejected(g, 2, "emotions[3] (fear).why.brow_close");
  g = signs;
  g["emotions"].erase(4);
  expect_rejected(g, 2, "emotions");

  try {
    EmotionModel::load("/nonexistent/table1.json", kDims, kSigns);
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/table1.json");
  }
}

TEST(Analyzer, MalformedLexiconsRejectedWithLine) {
  const auto mods = data_path("anim/emotion/data/emotion_modifiers.tsv");
  const auto dir = std::filesystem::temp_directory_path();
  const auto zh = dir / "mien_bad_zh_lexicon.tsv", en = dir / "mien_bad_en_lexicon.tsv";
  std::ofstream(zh) << "# c\n__tokens__\t1\t1\t1\t1\t1\n__vocab__\t1\t0\t0\t0\t0\n";
  for (const char* row : {"happy\tnan\t0\t0\t0\t0\n", "happy\tinf\t0\t0\t0\t0\n", "happy\t1\t0\t0\t0\n",
                          "happy\t-1\t0\t0\t0\t0\n", "happy\t 1\t0\t0\t0\t0\n", "happy\t1x\t0\t0\t0\t0\n"}) {
    std::ofstream(en) << "# c\n" << row;
    try {
      EmotionAnalyzer::load(zh, en, mods);
      FAIL() << "expected InputError for " << row;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), en.string());
      EXPECT_EQ(e.line(), 2) << row;
    }
  }
  std::ofstream(en) << "happy\t1\t0\t0\t0\t0\n";
  EXPECT_NO_THROW(EmotionAnalyzer::load(zh, en, mods));
  std::ofstream(zh) << "__tokens__\t1\t1\t1\t1\t1\n";  // no __vocab__
  EXPECT_THROW(EmotionAnalyzer::load(zh, en, mods), InputError);
  std::filesystem::remove(zh);
  std::filesystem::remove(en);
}

TEST(Analyzer, ModifierWordsLoaded) {
  // The committed file is what load_default() reads: negators, n't, intensifiers and degree words act.
  const auto plain = an().analyze("I am happy"), very = an().analyze("I am very happy");
  EXPECT_GT(very.evidence[0], plain.evidence[0]);
  EXPECT_GT(very.intensity, plain.intensity);
  EXPECT_EQ(an().analyze("I am not happy").dominant(), Emotion::sadness);
  // A weaker negated cue: sadness leads the weights, though the line is mostly neutral.
  const auto dislike = an().analyze("I don't like it");
  EXPECT_GT(w(dislike, Emotion::sadness), w(dislike, Emotion::happiness));
  EXPECT_GT(an().analyze("非常开心").intensity, an().analyze("开心").intensity);
}

TEST(Analyzer, MalformedModifierWordsRejectedWithFileAndLine) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto zh = data_path("anim/emotion/data/zh_emotion_lexicon.tsv");
  const auto en = data_path("anim/emotion/data/en_emotion_lexicon.tsv");
  const auto mods = dir / "mien_bad_emotion_modifiers.tsv";
  const std::string ok = "# c\nen_negator\tnot\t-\t-\thand-made\n";
  for (const char* row : {
           "en_negator\tnever\t-\t-\n",                    // no source
           "en_negator\tnever\t-\t-\t\n",                  // empty source
           "en_negator\tnever\t-\thand-made\n",            // 4 columns
           "en_negtor\tnever\t-\t-\thand-made\n",          // unknown kind
           "en_negator\tNever\t-\t-\thand-made\n",         // not lower-case
           "en_negator\tnever\t1\t-\thand-made\n",         // negator with a scale
           "en_negator\tnot\t-\t-\thand-made\n",           // duplicate
           "en_intensifier\tnot\t1.5\t0.08\thand-made\n",  // already a negator
           "en_intensifier\tvery\t1\t0.08\thand-made\n",   // scale must be > 1
           "en_intensifier\tvery\tnan\t0.08\thand-made\n",
           "en_intensifier\tvery\t1.5\t-0.1\thand-made\n", // negative boost
           "en_intensifier\tvery\t1.5\t 0.1\thand-made\n",
           "en_intensifier\tvery\t1.5x\t0.08\thand-made\n",
           "zh_degree\tvery\t-\t0.08\thand-made\n",         // not Hanzi
           "zh_degree\t\xe5\xa4\t-\t0.08\thand-made\n",    // invalid UTF-8
           "zh_degree\t太\t1.5\t0.08\thand-made\n",        // degree word with a scale
           "zh_degree\t太\t-\t-\thand-made\n",             // degree word without a boost
       }) {
    std::ofstream(mods) << ok << row;
    try {
      EmotionAnalyzer::load(zh, en, mods);
      FAIL() << "expected InputError for " << row;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), mods.string()) << row;
      EXPECT_EQ(e.line(), 3) << row << e.what();
      EXPECT_NE(std::string(e.what()).find(mods.string() + ":3: "), std::string::npos) << e.what();
    }
  }
  std::ofstream(mods) << ok << "zh_degree\t太\t-\t0.08\thand-made\n"
                      << "zh_degree\t太\t-\t0.08\thand-made\n";  // duplicate degree word
  try {
    EmotionAnalyzer::load(zh, en, mods);
    FAIL() << "expected InputError for a duplicate degree word";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), mods.string());
    EXPECT_EQ(e.line(), 4) << e.what();
  }
  std::ofstream(mods) << ok << "en_negator_suffix\tn't\t-\t-\thand-made\n"
                      << "en_intensifier\tvery\t1.5\t0.08\thand-made\n"
                      << "zh_degree\t太\t-\t0.08\thand-made\n";
  EXPECT_NO_THROW(EmotionAnalyzer::load(zh, en, mods));
  std::filesystem::remove(mods);
  EXPECT_THROW(EmotionAnalyzer::load(zh, en, mods), InputError);  // missing file
}

// Issue 8: clauses, the neutral share, ties, contrast, negation, rhetorical questions, symbols.
TEST(Analyzer, TiesAndNoEvidenceAreNeutral) {
  const auto none = an().analyze("The meeting is on Tuesday at nine.");
  EXPECT_FALSE(none.dominant().has_value());  // five equal weights are no emotion
  EXPECT_DOUBLE_EQ(none.neutral, 1.0);
  EXPECT_DOUBLE_EQ(none.intensity, 0.0);
}

TEST(Analyzer, NeutralChineseLineKeepsANeutralFace) {
  const auto r = an().analyze("你好，我很好，展览馆，我想买雨伞");
  EXPECT_FALSE(r.dominant().has_value());
  EXPECT_GE(r.neutral, 0.5);
  EXPECT_LT(r.intensity, 0.15);
  const auto meeting = an().analyze("我明天上午九点去公司开会。");
  EXPECT_FALSE(meeting.dominant().has_value());
  EXPECT_LT(meeting.intensity, 0.1);
}

TEST(Analyzer, EnglishIndignationIsAnger) {
  const auto r = an().analyze("How dare you walk in here and lie to my face!");
  EXPECT_EQ(r.dominant(), Emotion::anger);
  EXPECT_GT(w(r, Emotion::anger), 0.6);
}

TEST(Analyzer, ClausesCoverTheLine) {
  const std::string line = "虽然下雨了，但是我很开心！";
  const auto r = an().analyze(line);
  ASSERT_EQ(r.clauses.size(), 2u);
  EXPECT_EQ(r.clauses[0].begin, 0u);
  EXPECT_EQ(r.clauses[0].end, r.clauses[1].begin);
  EXPECT_EQ(r.clauses[1].end, decode_utf8(line, "t", 0).size());
  // The clause after the contrast weighs more; the line follows it.
  EXPECT_GT(r.clauses[1].weight, r.clauses[0].weight);
  EXPECT_EQ(r.dominant(), Emotion::happiness);
}

// The text of each clause of a line.
std::vector<std::string> clause_texts(const std::string& line) {
  const std::u32string text = decode_utf8(line, "t", 0);
  std::vector<std::string> out;
  for (const ClauseEmotion& c : an().split_clauses(text)) out.push_back(encode_utf8(text.substr(c.begin, c.end - c.begin)));
  return out;
}

// A period ends a clause except as a decimal point, an abbreviation's or an initial's.
TEST(Analyzer, PeriodsOfNumbersAbbreviationsAndInitialsEndNoClause) {
  using V = std::vector<std::string>;
  EXPECT_EQ(clause_texts("It costs $3.50 today. I paid."), (V{"It costs $3.50 today.", " I paid."}));
  EXPECT_EQ(clause_texts("Pi is 3.14."), (V{"Pi is 3.14."}));
  EXPECT_EQ(clause_texts("Dr. Lee is here. Mr. Smith left."), (V{"Dr. Lee is here.", " Mr. Smith left."}));
  EXPECT_EQ(clause_texts("Bring fruit, e.g. apples."), (V{"Bring fruit,", " e.g. apples."}));
  EXPECT_EQ(clause_texts("J. K. Rowling wrote it. John F. Kennedy read it."),
            (V{"J. K. Rowling wrote it.", " John F. Kennedy read it."}));
  // "No." is an abbreviation only before a number; a lower-case letter is no initial.
  EXPECT_EQ(clause_texts("No. 5 won. No. Never."), (V{"No. 5 won.", " No.", " Never."}));
  EXPECT_EQ(clause_texts("It was a. Then b."), (V{"It was a.", " Then b."}));
  EXPECT_EQ(clause_texts("我有3.5元。你呢？"), (V{"我有3.5元。", "你呢？"}));
}

TEST(Analyzer, ContrastMakesTheSecondClauseDecide) {
  const auto plain = an().analyze("I was happy, I was sad and lonely.");
  const auto contrast = an().analyze("I was happy, but I was sad and lonely.");
  EXPECT_GT(w(contrast, Emotion::sadness), w(plain, Emotion::sadness));
}

TEST(Analyzer, ChineseNegationTurnsHappinessWithinItsScope) {
  const auto happy = an().analyze("我很开心");
  const auto negated = an().analyze("我不开心");
  EXPECT_EQ(happy.dominant(), Emotion::happiness);
  EXPECT_LT(w(negated, Emotion::happiness), w(happy, Emotion::happiness));
  EXPECT_GT(w(negated, Emotion::sadness), w(negated, Emotion::happiness));
  // Beyond the scope (four Hanzi after the negator) or in another clause, a cue is not negated.
  EXPECT_GT(w(an().analyze("不，我很开心"), Emotion::happiness), w(negated, Emotion::happiness));
}

TEST(Analyzer, RhetoricalQuestionLeansAnger) {
  const auto plain = an().analyze("你这样做吗？");
  const auto rhetorical = an().analyze("你难道能这样做吗？");
  EXPECT_GT(w(rhetorical, Emotion::anger), w(plain, Emotion::anger));
}

TEST(Analyzer, EmojiEmoticonsAndRepeatedPunctuation) {
  EXPECT_EQ(an().analyze("See you tomorrow 😀").dominant(), Emotion::happiness);
  EXPECT_EQ(an().analyze("See you tomorrow :(").dominant(), Emotion::sadness);
  const auto q = an().analyze("You did what?!"), plain = an().analyze("You did what.");
  EXPECT_GT(w(q, Emotion::surprise), w(plain, Emotion::surprise));
}

TEST(Analyzer, MalformedSymbolTableRejected) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto p = dir / "mien_bad_symbols.tsv";
  std::ofstream(p) << ":)\t1\t0\t0\t0\t0\n";  // no __rhetorical__ row
  const auto d = [](const char* f) { return mien::data_path(std::string("anim/emotion/data/") + f); };
  EXPECT_THROW(EmotionAnalyzer::load(d("zh_emotion_lexicon.tsv"), d("en_emotion_lexicon.tsv"), d("emotion_modifiers.tsv"), p),
               InputError);
  std::ofstream(p) << "__rhetorical__\t0\t1\t0\t0\t0\n:)\t1\t0\t0\t0\n";
  try {
    EmotionAnalyzer::load(d("zh_emotion_lexicon.tsv"), d("en_emotion_lexicon.tsv"), d("emotion_modifiers.tsv"), p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  std::filesystem::remove(p);
}

// Five classes, each marked by its own feature among shared noise features: the learner must
// find the marks, and fit the same weights twice (deterministic).
TEST(SoftmaxRegression, LearnsASyntheticSetDeterministically) {
  std::vector<SparseExample> train, check;
  for (int i = 0; i < 200; ++i) {
    SparseExample ex;
    ex.label = static_cast<std::size_t>(i % kEmotionCount);
    ex.features = {{ex.label, 1.0}, {kEmotionCount + static_cast<std::size_t>(i * 7 % 11), 1.0},
                   {kEmotionCount + 11 + static_cast<std::size_t>(i * 3 % 13), 0.5}};
    (i < 150 ? train : check).push_back(ex);
  }
  SoftmaxTraining settings;
  settings.l2 = 1e-3;
  const SoftmaxModel m = train_softmax(train, kEmotionCount + 24, settings);
  for (const auto& set : {train, check})
    for (const SparseExample& ex : set) {
      const auto z = m.scores(ex.features);
      EXPECT_EQ(static_cast<std::size_t>(std::max_element(z.begin(), z.end()) - z.begin()), ex.label);
    }
  const SoftmaxModel again = train_softmax(train, kEmotionCount + 24, settings);
  EXPECT_EQ(again.weights, m.weights);
  EXPECT_EQ(again.bias, m.bias);
  // A stronger penalty shrinks the weights.
  settings.l2 = 1e-1;
  const SoftmaxModel shrunk = train_softmax(train, kEmotionCount + 24, settings);
  EXPECT_LT(std::abs(shrunk.weights[0][0]), std::abs(m.weights[0][0]));
  EXPECT_THROW(train_softmax({}, 3), std::invalid_argument);
}

// The analyzer's clause features, through a trained model written as a classifier file, decide the
// weights: the pipeline the committed model goes through, on a tiny synthetic set.
TEST(Classifier, TrainedOnClauseFeaturesDrivesTheWeights) {
  const EmotionAnalyzer lexicon = EmotionAnalyzer::load_default_lexicon();
  EXPECT_FALSE(lexicon.has_classifier());
  const std::vector<std::pair<std::string, std::size_t>> lines = {
      {"猫来了", 0}, {"猫在睡", 0}, {"狗来了", 1}, {"狗在叫", 1}, {"雨来了", 2}, {"雨在下", 2},
      {"鬼来了", 3}, {"鬼在哭", 3}, {"雷来了", 4}, {"雷在响", 4}};
  std::map<std::string, std::size_t> vocab;
  std::vector<SparseExample> examples;
  for (const auto& [text, label] : lines) {
    SparseExample ex;
    ex.label = label;
    const auto keys = lexicon.clause_features(decode_utf8(text, "<test>", 0));
    for (const std::string& k : keys) ex.features.emplace_back(vocab.emplace(k, vocab.size()).first->second, 1.0 / std::sqrt(keys.size()));
    examples.push_back(ex);
  }
  const SoftmaxModel m = train_softmax(examples, vocab.size(), {1e-4});
  const auto file = std::filesystem::temp_directory_path() / "mien_tiny_classifier.tsv";
  {
    std::ofstream out(file);
    out << "# tiny\nbias\t-";
    for (double b : m.bias) out << '\t' << b;
    out << '\n';
    for (const auto& [k, i] : vocab) {
      out << (k[0] == 'g' ? "gram" : "negated") << '\t' << k.substr(2);
      for (double x : m.weights[i]) out << '\t' << x;
      out << '\n';
    }
  }
  const auto d = [](const char* f) { return data_path(std::string("anim/emotion/data/") + f); };
  const EmotionAnalyzer tiny = EmotionAnalyzer::load(d("zh_emotion_lexicon.tsv"), d("en_emotion_lexicon.tsv"),
                                                     d("emotion_modifiers.tsv"), {}, file);
  EXPECT_TRUE(tiny.has_classifier());
  // Unseen lines with each class's mark: the mark decides.
  const std::pair<const char*, Emotion> unseen[] = {{"猫走了", Emotion::happiness}, {"狗走了", Emotion::anger},
                                                    {"雨走了", Emotion::sadness}, {"鬼走了", Emotion::fear},
                                                    {"雷走了", Emotion::surprise}};
  for (const auto& [text, e] : unseen) {
    const auto r = tiny.analyze(text);
    EXPECT_EQ(std::max_element(r.weights.begin(), r.weights.end()) - r.weights.begin(), static_cast<long>(e)) << text;
  }
  // A malformed classifier file names its line.
  for (const char* bad : {"bias\t-\t0\t0\t0\t0\t0\nsize\t猫\t1\t0\t0\t0\t0\n", "bias\t-\t0\t0\t0\t0\t0\ngram\t猫\tx\t0\t0\t0\t0\n",
                          "bias\t-\t0\t0\t0\t0\t0\ngram\t猫猫猫猫\t1\t0\t0\t0\t0\n", "bias\t-\t0\t0\t0\t0\t0\ngram\t猫\t1\t0\t0\t0\n"}) {
    std::ofstream(file) << bad;
    try {
      EmotionAnalyzer::load(d("zh_emotion_lexicon.tsv"), d("en_emotion_lexicon.tsv"), d("emotion_modifiers.tsv"), {}, file);
      FAIL() << "expected InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2) << bad;
    }
  }
  std::ofstream(file) << "gram\t猫\t1\t0\t0\t0\t0\n";  // no bias row
  EXPECT_THROW(EmotionAnalyzer::load(d("zh_emotion_lexicon.tsv"), d("en_emotion_lexicon.tsv"), d("emotion_modifiers.tsv"), {}, file),
               InputError);
  std::filesystem::remove(file);
}

// The committed model: loaded by default, it keeps the clause structure (negated copies of the
// n-grams in a negator's scope, contrast weights) and agrees with the lexicon on clear lines.
TEST(Classifier, CommittedModelLoadsAndScoresClearLines) {
  EXPECT_TRUE(an().has_classifier());
  const auto keys = an().clause_features(decode_utf8("我不开心", "<test>", 0));
  EXPECT_NE(std::find(keys.begin(), keys.end(), "n:开心"), keys.end());
  EXPECT_NE(std::find(keys.begin(), keys.end(), "g:^我"), keys.end());
  EXPECT_EQ(std::find(keys.begin(), keys.end(), "n:我"), keys.end());
  const auto english = an().clause_features(decode_utf8("I am happy", "<test>", 0));
  EXPECT_TRUE(english.empty());  // English is the English lexicon's
  const auto r = an().analyze("今天真是美好啊，但是这种态度简直让人无法忍受！");
  ASSERT_EQ(r.clauses.size(), 2u);
  EXPECT_DOUBLE_EQ(r.clauses[0].weight, 0.5);
  EXPECT_DOUBLE_EQ(r.clauses[1].weight, 2.0);
  EXPECT_EQ(std::max_element(r.clauses[0].weights.begin(), r.clauses[0].weights.end()) - r.clauses[0].weights.begin(), 0);
  EXPECT_EQ(std::max_element(r.clauses[1].weights.begin(), r.clauses[1].weights.end()) - r.clauses[1].weights.begin(), 1);
  EXPECT_EQ(r.dominant(), Emotion::anger);  // the clause after 但是 weighs more
}
