// mien analyze: a text's emotion weights and pinyin, or a batch file's as JSON Lines.
#include "anim/emotion/analyzer.h"
#include "base/tsv.h"
#include "anim/text/segment.h"
#include "anim/text/text_models.h"
#include "anim/text/utf8.h"
#include "mien/commands.h"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <memory>

namespace mien::cli {
namespace {

struct AnalyzeOptions {
  std::optional<std::string> text, batch;
  bool json = false;
};

nlohmann::json weights_json(const anim::EmotionWeights& w) {
  nlohmann::json emotion = nlohmann::json::object();
  for (std::size_t i = 0; i < anim::kEmotionCount; ++i) emotion[std::string(anim::kEmotionNames[i])] = w[i];
  return emotion;
}

// The method data an analysis reads, loaded once per run.
struct AnalysisModels {
  anim::EmotionAnalyzer analyzer = anim::EmotionAnalyzer::load_default();
  anim::TextModels text = anim::TextModels::load_default();
};

std::string joined(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : " ") + p;
  return out;
}

// The line's analysis (docs/emotion.md, docs/text.md): top-level emotion, neutral share,
// intensity, dominant, lexical pinyin and spoken syllables, and per clause its text, normalised
// text, words, pinyin, spoken, initials and finals, weights, neutral share and intensity.
nlohmann::json analysis_json(const AnalysisModels& models, const std::string& text, const std::string& file, int line) {
  const anim::EmotionAnalysis a = models.analyzer.analyze(text, file, line);
  const std::vector<anim::TextRun> runs = anim::segment_line(models.text, text, file, line);
  const std::u32string chars = anim::decode_utf8(text, file, line);
  std::vector<std::string> line_spoken;
  nlohmann::json clauses = nlohmann::json::array();
  std::size_t run = 0;
  for (const anim::ClauseEmotion& c : a.clauses) {
    std::vector<std::string> normalised, words, pinyin, spoken, initials, finals;
    nlohmann::json english = nlohmann::json::array();  // the clause's Latin spans, said by the English voice
    for (; run < runs.size() && static_cast<std::size_t>(runs[run].column - 1) < c.end; ++run) {
      const anim::TextRun& r = runs[run];
      if (r.kind == anim::RunKind::pause) continue;
      normalised.push_back(r.text);
      if (r.kind == anim::RunKind::latin) {
        for (const std::string& w : split_fields(r.text, ' ')) words.push_back(w);
        english.push_back({{"text", r.written}, {"spoken", r.text}, {"column", r.column}});
        continue;
      }
      const std::u32string hanzi = anim::decode_utf8(r.text, file, line);
      for (const anim::Word& w : models.text.lexicon.segment(hanzi))
        words.push_back(anim::encode_utf8(std::u32string_view(hanzi).substr(w.start, w.length)));
      pinyin.insert(pinyin.end(), r.pinyin.begin(), r.pinyin.end());
      spoken.insert(spoken.end(), r.spoken.begin(), r.spoken.end());
      for (const std::string& s : r.spoken) {
        const anim::InitialFinal f = anim::initial_and_final(s);
        initials.push_back(f.initial);
        finals.push_back(f.final_part);
      }
    }
    line_spoken.insert(line_spoken.end(), spoken.begin(), spoken.end());
    clauses.push_back({{"text", anim::encode_utf8(std::u32string_view(chars).substr(c.begin, c.end - c.begin))},
                       {"normalised", joined(normalised)},
                       {"words", words},
                       {"pinyin", joined(pinyin)},
                       {"spoken", joined(spoken)},
                       {"initials", initials},
                       {"finals", finals},
                       {"english", english},
                       {"emotion", weights_json(c.weights)},
                       {"neutral", c.neutral},
                       {"intensity", c.intensity},
                       {"weight", c.weight}});
  }
  const std::optional<anim::Emotion> dominant = a.dominant();
  return {{"text", text},
          {"emotion", weights_json(a.weights)},
          {"neutral", a.neutral},
          {"intensity", a.intensity},
          {"dominant", dominant ? std::string(anim::kEmotionNames[static_cast<std::size_t>(*dominant)]) : "neutral"},
          {"pinyin", anim::to_pinyin_string(models.text, text)},
          {"spoken", joined(line_spoken)},
          {"clauses", clauses}};
}

int run_analyze(const AnalyzeOptions& o) {
  const auto& [text, batch, json] = o;
  if (text.has_value() == batch.has_value()) throw UsageError("analyze: give either TEXT or --batch FILE");
  if (text) {
    if (text->empty()) throw InputError("<argument>", 0, "empty text");
    const nlohmann::json a = analysis_json(AnalysisModels{}, *text, "<argument>", 0);
    if (json) {
      std::cout << a.dump() << '\n';
    } else {
      std::cout << "text       " << *text << "\npinyin     " << a["pinyin"].get<std::string>() << "\ndominant   "
                << a["dominant"].get<std::string>() << "\nintensity  " << a["intensity"].get<double>() << "\nneutral    " << a["neutral"].get<double>()
                << "\nspoken     " << a["spoken"].get<std::string>() << '\n';
      for (const auto& [name, weight] : a["emotion"].items())
        std::cout << "  " << name << ' ' << weight.get<double>() << '\n';
    }
    return 0;
  }
  if (!json) throw UsageError("analyze: --batch writes JSON Lines; add --json");
  std::ifstream in(*batch, std::ios::binary);
  if (!in) throw InputError(*batch, 0, "cannot open batch file");
  const AnalysisModels models;
  // One JSON object per input line, in order: its analysis, or for a line that cannot be
  // analysed {"line", "error"}; the exit code says whether any line failed.
  bool all_analysed = true;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);  // byte-order mark
    nlohmann::json row;
    try {
      if (line.empty()) throw InputError(*batch, number, "empty line");
      anim::decode_utf8(line, *batch, number);
      row = analysis_json(models, line, *batch, number);
      row["line"] = number;
    } catch (const InputError& e) {
      row = {{"line", number}, {"error", e.what()}};
      all_analysed = false;
    }
    std::cout << row.dump() << '\n';
  }
  if (number == 0) throw InputError(*batch, 0, "batch file has no lines");
  return all_analysed ? 0 : 2;
}

}  // namespace

Command add_analyze_command(CLI::App& app) {
  auto options = std::make_shared<AnalyzeOptions>();
  CLI::App* command = app.add_subcommand("analyze", "emotion weights and pinyin of a text");
  command->add_option("TEXT", options->text, "the text");
  command->add_option("--batch", options->batch, "one text per line; writes JSON Lines");
  command->add_flag("--json", options->json, "print JSON");
  return {command, [options] { return run_analyze(*options); }};
}

}  // namespace mien::cli
