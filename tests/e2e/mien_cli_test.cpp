// End-to-end: the mien executable on small scripts. Frames are rendered at the preview preset;
// the assertions are on what is written, never on how long it takes.
#include "base/temporary_file.h"

#include <Imath/ImathVec.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/color.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Imath/ImathVec.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <cmath>

#include <csignal>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

struct MienRun {
  int exit_code;
  std::string err, out;
};

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A little-endian 32-bit field of a PC2 file (the format's byte order; this host's too).
template <typename T>
T field(const std::string& bytes, std::size_t at) {
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof value);
  return value;
}

// The `v` lines of an OBJ, read as the floats they were written from.
std::vector<Imath::V3f> obj_vertices(const fs::path& file) {
  std::vector<Imath::V3f> v;
  std::istringstream in(read_text(file));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) != 0) continue;
    Imath::V3f p;
    const char* s = line.data() + 1;
    for (int axis = 0; axis < 3; ++axis) s = std::from_chars(s + 1, line.data() + line.size(), p[axis]).ptr;
    v.push_back(p);
  }
  return v;
}

MienRun mien(const std::string& args) {
  const fs::path base = fs::temp_directory_path() / ("mien_e2e_" + std::to_string(::getpid()));
  const fs::path err = base.string() + ".err", out = base.string() + ".out";
  const std::string command = std::string(MIEN_BINARY) + " " + args + " 2>" + err.string() + " >" + out.string();
  const int status = std::system(command.c_str());
  MienRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(err), read_text(out)};
  fs::remove(err);
  fs::remove(out);
  return r;
}

std::string data(const std::string& name) { return std::string(MIEN_E2E_DATA) + "/" + name; }

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mien_e2e_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  return dir;
}

// A copy of the built ICT head's glTF needs its skin maps beside it (the glTF names them
// relative to itself; a missing image is an input error).
void copy_head_maps(const fs::path& dir) {
  for (const char* map : {"skin_albedo.exr", "skin_roughness.exr", "lashes.exr"})
    fs::copy_file(fs::path(MIEN_ICT_CHARACTER_GLTF).parent_path() / map, dir / map, fs::copy_options::overwrite_existing);
}

OIIO::ImageBuf read_exr(const fs::path& file) {
  OIIO::ImageBuf image(file.string());
  EXPECT_TRUE(image.read(0, 0, true)) << file;
  return image;
}

bool identical(const fs::path& a, const fs::path& b) {
  const OIIO::ImageBuf ia = read_exr(a), ib = read_exr(b);
  const auto result = OIIO::ImageBufAlgo::compare(ia, ib, 0.0f, 0.0f);
  return !result.error && result.nfail == 0 && result.maxerror == 0.0;
}

TEST(MienRender, ThreeTinyFramesAreDeterministicAcrossThreadsAndRanges) {
  const fs::path full = scratch("full"), part = scratch("part");
  const MienRun a = mien("render " + data("tiny.script") + " -o " + full.string() + " --frames 1-3 --threads 2");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const MienRun b = mien("render " + data("tiny.script") + " -o " + part.string() + " --frames 3-3 --threads 1");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  for (const char* f : {"tiny.0001.exr", "tiny.0002.exr", "tiny.0003.exr", "tiny.wav", "timeline.json", "manifest.json"})
    EXPECT_TRUE(fs::exists(full / f)) << f;
  EXPECT_FALSE(fs::exists(full / "tiny.0004.exr"));
  // The contact sheet waits for the whole shot: a chunk's frames would not show it.
  EXPECT_FALSE(fs::exists(full / "tiny.contact.png"));
  EXPECT_TRUE(identical(full / "tiny.0003.exr", part / "tiny.0003.exr"));
  // One progress line per rendered frame.
  EXPECT_NE(a.err.find("frame 3 (3 of 3)"), std::string::npos) << a.err;
  for (const auto& entry : fs::directory_iterator(full))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();

  const OIIO::ImageBuf frame = read_exr(full / "tiny.0001.exr");
  const OIIO::ImageSpec& spec = frame.spec();
  EXPECT_EQ(spec.format, OIIO::TypeDesc::HALF);
  EXPECT_NE(spec.channelindex("A"), -1);
  EXPECT_NE(spec.channelindex("depth.Z"), -1);
  EXPECT_NE(spec.find_attribute("chromaticities"), nullptr);
}

fs::path reference_dir() { return fs::path(MIEN_E2E_DATA).parent_path() / "reference"; }

// The thresholds the reference frame is judged by, kept beside it (docs/TESTING.md).
std::string reference_thresholds() {
  std::ifstream in(reference_dir() / "tiny.0016.compare");
  std::string line;
  std::getline(in, line);
  return line;
}

// The look of the whole pipeline (character, animation, materials, light, colour) against a
// committed frame, judged by `mien compare` as a studio would judge its own. The reference has
// 1024 samples and this render 256, with the noise-aware thresholds of tiny.0016.compare, so a
// change in how random numbers are used passes while a 2 % brightness change, a one-pixel shift
// or a wrong colour space fails (MienCompare below, measurements in docs/TESTING.md). The test
// never rewrites the reference: tests/e2e/regenerate_reference.sh writes a new one beside it.
TEST(MienRender, SpeakingFrameMatchesReference) {
  const fs::path dir = scratch("reference");
  const MienRun r = mien("render " + data("tiny.script") + " -o " + dir.string() +
                         " --frames 16-16 --resolution 160x90 --samples 256 --character mediapipe");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string thresholds = reference_thresholds();
  ASSERT_FALSE(thresholds.empty());
  const MienRun c = mien("compare " + (reference_dir() / "tiny.0016.exr").string() + " " +
                         (dir / "tiny.0016.exr").string() + " " + thresholds + " --diff " + (dir / "diff.exr").string());
  EXPECT_EQ(c.exit_code, 0) << "new frame " << dir / "tiny.0016.exr" << ", difference " << dir / "diff.exr";
}

// A copy of the reference's R, G, B, A with `change` applied, written to `file`.
template <typename Change>
fs::path changed_reference(const fs::path& file, Change change) {
  OIIO::ImageBuf ref = read_exr(reference_dir() / "tiny.0016.exr");
  const int rgba[] = {ref.spec().channelindex("R"), ref.spec().channelindex("G"), ref.spec().channelindex("B"),
                      ref.spec().channelindex("A")};
  OIIO::ImageBuf out = change(OIIO::ImageBufAlgo::channels(ref, 4, rgba, {}, {"R", "G", "B", "A"}));
  fs::create_directories(file.parent_path());
  EXPECT_TRUE(out.write(file.string())) << out.geterror();
  return file;
}

MienRun compare(const std::string& args) { return mien("compare " + args); }

// The reference's own thresholds fail each change a look regression is about, and pass the
// reference against itself.
TEST(MienCompare, ReferenceThresholdsCatchBrightnessShiftAndColourSpace) {
  const fs::path dir = scratch("compare_changes");
  const std::string ref = (reference_dir() / "tiny.0016.exr").string(), t = " " + reference_thresholds();
  const auto brighter = changed_reference(dir / "brighter.exr", [](const OIIO::ImageBuf& a) {
    return OIIO::ImageBufAlgo::mul(a, {1.02f, 1.02f, 1.02f, 1.0f});
  });
  const auto shifted = changed_reference(dir / "shifted.exr", [](const OIIO::ImageBuf& a) {
    return OIIO::ImageBufAlgo::circular_shift(a, 1, 0);
  });
  // The frame's ACEScg values read as linear Rec.709: the mistake of a missing colour transform.
  const auto wrong_space = changed_reference(dir / "wrong_space.exr", [](const OIIO::ImageBuf& a) {
    OIIO::ColorConfig config((fs::path(MIEN_DATA_DIR) / "looks/config.ocio").string());
    return OIIO::ImageBufAlgo::colorconvert(a, "Linear sRGB", "ACEScg", true, "", "", &config);
  });
  const auto same = changed_reference(dir / "same.exr", [](const OIIO::ImageBuf& a) { return a; });
  const MienRun pass = compare(ref + " " + same.string() + t);
  EXPECT_EQ(pass.exit_code, 0) << pass.out << pass.err;
  EXPECT_EQ(pass.out.rfind("PASS: ", 0), 0u) << pass.out;
  for (const fs::path& changed : {brighter, shifted, wrong_space}) {
    const MienRun r = compare(ref + " " + changed.string() + t);
    EXPECT_EQ(r.exit_code, 1) << changed << ": " << r.out << r.err;
    EXPECT_EQ(r.out.rfind("FAIL: ", 0), 0u) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
  // Without the bias statistic a 2 % brightness change hides in the noise allowance: the bias is
  // what catches it.
  const std::string no_bias = t.substr(0, t.find(" --failbias"));
  EXPECT_EQ(compare(ref + " " + brighter.string() + no_bias).exit_code, 0);
}

// idiff's rules: --failpercent allows that share of pixels over --fail, --hardfail caps any one;
// the difference image is |NEW − REF|.
TEST(MienCompare, IdiffThresholdsAndDifferenceImage) {
  const fs::path dir = scratch("compare_idiff");
  const std::string ref = (reference_dir() / "tiny.0016.exr").string();
  // One pixel of 160 x 90 changed by 0.5 in R.
  const auto one_pixel = changed_reference(dir / "one_pixel.exr", [](const OIIO::ImageBuf& a) {
    OIIO::ImageBuf b = a;
    float px[4];
    b.getpixel(10, 20, px);
    px[0] += 0.5f;
    b.setpixel(10, 20, px);
    return b;
  });
  const auto reference_rgba = changed_reference(dir / "ref.exr", [](const OIIO::ImageBuf& a) { return a; });
  const std::string pair = reference_rgba.string() + " " + one_pixel.string();
  EXPECT_EQ(compare(pair + " --fail 0.1").exit_code, 1);
  EXPECT_EQ(compare(pair + " --fail 0.1 --failpercent 0.01").exit_code, 0);   // 1 pixel = 0.0069 %
  EXPECT_EQ(compare(pair + " --fail 0.1 --failpercent 0.005").exit_code, 1);  // a percentage, not a fraction
  EXPECT_EQ(compare(pair + " --fail 0.1 --failpercent 0.01 --hardfail 0.4").exit_code, 1);
  const MienRun warn = compare(pair + " --fail 1 --warn 0.1");
  EXPECT_EQ(warn.exit_code, 0);
  EXPECT_EQ(warn.out.rfind("WARN: ", 0), 0u) << warn.out;
  ASSERT_EQ(compare(pair + " --fail 1 --diff " + (dir / "diff.exr").string()).exit_code, 0);
  const OIIO::ImageBuf diff = read_exr(dir / "diff.exr");
  float px[4];
  diff.getpixel(10, 20, px);
  EXPECT_NEAR(px[0], 0.5f, 1e-3f);
  const auto stats = OIIO::ImageBufAlgo::computePixelStats(diff);
  EXPECT_NEAR(stats.max[0], 0.5, 1e-3);
  EXPECT_EQ(stats.max[1], 0.0);
}

// Two frame sequences: frames matched by name; a missing frame fails; bad input is exit 2 with
// one line and no difference image written.
TEST(MienCompare, SequencesAndBadInput) {
  const fs::path dir = scratch("compare_sequences");
  const auto same = [](const OIIO::ImageBuf& a) { return a; };
  changed_reference(dir / "ref" / "shot.0001.exr", same);
  changed_reference(dir / "ref" / "shot.0002.exr", same);
  changed_reference(dir / "new" / "shot.0001.exr", same);
  changed_reference(dir / "new" / "shot.0002.exr", same);
  const std::string seqs = (dir / "ref").string() + " " + (dir / "new").string();
  const MienRun pass = compare(seqs + " --diff " + (dir / "diffs").string());
  EXPECT_EQ(pass.exit_code, 0) << pass.out << pass.err;
  EXPECT_NE(pass.out.find("PASS: 0 of 2 frames failed"), std::string::npos) << pass.out;
  EXPECT_TRUE(fs::exists(dir / "diffs" / "shot.0002.exr"));
  fs::remove(dir / "new" / "shot.0002.exr");
  const MienRun missing = compare(seqs);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.out.find("shot.0002.exr: FAIL: missing from"), std::string::npos) << missing.out;

  std::ofstream(dir / "new" / "shot.0002.exr") << "not an image";
  const std::string ref = (dir / "ref" / "shot.0001.exr").string();
  for (const std::string& args :
       {seqs + " --diff " + (dir / "bad_diffs").string(), ref + " " + (dir / "new" / "shot.0002.exr").string(),
        ref + " " + (dir / "nothing.exr").string(), ref + " " + (dir / "new").string(),
        ref + " " + ref + " --channels R,G,Q", ref + " " + ref + " --fail -1"}) {
    const MienRun r = compare(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "bad_diffs"));
}

// docs/timeline.md's field table, row by row: the backquoted names of the row for `field`.
std::string timeline_doc_row(const std::string& field) {
  std::ifstream in(fs::path(MIEN_DATA_DIR) / "docs/timeline.md");
  std::string row;
  while (std::getline(in, row))
    if (row.rfind("| `" + field + "` |", 0) == 0) return row;
  return "";
}

bool names(const std::string& row, const std::string& name) { return row.find("`" + name + "`") != std::string::npos; }

// Every key a real timeline.json holds (a Mandarin and an English line) is named in its row of
// docs/timeline.md, nested keys included, and the enumerated values are the documented ones.
TEST(MienRender, TimelineMatchesItsDocumentation) {
  const fs::path dir = scratch("timeline_doc");
  fs::create_directories(dir);
  std::ofstream(dir / "two.script") << "{happiness=1} 你好\nHello there.\n";
  const MienRun r = mien("animate " + (dir / "two.script").string() + " -o " + (dir / "out").string() + " --frames 1-2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json t = nlohmann::json::parse(std::ifstream(dir / "out" / "timeline.json"));
  for (const auto& [key, value] : t.items()) {
    const bool array = value.is_array();
    const std::string row = timeline_doc_row(array ? key + "[]" : key);
    ASSERT_FALSE(row.empty()) << "docs/timeline.md has no row for " << key;
    if (!array) continue;
    ASSERT_FALSE(value.empty()) << key;
    for (const auto& element : value)
      for (const auto& [field, v] : element.items()) {
        EXPECT_TRUE(names(row, field)) << key << "[]." << field << " is not in docs/timeline.md";
        if (v.is_object())
          for (const auto& [sub, unused] : v.items()) EXPECT_TRUE(names(row, sub)) << key << "[]." << field << "." << sub;
      }
  }
  std::set<std::string> languages, sources;
  for (const auto& p : t["phonemes"]) languages.insert(p["language"].get<std::string>());
  for (const auto& l : t["lines"]) sources.insert(l["emotion_source"].get<std::string>());
  EXPECT_EQ(languages.size(), 2u);
  for (const auto& l : languages) EXPECT_TRUE(names(timeline_doc_row("phonemes[]"), l)) << "language " << l;
  EXPECT_EQ(sources.size(), 2u);
  for (const auto& s : sources) EXPECT_TRUE(names(timeline_doc_row("lines[]"), s)) << "emotion_source " << s;
}

TEST(MienRender, TimelineDescribesTheShot) {
  const fs::path dir = scratch("animate");
  const MienRun r = mien("animate " + data("tiny.script") + " -o " + dir.string() + " --frames 1-2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(dir / "timeline.json");
  const nlohmann::json t = nlohmann::json::parse(in);
  EXPECT_EQ(t["fps"].get<double>(), 24.0);
  ASSERT_EQ(t["lines"].size(), 1u);
  EXPECT_EQ(t["lines"][0]["pinyin"], "ni3 hao3");
  EXPECT_DOUBLE_EQ(t["lines"][0]["emotion"]["happiness"].get<double>(), 1.0);
  EXPECT_FALSE(t["phonemes"].empty());
  const int frames = static_cast<int>(t["frames"].size());
  EXPECT_EQ(frames, static_cast<int>(std::ceil(t["duration"].get<double>() * 24.0)));
  // The mouth opens while the line is spoken; before it the lips rest closed (docs/timeline.md).
  const double neutral = t["frames"][0]["lip_gap"].get<double>();
  double widest = 0;
  for (const auto& f : t["frames"]) widest = std::max(widest, f["lip_gap"].get<double>());
  EXPECT_LT(neutral, 0.01);
  EXPECT_GT(widest, neutral + 0.08);
  EXPECT_EQ(t["lip_mode"], "coarticulation");
  // The meshes (docs/exports.md): the rest OBJ and a point cache of the --frames range; one OBJ
  // a frame only with --obj-sequence (MienAnimate.ObjSequenceAndMddAreThePointCachesFrames).
  const std::vector<Imath::V3f> rest = obj_vertices(dir / "tiny.obj");
  const std::string pc2 = read_text(dir / "tiny.pc2");
  ASSERT_EQ(pc2.size(), 32 + 2 * rest.size() * 12);
  EXPECT_EQ(pc2.substr(0, 12), std::string("POINTCACHE2\0", 12));
  EXPECT_EQ(field<std::int32_t>(pc2, 16), static_cast<std::int32_t>(rest.size()));
  EXPECT_EQ(field<float>(pc2, 20), 1.0f);  // the start frame
  EXPECT_EQ(field<std::int32_t>(pc2, 28), 2);
  EXPECT_FALSE(fs::exists(dir / "tiny.0001.obj"));
  EXPECT_FALSE(fs::exists(dir / "tiny.mdd"));
  // The exports (docs/exports.md), for the whole shot whatever --frames says.
  std::ifstream csv(dir / "tiny.arkit.csv");
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("Timecode,BlendShapeCount,EyeBlinkLeft,", 0), 0u);
  int rows = 0;
  while (std::getline(csv, row)) ++rows;
  EXPECT_EQ(rows, frames);
  std::ifstream arkit(dir / "tiny.arkit.json");
  EXPECT_EQ(nlohmann::json::parse(arkit)["frames"].size(), static_cast<std::size_t>(frames));
  std::ifstream cues(dir / "tiny.rhubarb.tsv");
  std::getline(cues, row);
  EXPECT_EQ(row, "0.00\tX");
}

TEST(MienAnimate, SpeaksTheUmlautSyllables) {
  const fs::path dir = scratch("umlaut");
  fs::create_directories(dir);
  std::ofstream(dir / "umlaut.script") << "女人的效率，疟疾。\n";
  const MienRun r = mien("animate " + (dir / "umlaut.script").string() + " -o " + (dir / "out").string() + " --frames 1-1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json t = nlohmann::json::parse(std::ifstream(dir / "out" / "timeline.json"));
  EXPECT_EQ(t["lines"][0]["pinyin"], "nv3 ren2 de5 xiao4 lv4 nve4 ji2");
}

// A WAV file's sample rate and sample count (the 44-byte header mien writes).
std::pair<uint32_t, std::size_t> wav_rate_and_samples(const fs::path& file) {
  const std::string b = read_text(file);
  const auto u32 = [&](std::size_t o) {
    return static_cast<uint32_t>(static_cast<unsigned char>(b[o]) | static_cast<unsigned char>(b[o + 1]) << 8 |
                                 static_cast<unsigned char>(b[o + 2]) << 16 | static_cast<uint32_t>(static_cast<unsigned char>(b[o + 3])) << 24);
  };
  return {u32(24), u32(40) / 2};
}

// An actor's take stands in: espeak at 0.8 times the rate (or `rate`) and another pitch (mien_speak).
void record_take(const fs::path& wav, const std::string& text, int rate = 140) {
  const std::string command = std::string(MIEN_SPEAK_BINARY) + " --rate " + std::to_string(rate) + " --pitch 70 " + wav.string() +
                              " english '" + text + "' >/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}

TEST(MienAnimate, ARecordingTimesTheLineAndIsTheShotsSound) {
  const fs::path dir = scratch("take");
  fs::create_directories(dir);
  std::ofstream(dir / "take.script") << "Hello there, how are you?\nFine.\n";
  record_take(dir / "one.wav", "Hello there, how are you?");
  record_take(dir / "two.wav", "Fine.");
  const MienRun r = mien("animate " + (dir / "take.script").string() + " --audio " + (dir / "one.wav").string() + " --audio " +
                         (dir / "two.wav").string() + " -o " + (dir / "out").string() + " --frames 1-2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // a take of the line: no warning
  const nlohmann::json t = nlohmann::json::parse(std::ifstream(dir / "out" / "timeline.json"));
  // Each line lasts as long as its take; the shot's WAV is 48 kHz and the timeline's length.
  const auto [take_rate, take_samples] = wav_rate_and_samples(dir / "one.wav");
  EXPECT_NEAR(t["lines"][0]["end"].get<double>() - t["lines"][0]["start"].get<double>(), double(take_samples) / take_rate, 1e-9);
  const auto [rate, samples] = wav_rate_and_samples(dir / "out" / "take.wav");
  EXPECT_EQ(rate, 48000u);
  EXPECT_EQ(samples, static_cast<std::size_t>(std::llround(t["duration"].get<double>() * 48000)));
  // The phonemes follow the take: the comma's pause lies where the slower take pauses, later
  // than espeak's own rendition would put it.
  const MienRun plain = mien("animate " + (dir / "take.script").string() + " -o " + (dir / "plain").string() + " --frames 1-1");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const nlohmann::json p = nlohmann::json::parse(std::ifstream(dir / "plain" / "timeline.json"));
  const double take_comma = t["lines"][0]["pauses"][0]["start"], espeak_comma = p["lines"][0]["pauses"][0]["start"];
  EXPECT_GT(take_comma - t["lines"][0]["start"].get<double>(), 1.15 * (espeak_comma - p["lines"][0]["start"].get<double>()));
  double last_end = 0;
  for (const auto& ph : t["phonemes"]) {
    EXPECT_GE(ph["start"].get<double>(), last_end - 1e-9);
    last_end = ph["end"];
  }
}

TEST(MienAnimate, ATakeTwiceAsLongWarnsAndSilenceOrAMissingTakeIsAnError) {
  const fs::path dir = scratch("bad_take");
  fs::create_directories(dir);
  std::ofstream(dir / "one.script") << "Hello there.\n";
  const std::string script = (dir / "one.script").string();
  record_take(dir / "twice.wav", "Hello there. Hello there.", 175);  // the line said twice: about twice as long
  const MienRun twice = mien("animate " + script + " --audio " + (dir / "twice.wav").string() + " -o " + (dir / "a").string() + " --frames 1-1");
  EXPECT_EQ(twice.exit_code, 0) << twice.err;
  EXPECT_NE(twice.err.find("mien: warning: " + (dir / "twice.wav").string() + ": the recording may not match the line's text"),
            std::string::npos) << twice.err;
  // Silence: one second of digital zeros.
  std::string silence = read_text(dir / "twice.wav").substr(0, 44) + std::string(44100, '\0');
  for (int i = 0; i < 4; ++i) silence[40 + i] = static_cast<char>((44100u >> (8 * i)) & 0xff);
  std::ofstream(dir / "silence.wav", std::ios::binary) << silence;
  const MienRun silent = mien("animate " + script + " --audio " + (dir / "silence.wav").string() + " -o " + (dir / "b").string());
  EXPECT_EQ(silent.exit_code, 2);
  EXPECT_EQ(silent.err, "mien: " + (dir / "silence.wav").string() + ": recording is silent (its loudest 25 ms are at -120 dBFS)\n");
  EXPECT_FALSE(fs::exists(dir / "b"));
  const MienRun two = mien("animate " + script + " --audio " + (dir / "twice.wav").string() + " --audio " + (dir / "twice.wav").string() +
                           " -o " + (dir / "c").string());
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_EQ(two.err, "mien: " + script + ": 1 dialogue lines but 2 recordings (--audio): give one a line, in order\n");
}

// Peak resident memory of one mien run (kilobytes), from the kernel's accounting of the child.
long peak_memory_kb(const std::vector<std::string>& args) {
  std::vector<char*> argv{const_cast<char*>(MIEN_BINARY)};
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    ::execv(MIEN_BINARY, argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  return usage.ru_maxrss;
}

// Poses are computed per frame, not kept for the shot: a script 30 times longer needs little
// more memory. (Keeping every frame's pose of the default head cost 25 kB per frame, 230 MB for
// the long script here.)
TEST(MienAnimate, MemoryDoesNotGrowWithEveryFramesPose) {
  const fs::path dir = scratch("long_shot");
  fs::create_directories(dir);
  const auto script = [&](const std::string& name, int lines) {
    std::ofstream out(dir / (name + ".script"));
    for (int i = 0; i < lines; ++i) out << (i % 2 ? "今天天气真好，我们去公园散步吧。\n" : "What a wonderful day!\n");
    return (dir / (name + ".script")).string();
  };
  const long short_kb = peak_memory_kb({"animate", script("short", 4), "-o", (dir / "short").string(), "--frames", "1-1"});
  const long long_kb = peak_memory_kb({"animate", script("long", 120), "-o", (dir / "long").string(), "--frames", "1-1"});
  const nlohmann::json t = nlohmann::json::parse(std::ifstream(dir / "long" / "timeline.json"));
  ASSERT_GT(t["frames"].size(), 8000u);
  // The long shot's sound (48000 16-bit samples a second) and per-frame values, with room.
  const double seconds = t["duration"].get<double>();
  EXPECT_LT(long_kb - short_kb, static_cast<long>(seconds * 2 * 48000 * 2 / 1024) + 32 * 1024)
      << "short " << short_kb << " kB, long " << long_kb << " kB, " << t["frames"].size() << " frames";
}

// A one-pixel frame has a one-pixel contact sheet (half size, at least a pixel); the sheet's
// layout once failed after the sound and timeline were written. The sheet is made once the
// whole shot is rendered.
TEST(MienRender, OnePixelFramesRender) {
  const fs::path dir = scratch("one_pixel");
  const MienRun r = mien("render " + data("tiny.script") + " -o " + dir.string() + " --resolution 1x1 --samples 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_exr(dir / "tiny.0001.exr").spec().width, 1);
  OIIO::ImageBuf sheet((dir / "tiny.contact.png").string());
  ASSERT_TRUE(sheet.read());
  EXPECT_EQ(sheet.spec().width, 4);  // 16 one-pixel tiles, four a row
  EXPECT_EQ(sheet.spec().height, 4);
}

std::string base64_decode(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (char c : text) {
    const auto v = alphabet.find(c);
    if (v == std::string::npos) break;  // '=' padding
    bits = (bits << 6) | static_cast<unsigned>(v), count += 6;
    if (count >= 8) out.push_back(static_cast<char>((bits >> (count -= 8)) & 0xFF));
  }
  return out;
}

std::string base64_encode(const std::string& bytes) {
  static const char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t left = std::min<std::size_t>(3, bytes.size() - i);
    unsigned n = 0;
    for (std::size_t k = 0; k < 3; ++k) n = (n << 8) | (k < left ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out.push_back(k <= left ? alphabet[(n >> (18 - 6 * k)) & 63] : '=');
  }
  return out;
}

// A head with one finite but far-out vertex used to stop Embree on an assertion (exit 134) after
// the sound and timeline were written.
TEST(MienRender, FarOutVertexIsAnInputErrorBeforeAnythingIsWritten) {
  const fs::path head = scratch("far_head");
  fs::create_directories(head);
  nlohmann::json gltf = nlohmann::json::parse(std::ifstream(MIEN_DEFAULT_CHARACTER_GLTF));
  std::string uri = gltf["buffers"][0]["uri"];
  const auto comma = uri.find(',');
  std::string bytes = base64_decode(uri.substr(comma + 1));
  const nlohmann::json& view = gltf["bufferViews"][gltf["accessors"][0]["bufferView"].get<int>()];
  const float far = 1e20f;
  // The x of the head's last own vertex: after it come the copies of seam vertices, which
  // _MIEN_VERTEX names (docs/character.md) and the loader welds to the head's own.
  const int weld = gltf["meshes"][0]["primitives"][0]["attributes"]["_MIEN_VERTEX"].get<int>();
  const std::size_t weld_offset = gltf["bufferViews"][gltf["accessors"][weld]["bufferView"].get<int>()].value("byteOffset", 0);
  int own = 0;
  for (std::uint32_t v = 0; own < gltf["accessors"][0]["count"].get<int>(); ++own) {
    std::memcpy(&v, bytes.data() + weld_offset + 4 * static_cast<std::size_t>(own), sizeof v);
    if (v != static_cast<std::uint32_t>(own)) break;
  }
  const int last = own - 1;
  std::memcpy(bytes.data() + view.value("byteOffset", 0) + 12 * last, &far, sizeof far);
  gltf["buffers"][0]["uri"] = uri.substr(0, comma + 1) + base64_encode(bytes);
  std::ofstream(head / "head.gltf") << gltf.dump();
  copy_head_maps(head);
  nlohmann::json keypoints = nlohmann::json::parse(std::ifstream(MIEN_DEFAULT_CHARACTER_KEYPOINTS));
  keypoints["mesh"] = "head.gltf";
  std::ofstream(head / "head.keypoints.json") << keypoints.dump();

  const fs::path out = scratch("far_head_out");
  const MienRun r = mien("render " + data("tiny.script") + " -o " + out.string() + " --frames 1-1 --samples 1 --character " +
                         (head / "head.gltf").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("head.gltf: vertex " + std::to_string(last) + " at (1e+20,"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A failed rename (timeline.json is a directory) used to leave its temporary; temporaries that
// killed runs left (kill -9) stayed after a successful re-run.
TEST(MienAnimate, LeavesNoTemporariesAndRemovesThoseOfDeadRuns) {
  const fs::path dir = scratch("temporaries");
  fs::create_directories(dir / "timeline.json" / "x");
  const MienRun blocked = mien("animate " + data("tiny.script") + " -o " + dir.string() + " --frames 1-1");
  EXPECT_EQ(blocked.exit_code, 1) << blocked.err;
  EXPECT_NE(blocked.err.find("timeline.json"), std::string::npos) << blocked.err;
  fs::remove_all(dir / "timeline.json");

  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string host = mien::temporary_sibling("x").filename().string().substr(std::string(".x.tmp").size());
  const std::string stale = ".tiny.0001.tmp" + std::to_string(dead) + host.substr(host.find('-')) + ".exr";
  std::ofstream(dir / stale) << "half a frame";
  const MienRun ok = mien("animate " + data("tiny.script") + " -o " + dir.string() + " --frames 1-1");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

struct BadInput {
  std::string name;  // the test's name
  std::string args;
  std::string message;  // the one line must contain this
};

class MienBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(MienBadInput, ExitsTwoWithOneLineAndWritesNothing) {
  const fs::path dir = scratch("bad");
  const MienRun r = mien(GetParam().args + " -o " + dir.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir));
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, MienBadInput,
    ::testing::Values(
        BadInput{"EmptyScript", "render " + data("empty.script"), "empty.script: script has no dialogue lines"},
        BadInput{"InvalidUtf8", "render " + data("invalid_utf8.script"), "invalid_utf8.script:2: invalid UTF-8 at byte 4"},
        BadInput{"UnknownCharacter", "render " + data("unknown_char.script"), "unknown_char.script:2:"},
        BadInput{"HanziWithoutReading", "render " + data("rare_hanzi.script"),
                 "rare_hanzi.script:2: no pinyin reading for U+5159"},
        BadInput{"MissingScript", "render " + data("missing.script"), "missing.script: cannot open script file"},
        BadInput{"ReversedFrameRange", "render " + data("tiny.script") + " --frames 5-2", "--frames 5-2 is outside the shot's frames 1-"},
        BadInput{"FrameRangePastTheEnd", "render " + data("tiny.script") + " --frames 1-100000", "is outside the shot's frames"},
        BadInput{"MissingCharacter", "render " + data("tiny.script") + " --character " + data("missing.gltf"), "missing.gltf"},
        BadInput{"MalformedCharacter", "render " + data("tiny.script") + " --character " + data("malformed.gltf"),
                 "malformed.gltf"},
        BadInput{"MaterialTextureOutOfRange", "render " + data("tiny.script") + " --character " + data("bad_texture_index.gltf"),
                 "bad_texture_index.gltf: materials[0].pbrMetallicRoughness.metallicRoughnessTexture.index: texture 3 does not exist"},
        BadInput{"MalformedKeypoints", "render " + data("tiny.script") + " --keypoints " + data("malformed.keypoints.json"),
                 "malformed.keypoints.json"},
        BadInput{"UnknownPreset", "render " + data("tiny.script") + " --preset cinema", "cinema"},
        BadInput{"MalformedFrameRange", "animate " + data("tiny.script") + " --frames x-2", "--frames 'x-2' is not A-B"},
        BadInput{"MalformedResolution", "render " + data("tiny.script") + " --resolution 12by4", "--resolution '12by4'"},
        BadInput{"MalformedScene", "render " + data("tiny.script") + " --scene " + data("malformed.scene.json"),
                 "malformed.scene.json:3: syntax error"},
        BadInput{"NanFrameRate", "render " + data("tiny.script") + " --fps nan", "--fps: 'nan' is not a frame rate"},
        BadInput{"ResolutionPastInt", "render " + data("tiny.script") + " --resolution 4294967306x10",
                 "--resolution '4294967306x10' is not WIDTHxHEIGHT"},
        BadInput{"ShotNameTooLongForAFileName", "animate " + data("long_shot_name.script"),
                 "long_shot_name.script:1: shot name 'aaa"},
        BadInput{"TagFieldGivenTwice", "animate " + data("repeated_tag_field.script"),
                 "repeated_tag_field.script:1: tag field 'anger' given twice"},
        BadInput{"SamplesOutOfRange", "render " + data("tiny.script") + " --samples 0", "--samples: Value 0 not in range"},
        BadInput{"MissingScene", "render " + data("tiny.script") + " --scene " + data("missing.scene.json"),
                 "missing.scene.json: cannot open scene file"},
        BadInput{"UnknownTagField", "animate " + data("unknown_tag_field.script"),
                 "unknown_tag_field.script:1: unknown tag field 'rage'"},
        BadInput{"TagValueOutOfRange", "animate " + data("tag_value_out_of_range.script"),
                 "tag_value_out_of_range.script:1: tag value for 'intensity' must be a number in [0, 1]"},
        BadInput{"MalformedPause", "animate " + data("malformed_pause.script"),
                 "malformed_pause.script:2: malformed pause '[pause 0.8]'"},
        BadInput{"MalformedRecording", "animate " + data("tiny.script") + " --audio " + data("malformed.wav"),
                 "malformed.wav: not a RIFF/WAVE file"},
        BadInput{"MissingRecording", "animate " + data("tiny.script") + " --audio " + data("missing.wav"),
                 "missing.wav: cannot open WAV file"},
        BadInput{"UnknownOption", "render " + data("tiny.script") + " --bogus", "--bogus"},
        BadInput{"MalformedRigHead", "rig " + data("malformed.gltf") + " --landmarks " + data("tiny.script"),
                 "malformed.gltf"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });

// The output directory class of bad input: -o names a file, or a path under one. Exit 2, one
// line naming the path, and the file in the way is left as it was.
TEST(MienBadOutputDirectory, ExitsTwoWithOneLineAndWritesNothing) {
  const fs::path dir = scratch("bad_output");
  fs::create_directories(dir);
  const fs::path file = dir / "a_file";
  std::ofstream(file) << "keep me";
  for (const fs::path& out : {file, file / "shot"})
    for (const std::string command : {"animate", "render --resolution 8x8 --samples 1"}) {
      const MienRun r = mien(command + " " + data("tiny.script") + " -o " + out.string() + " --frames 1-1");
      EXPECT_EQ(r.exit_code, 2) << command << " " << out << ": " << r.err;
      EXPECT_NE(r.err.find(out.string() + ": cannot create output directory"), std::string::npos) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      std::ifstream in(file);
      std::string kept;
      std::getline(in, kept);
      EXPECT_EQ(kept, "keep me");
      EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
    }
}

// --obj-sequence writes one OBJ a frame of the range and --mdd the MDD cache: each frame's OBJ
// is the PC2's sample of that frame, and the MDD holds the same points (big-endian).
TEST(MienAnimate, ObjSequenceAndMddAreThePointCachesFrames) {
  const fs::path dir = scratch("obj_sequence");
  const MienRun r = mien("animate " + data("tiny.script") + " -o " + dir.string() + " --frames 2-3 --obj-sequence --mdd");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir / "tiny.0001.obj"));
  EXPECT_FALSE(fs::exists(dir / "tiny.0004.obj"));
  const std::string pc2 = read_text(dir / "tiny.pc2"), mdd = read_text(dir / "tiny.mdd");
  const std::size_t n = obj_vertices(dir / "tiny.obj").size();
  ASSERT_EQ(pc2.size(), 32 + 2 * n * 12);
  ASSERT_EQ(mdd.size(), 8 + 2 * 4 + 2 * n * 12);
  EXPECT_EQ(field<float>(pc2, 20), 2.0f);
  for (int k = 0; k < 2; ++k) {
    const std::vector<Imath::V3f> frame = obj_vertices(dir / ("tiny.000" + std::to_string(2 + k) + ".obj"));
    ASSERT_EQ(frame.size(), n);
    std::size_t differ = 0, mdd_differ = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (int axis = 0; axis < 3; ++axis) {
        const std::size_t at = (k * n + i) * 12 + axis * 4;
        differ += field<float>(pc2, 32 + at) != frame[i][axis];
        std::uint32_t big = field<std::uint32_t>(mdd, 16 + at);
        big = __builtin_bswap32(big);
        float value;
        std::memcpy(&value, &big, 4);
        mdd_differ += value != frame[i][axis];
      }
    EXPECT_EQ(differ, 0u) << "frame " << 2 + k;
    EXPECT_EQ(mdd_differ, 0u) << "frame " << 2 + k;
  }
}

TEST(MienAnimate, UserCharacterBringsItsKeypointsFromBesideIt) {
  // A user's head: the default character under another name, in a folder of its own.
  const fs::path head = scratch("user_head");
  fs::create_directories(head);
  fs::copy_file(MIEN_DEFAULT_CHARACTER_GLTF, head / "head.gltf");
  copy_head_maps(head);
  const fs::path out = scratch("user_head_out");
  const MienRun missing = mien("animate " + data("tiny.script") + " -o " + out.string() + " --frames 1-1 --character " +
                               (head / "head.gltf").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find((head / "head.keypoints.json").string()), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(out));

  nlohmann::json keypoints = nlohmann::json::parse(std::ifstream(MIEN_DEFAULT_CHARACTER_KEYPOINTS));
  keypoints["mesh"] = "head.gltf";
  std::ofstream(head / "head.keypoints.json") << keypoints.dump();
  const MienRun found = mien("animate " + data("tiny.script") + " -o " + out.string() + " --frames 1-1 --character " +
                             (head / "head.gltf").string());
  EXPECT_EQ(found.exit_code, 0) << found.err;
  EXPECT_TRUE(fs::exists(out / "tiny.obj"));
  EXPECT_TRUE(fs::exists(out / "tiny.pc2"));
}

// A head's own glTF base colour texture reaches the frame: the ICT head with a flat grey PNG
// (sRGB code 150) as its skin's and lips' baseColorTexture shows that grey, decoded to linear
// (the sRGB curve computed here; grey stays grey in ACEScg), in the albedo AOV at the nose.
TEST(MienRender, AHeadsBaseColorTextureReachesTheFrame) {
  const fs::path head = scratch("textured_head");
  fs::create_directories(head);
  copy_head_maps(head);
  OIIO::ImageBuf grey(OIIO::ImageSpec(4, 4, 3, OIIO::TypeDesc::UINT8));
  const float code = 150.0f / 255.0f, rgb[3] = {code, code, code};
  OIIO::ImageBufAlgo::fill(grey, rgb);
  ASSERT_TRUE(grey.write((head / "grey.png").string()));
  nlohmann::json gltf = nlohmann::json::parse(std::ifstream(MIEN_ICT_CHARACTER_GLTF));
  for (auto& image : gltf["images"])
    if (image["uri"] == "skin_albedo.exr") image["uri"] = "grey.png";
  std::ofstream(head / "head.gltf") << gltf.dump();
  nlohmann::json keypoints = nlohmann::json::parse(std::ifstream(MIEN_ICT_CHARACTER_KEYPOINTS));
  keypoints["mesh"] = "head.gltf";
  std::ofstream(head / "head.keypoints.json") << keypoints.dump();
  const fs::path out = scratch("textured_head_out");
  const MienRun r = mien("render " + data("tiny.script") + " -o " + out.string() +
                         " --frames 1-1 --resolution 48x27 --samples 1 --character " + (head / "head.gltf").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  OIIO::ImageBuf frame = read_exr(out / "tiny.0001.exr");
  const int albedo = frame.spec().channelindex("albedo.R");
  ASSERT_GE(albedo, 0);
  const float want = std::pow((code + 0.055f) / 1.055f, 2.4f);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(frame.getchannel(24, 13, 0, albedo + c), want, 2e-3f) << c;
  fs::remove_all(head);
  fs::remove_all(out);
}

// `mien rig` makes a working rig from 68 landmark vertices: here the ICT-FaceKit head's own (its
// face vertices keep the kit's numbering), for a copy of the head under another name.
TEST(MienRig, LandmarksGiveARigTheShotRuns) {
  const fs::path head = scratch("rigged_head");
  fs::create_directories(head);
  fs::copy_file(MIEN_ICT_CHARACTER_GLTF, head / "head.gltf");
  copy_head_maps(head);
  const fs::path landmarks = fs::path(MIEN_DATA_DIR) / "anim/face/data/ict-facekit/landmarks.json";
  const MienRun rigged = mien("rig " + (head / "head.gltf").string() + " --landmarks " + landmarks.string());
  ASSERT_EQ(rigged.exit_code, 0) << rigged.err;
  const nlohmann::json rig = nlohmann::json::parse(std::ifstream(head / "head.keypoints.json"));
  const nlohmann::json built = nlohmann::json::parse(std::ifstream(MIEN_ICT_CHARACTER_KEYPOINTS));
  EXPECT_EQ(rig["keypoints"], built["keypoints"]);  // the same rules as the build-time rig
  EXPECT_EQ(rig["regions"].size(), 2u);
  const fs::path out = scratch("rigged_head_out");
  const MienRun run = mien("animate " + data("tiny.script") + " -o " + out.string() + " --frames 1-1 --character " +
                           (head / "head.gltf").string());
  EXPECT_EQ(run.exit_code, 0) << run.err;

  // 67 landmarks: one line naming the file, exit 2, no rig written.
  const fs::path bad = head / "bad_landmarks.json";
  nlohmann::json short_list = nlohmann::json::parse(std::ifstream(landmarks));
  short_list["landmarks"].erase(short_list["landmarks"].size() - 1);
  std::ofstream(bad) << short_list.dump();
  const MienRun refused = mien("rig " + (head / "head.gltf").string() + " --landmarks " + bad.string() + " -o " +
                               (head / "bad.keypoints.json").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find(bad.string()), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_FALSE(fs::exists(head / "bad.keypoints.json"));
}

TEST(MienAnalyze, BatchWritesJsonLines) {
  const fs::path dir = scratch("analyze");
  fs::create_directories(dir);
  {
    std::ofstream batch(dir / "lines.txt");
    batch << "这个服务真是太差了！\nWhat a wonderful day!\nWe paid $5 on the 3rd at 10:30 pm!\n";
  }
  const std::string out = (dir / "out.jsonl").string();
  const std::string command = std::string(MIEN_BINARY) + " analyze --batch " + (dir / "lines.txt").string() + " --json > " + out;
  ASSERT_EQ(std::system(command.c_str()), 0);
  std::ifstream in(out);
  std::string line;
  std::vector<nlohmann::json> rows;
  while (std::getline(in, line)) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0]["dominant"], "anger");
  EXPECT_EQ(rows[1]["dominant"], "happiness");
  // An English line's numbers and abbreviations, spelt out as espeak is given them (docs/text.md).
  ASSERT_EQ(rows[2]["clauses"].size(), 1u);
  EXPECT_EQ(rows[2]["clauses"][0]["normalised"], "We paid five dollars on the third at ten thirty pee em");
  double sum = 0;
  for (const auto& [name, w] : rows[0]["emotion"].items()) sum += w.get<double>();
  EXPECT_NEAR(sum, 1.0, 1e-9);
}

// One bad line no longer fails the batch: every input line gets its object, the bad ones an
// error naming the line, and the exit code (2) says that some line failed. A byte-order mark
// is not part of the first line's text.
TEST(MienAnalyze, BatchAnswersEveryLineAndReportsBadOnes) {
  const fs::path dir = scratch("analyze_bad");
  fs::create_directories(dir);
  std::ofstream(dir / "lines.txt") << "\xEF\xBB\xBFWhat a wonderful day!\n\nbad \xFF byte\n这个服务真是太差了！\n";
  const std::string out = (dir / "out.jsonl").string();
  const std::string command =
      std::string(MIEN_BINARY) + " analyze --batch " + (dir / "lines.txt").string() + " --json > " + out + " 2>/dev/null";
  const int status = std::system(command.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(out);
  std::string line;
  std::vector<nlohmann::json> rows;
  while (std::getline(in, line)) rows.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(rows.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(rows[i]["line"], i + 1);
  EXPECT_EQ(rows[0]["text"], "What a wonderful day!");
  EXPECT_EQ(rows[0]["dominant"], "happiness");
  EXPECT_NE(rows[1]["error"].get<std::string>().find("lines.txt:2: empty line"), std::string::npos) << rows[1];
  EXPECT_NE(rows[2]["error"].get<std::string>().find("lines.txt:3: invalid UTF-8 at byte 5"), std::string::npos)
      << rows[2];
  EXPECT_FALSE(rows[2].contains("text"));
  EXPECT_EQ(rows[3]["dominant"], "anger");
}

// Planned shots (mien plan), chunks, resume and progress.

std::string file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> events;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    EXPECT_TRUE(nlohmann::json::accept(line)) << line;
    if (nlohmann::json::accept(line)) events.push_back(nlohmann::json::parse(line));
  }
  return events;
}

std::vector<int> event_frames(const std::vector<nlohmann::json>& events, const std::string& kind) {
  std::vector<int> frames;
  for (const nlohmann::json& e : events)
    if (e["event"] == kind) frames.push_back(e["frame"]);
  return frames;
}

bool has_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp") != std::string::npos) return true;
  return false;
}

// The mediapipe mask at a small size: quick frames whose pixels still depend on the pose.
const std::string kSmallShot = " --character mediapipe --resolution 48x27 --samples 2";

TEST(MienPlan, ChunksOfAPlannedShotEqualOneProcessByteForByte) {
  const fs::path shot = scratch("planned"), single = scratch("single");
  const MienRun plan = mien("plan " + data("tiny.script") + " -o " + shot.string() + kSmallShot);
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(shot / "manifest.json"));
  const int frames = manifest["frame_count"];
  ASSERT_GE(frames, 10);
  EXPECT_EQ(manifest["render"]["width"], 48);
  EXPECT_EQ(manifest["files"]["tiny.wav"].get<std::string>().size(), 40u);  // SHA-1, hex
  EXPECT_EQ(manifest["files"].size(), 5u);  // timeline, sound, scene, look, colour configuration
  const auto timeline_written = fs::last_write_time(shot / "timeline.json");
  const auto sound_written = fs::last_write_time(shot / "tiny.wav");

  const MienRun first = mien("render " + shot.string() + " --frames 1-4 --threads 1");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const MienRun second = mien("render " + shot.string() + " --frames 5-8 --threads 2");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const MienRun one = mien("render " + data("tiny.script") + " -o " + single.string() + " --frames 1-8" + kSmallShot);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (int f = 1; f <= 8; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "tiny.%04d.exr", f);
    EXPECT_EQ(file_bytes(shot / name), file_bytes(single / name)) << name;
    EXPECT_TRUE(fs::exists(shot / "done" / (std::string(name, 9) + ".json"))) << name;
  }
  // The chunks read the plan: neither the timeline nor the sound was made again.
  EXPECT_EQ(fs::last_write_time(shot / "timeline.json"), timeline_written);
  EXPECT_EQ(fs::last_write_time(shot / "tiny.wav"), sound_written);
  EXPECT_FALSE(fs::exists(shot / "tiny.contact.png"));
  // The chunk that completes the shot makes the contact sheet of the whole shot.
  const MienRun rest = mien("render " + shot.string() + " --frames 9-" + std::to_string(frames));
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  OIIO::ImageBuf sheet((shot / "tiny.contact.png").string());
  ASSERT_TRUE(sheet.read());
  EXPECT_EQ(sheet.spec().width, 4 * 24);
  EXPECT_EQ(sheet.spec().height, 4 * 13);  // 16 tiles of half size
}

// A render killed with SIGKILL mid-frame leaves only whole frames under their names; the next
// run removes the dead run's temporary, skips the frames finished before, renders the rest,
// and the frames are those of an uninterrupted render.
TEST(MienRender, ResumesAfterSigkillWithTheSameFrames) {
  const fs::path shot = scratch("killed"), reference = scratch("uninterrupted");
  const std::string look = " --character mediapipe --resolution 160x90 --samples 8";
  ASSERT_EQ(mien("plan " + data("tiny.script") + " -o " + shot.string() + look).exit_code, 0);

  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fds[1], 2);
    ::close(pipe_fds[0]);
    std::freopen("/dev/null", "w", stdout);
    ::execl(MIEN_BINARY, MIEN_BINARY, "render", shot.c_str(), "--frames", "1-8", "--progress", "json", "--threads", "1",
            nullptr);
    ::_exit(127);
  }
  ::close(pipe_fds[1]);
  FILE* events = ::fdopen(pipe_fds[0], "r");
  int finished = 0, killed_in = 0;
  char line[4096];
  while (std::fgets(line, sizeof line, events)) {
    const nlohmann::json e = nlohmann::json::parse(line);
    if (e["event"] == "frame_finished") ++finished;
    if (e["event"] == "frame_started" && finished == 3) {
      killed_in = e["frame"];
      ::kill(pid, SIGKILL);
      break;
    }
  }
  std::fclose(events);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
  ASSERT_EQ(killed_in, 4);
  for (const auto& entry : fs::directory_iterator(shot))
    if (entry.path().extension() == ".exr") {
      OIIO::ImageBuf frame(entry.path().string());
      EXPECT_TRUE(frame.read(0, 0, true)) << entry.path();
    }

  const MienRun resumed = mien("render " + shot.string() + " --frames 1-8 --progress json");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const std::vector<nlohmann::json> log = json_lines(resumed.err);
  EXPECT_EQ(event_frames(log, "frame_skipped"), (std::vector<int>{1, 2, 3}));
  const std::vector<int> rendered = event_frames(log, "frame_finished");
  EXPECT_EQ(rendered, (std::vector<int>{4, 5, 6, 7, 8}));
  const nlohmann::json& last = log.back();
  EXPECT_EQ(last["event"], "range_finished");
  EXPECT_EQ(last["shot_complete"], false);
  EXPECT_EQ(last["skipped"], 3);
  for (const nlohmann::json& e : log)
    if (e["event"] == "frame_finished") {
      EXPECT_EQ(e["total"], 8);
      EXPECT_GE(e["eta_seconds"].get<double>(), 0.0);
      EXPECT_EQ(e["samples_per_pixel"], 8);
    }
  EXPECT_FALSE(has_temporaries(shot));

  ASSERT_EQ(mien("render " + data("tiny.script") + " -o " + reference.string() + " --frames 1-5" + look).exit_code, 0);
  for (const char* name : {"tiny.0001.exr", "tiny.0003.exr", "tiny.0004.exr", "tiny.0005.exr"})
    EXPECT_EQ(file_bytes(shot / name), file_bytes(reference / name)) << name;

  // A frame whose file no longer matches its record is rendered again; --force renders all.
  std::ofstream(shot / "tiny.0002.exr", std::ios::app) << "x";
  const std::vector<nlohmann::json> again = json_lines(mien("render " + shot.string() + " --frames 1-3 --progress json").err);
  EXPECT_EQ(event_frames(again, "frame_finished"), (std::vector<int>{2}));
  const std::vector<nlohmann::json> forced =
      json_lines(mien("render " + shot.string() + " --frames 1-3 --force --progress json").err);
  EXPECT_EQ(event_frames(forced, "frame_finished"), (std::vector<int>{1, 2, 3}));
}

TEST(MienRender, APlannedShotRefusesNewSettingsAndChangedFiles) {
  const fs::path shot = scratch("changed");
  ASSERT_EQ(mien("plan " + data("tiny.script") + " -o " + shot.string() + kSmallShot).exit_code, 0);
  const MienRun resample = mien("render " + shot.string() + " --frames 1-1 --samples 4");
  EXPECT_EQ(resample.exit_code, 2) << resample.err;
  EXPECT_NE(resample.err.find("--samples: " + shot.string() + " is a planned shot"), std::string::npos) << resample.err;

  std::ofstream(shot / "scene.json", std::ios::app) << "\n";
  const MienRun changed = mien("render " + shot.string() + " --frames 1-1");
  EXPECT_EQ(changed.exit_code, 3) << changed.err;
  EXPECT_NE(changed.err.find("scene.json: differs from the plan"), std::string::npos) << changed.err;
  EXPECT_EQ(std::count(changed.err.begin(), changed.err.end(), '\n'), 1) << changed.err;

  std::ofstream(shot / "manifest.json") << "{\"format\": \"mien shot\", \"format_version\": 1";
  const MienRun malformed = mien("render " + shot.string() + " --frames 1-1");
  EXPECT_EQ(malformed.exit_code, 2) << malformed.err;
  EXPECT_NE(malformed.err.find("manifest.json:1: syntax error"), std::string::npos) << malformed.err;
  EXPECT_FALSE(fs::exists(shot / "tiny.0001.exr"));
}

TEST(Mien, VersionNamesTheLibraries) {
  FILE* out = ::popen((std::string(MIEN_BINARY) + " --version").c_str(), "r");
  ASSERT_NE(out, nullptr);
  std::string text;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, out)) text += buffer;
  EXPECT_EQ(WEXITSTATUS(::pclose(out)), 0);
  for (const char* library : {"mien 0.", "Embree 3.", "OpenSubdiv 3.", "OpenImageIO 2.", "OpenColorIO 2.", "espeak-ng 1."})
    EXPECT_NE(text.find(library), std::string::npos) << library << " in\n" << text;
}

std::string command_output(const std::string& command) {
  FILE* out = ::popen(command.c_str(), "r");
  std::string text;
  char buffer[4096];
  while (out && std::fgets(buffer, sizeof buffer, out)) text += buffer;
  if (out) ::pclose(out);
  return text;
}

// A Latin word in a Chinese line is an English span of its clause (docs/text.md, "Latin words in a
// Chinese line"): as written, as said (an initialism letter by letter) and at its column.
TEST(MienAnalyze, LatinWordsOfAChineseLineAreEnglishSpans) {
  const nlohmann::json a = nlohmann::json::parse(command_output(std::string(MIEN_BINARY) + " analyze --json '他得了NBA冠军，我用iPhone拍照'"));
  ASSERT_EQ(a["clauses"].size(), 2u);
  const nlohmann::json& first = a["clauses"][0]["english"];
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0]["text"], "NBA");
  EXPECT_EQ(first[0]["spoken"], "N.B.A");
  EXPECT_EQ(first[0]["column"], 4);
  const nlohmann::json& second = a["clauses"][1]["english"];
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0]["text"], "iPhone");
  EXPECT_EQ(second[0]["spoken"], "iPhone");
  EXPECT_EQ(second[0]["column"], 12);
  // The pinyin layers stay one syllable per Hanzi.
  EXPECT_EQ(a["pinyin"], "ta1 de2 le5 guan4 jun1 wo3 yong4 pai1 zhao4");
}

// The preview of a shot of which some frames are rendered: H.264 at the shot's frame rate with
// one picture per frame (black where not rendered), the sound from t = 0, the pictures through
// the OCIO display view, and a captioned contact sheet of the rendered frames.
TEST(MienPreview, MovieWithSoundAndCaptionedSheet) {
  const fs::path shot = scratch("preview");
  ASSERT_EQ(mien("plan " + data("tiny.script") + " -o " + shot.string() +
                 " --character mediapipe --resolution 160x91 --samples 4 --fps 25")
                .exit_code,
            0);
  ASSERT_EQ(mien("render " + shot.string() + " --frames 18-26").exit_code, 0);
  const MienRun preview = mien("preview " + shot.string() + " -o " + (shot / "clip.mp4").string());
  ASSERT_EQ(preview.exit_code, 0) << preview.err;
  EXPECT_NE(preview.err.find("9 of "), std::string::npos) << preview.err;
  const nlohmann::json manifest = nlohmann::json::parse(std::ifstream(shot / "manifest.json"));
  const nlohmann::json timeline = nlohmann::json::parse(std::ifstream(shot / "timeline.json"));
  const nlohmann::json probe = nlohmann::json::parse(command_output(
      "ffprobe -v error -count_frames -show_entries stream=codec_name,r_frame_rate,nb_read_frames,start_time,duration,"
      "width,height -of json " + (shot / "clip.mp4").string()));
  ASSERT_EQ(probe["streams"].size(), 2u) << probe;
  const nlohmann::json& video = probe["streams"][0];
  const nlohmann::json& audio = probe["streams"][1];
  EXPECT_EQ(video["codec_name"], "h264");
  EXPECT_EQ(video["r_frame_rate"], "25/1");
  EXPECT_EQ(video["nb_read_frames"], std::to_string(manifest["frame_count"].get<int>()));
  EXPECT_EQ(video["width"], 160);
  EXPECT_EQ(video["height"], 92);  // an even height for yuv420p
  EXPECT_EQ(audio["codec_name"], "aac");
  EXPECT_EQ(std::stod(audio["start_time"].get<std::string>()), 0.0);
  EXPECT_EQ(std::stod(video["start_time"].get<std::string>()), 0.0);
  // The sound lasts as long as the shot, to within one AAC frame (1024 samples at the WAV's 48 kHz).
  EXPECT_NEAR(std::stod(audio["duration"].get<std::string>()), timeline["duration"].get<double>(), 1024.0 / 48000);

  // Frame 22 of the movie against the EXR's subject over its background layer through the
  // display view (oiiotool, the same config).
  const fs::path decoded = shot / "decoded.png", expected = shot / "expected.png";
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i " + (shot / "clip.mp4").string() +
                         " -vf 'select=eq(n\\,21)' -frames:v 1 " + decoded.string())
                            .c_str()),
            0);
  const std::string frame22 = (shot / "tiny.0022.exr").string();
  ASSERT_EQ(std::system(("oiiotool --colorconfig " + (shot / "config.ocio").string() + " " + frame22 + " --ch R,G,B " +
                         frame22 + " --ch background.R,background.G,background.B --chnames R,G,B --add" +
                         " --ociodisplay:from=ACEScg sRGB 'ACES 1.0 SDR-video' --crop 160x92 -d uint8 -o " +
                         expected.string())
                            .c_str()),
            0);
  OIIO::ImageBuf a(decoded.string()), b(expected.string());
  ASSERT_TRUE(a.read() && b.read());
  const auto difference = OIIO::ImageBufAlgo::compare(a, b, 1.0f, 1.0f);
  EXPECT_LT(difference.meanerror, 0.02) << "H.264 and 4:2:0 cost a little; linear values would be far off";
  const auto black = OIIO::ImageBufAlgo::compare(OIIO::ImageBuf(decoded.string()), OIIO::ImageBufAlgo::zero(b.roi()), 1.0f, 1.0f);
  EXPECT_GT(black.meanerror, 0.05);  // the face is there

  OIIO::ImageBuf sheet((shot / "tiny.contact.png").string());
  ASSERT_TRUE(sheet.read());
  EXPECT_EQ(sheet.spec().width, 4 * 80);
  const int rows = 3, tile_h = 45;  // 9 frames; half of 91
  ASSERT_GT(sheet.spec().height, rows * tile_h);  // room for the captions
  const int caption_h = sheet.spec().height / rows - tile_h;
  // The caption strip under the first tile has text in it; the tile's last row is the picture.
  float brightest = 0;
  for (int y = tile_h; y < tile_h + caption_h; ++y)
    for (int x = 0; x < 80; ++x) {
      float px[3];
      sheet.getpixel(x, y, px, 3);
      brightest = std::max(brightest, px[0]);
    }
  EXPECT_GT(brightest, 0.5f);  // anti-aliased 8-pixel glyphs on black
}


// mien farm (docs/FARM.md): the Slurm scripts and job records it writes, checked without Slurm
// (sbatch, squeue and sacct stand-ins on PATH print what Slurm prints); tests/farm runs them on a
// real single-node cluster.

// Prepends a directory to PATH for the mien runs of a scope.
class PathPrefix {
 public:
  explicit PathPrefix(const std::string& dir) : saved_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    ::setenv("PATH", (dir + ":" + saved_).c_str(), 1);
  }
  ~PathPrefix() { ::setenv("PATH", saved_.c_str(), 1); }
  PathPrefix(const PathPrefix&) = delete;
  PathPrefix& operator=(const PathPrefix&) = delete;

 private:
  std::string saved_;
};

void write_program(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "#!/bin/sh\n" << text;
  fs::permissions(file, fs::perms::owner_all);
}

// Task number to frame range, from render.sbatch's case table ("  3) frames=19-22 ;;").
std::vector<std::pair<int, int>> script_chunks(const std::string& script) {
  std::vector<std::pair<int, int>> chunks;
  std::istringstream in(script);
  for (std::string line; std::getline(in, line);) {
    int task = 0, first = 0, last = 0;
    if (std::sscanf(line.c_str(), " %d) frames=%d-%d ;;", &task, &first, &last) != 3) continue;
    EXPECT_EQ(task, static_cast<int>(chunks.size())) << line;
    chunks.emplace_back(first, last);
  }
  return chunks;
}

int planned_frames(const fs::path& shot) {
  return nlohmann::json::parse(std::ifstream(shot / "manifest.json"))["frame_count"];
}

TEST(MienFarm, DryRunScriptsCoverEveryFrameOnceAndThePreviewWaitsForThem) {
  const fs::path shot = scratch("farm_dry_run");
  ASSERT_EQ(mien("plan " + data("tiny.script") + " -o " + shot.string() + kSmallShot).exit_code, 0);
  const int frames = planned_frames(shot);
  int chunk = 3;
  while (frames % chunk == 0) ++chunk;  // so that the last chunk is short
  const int tasks = (frames + chunk - 1) / chunk;
  const MienRun r = mien("farm submit " + shot.string() + " --chunk " + std::to_string(chunk) +
                         " --partition render --dry-run");
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const std::string script = file_bytes(shot / "farm" / "render.sbatch");
  const std::vector<std::pair<int, int>> chunks = script_chunks(script);
  ASSERT_EQ(static_cast<int>(chunks.size()), tasks) << script;
  int next = 1;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    EXPECT_EQ(chunks[i].first, next);
    EXPECT_EQ(chunks[i].second - chunks[i].first + 1, i + 1 < chunks.size() ? chunk : frames % chunk);
    next = chunks[i].second + 1;
  }
  EXPECT_EQ(next, frames + 1);
  const std::string mien_path = fs::canonical(MIEN_BINARY).string();
  EXPECT_NE(script.find("exec " + mien_path + " render " + shot.string() + " --frames \"$frames\""), std::string::npos)
      << script;
  EXPECT_NE(script.find("#SBATCH --requeue"), std::string::npos);
  const std::string preview = file_bytes(shot / "farm" / "preview.sbatch");
  EXPECT_NE(preview.find("exec " + mien_path + " preview " + shot.string()), std::string::npos) << preview;

  // The two sbatch lines: the array of every chunk, then the preview after all of it.
  std::istringstream lines(r.out);
  std::string render_line, preview_line, extra;
  ASSERT_TRUE(std::getline(lines, render_line) && std::getline(lines, preview_line)) << r.out;
  EXPECT_FALSE(std::getline(lines, extra)) << r.out;
  EXPECT_EQ(render_line.rfind("sbatch --parsable ", 0), 0u) << render_line;
  EXPECT_NE(render_line.find(" --array=0-" + std::to_string(tasks - 1) + " "), std::string::npos) << render_line;
  EXPECT_NE(render_line.find(" --partition=render "), std::string::npos) << render_line;
  EXPECT_NE(render_line.find((shot / "farm" / "render.sbatch").string()), std::string::npos) << render_line;
  // On each task by its id, so that `farm requeue` can set it again (docs/FARM.md).
  std::string dependency = " --dependency=afterok";
  for (int t = 0; t < tasks; ++t) dependency += ":JOBID_" + std::to_string(t);
  EXPECT_NE(preview_line.find(dependency + " "), std::string::npos) << preview_line;
  EXPECT_NE(preview_line.find((shot / "farm" / "preview.sbatch").string()), std::string::npos) << preview_line;
  EXPECT_FALSE(fs::exists(shot / "farm" / "jobs.json"));  // nothing was submitted

  // The last task, run as Slurm would, renders exactly its short chunk; a task past the table refuses.
  const std::string task = "SLURM_ARRAY_TASK_ID=" + std::to_string(tasks - 1) + " bash " +
                           (shot / "farm" / "render.sbatch").string() + " 2>/dev/null";
  ASSERT_EQ(std::system(task.c_str()), 0);
  std::set<std::string> rendered;
  for (const auto& entry : fs::directory_iterator(shot / "done")) rendered.insert(entry.path().filename().string());
  std::set<std::string> expected;
  for (int f = chunks.back().first; f <= frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "tiny.%04d.json", f);
    expected.insert(name);
  }
  EXPECT_EQ(rendered, expected);
  const std::string past = "SLURM_ARRAY_TASK_ID=" + std::to_string(tasks) + " bash " +
                           (shot / "farm" / "render.sbatch").string() + " 2>/dev/null";
  const int status = std::system(past.c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
}

TEST(MienFarm, SubmitRecordsTheJobsAndStatusReadsSqueueOrSacct) {
  const fs::path shot = scratch("farm_submit"), slurm = scratch("fake_slurm");
  ASSERT_EQ(mien("plan " + data("tiny.script") + " -o " + shot.string() + kSmallShot).exit_code, 0);
  const int frames = planned_frames(shot);
  const int chunk = (frames + 3) / 4;
  ASSERT_GE((frames + chunk - 1) / chunk, 4);
  // sbatch --parsable prints "JOBID;CLUSTER"; ids from 100 on.
  write_program(slurm / "sbatch", "echo \"$@\" >> " + (slurm / "sbatch.args").string() + "\nn=$(cat " +
                                      (slurm / "next").string() + " 2>/dev/null || echo 100)\necho $((n + 1)) > " +
                                      (slurm / "next").string() + "\necho \"$n;mientest\"\n");
  // A cluster without accounting storage, as in tests/farm; squeue lists a pending array's tasks
  // together.
  write_program(slurm / "sacct", "echo 'sacct: error: Slurm accounting storage is disabled' >&2\nexit 1\n");
  write_program(slurm / "squeue", "printf '100_[2-3]|PENDING\\n100_1|RUNNING\\n101|PENDING\\n'\n");
  const PathPrefix path(slurm.string());

  const MienRun submitted = mien("farm submit " + shot.string() + " --chunk " + std::to_string(chunk));
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  EXPECT_NE(submitted.out.find("render job 100"), std::string::npos) << submitted.out;
  const std::string args = file_bytes(slurm / "sbatch.args");
  EXPECT_NE(args.find("--dependency=afterok:100_0:100_1:100_2:100_3"), std::string::npos) << args;
  const nlohmann::json jobs = nlohmann::json::parse(std::ifstream(shot / "farm" / "jobs.json"));
  EXPECT_EQ(jobs["render_job"], "100");
  EXPECT_EQ(jobs["preview_job"], "101");
  EXPECT_EQ(jobs["tasks"].size(), 4u);

  ASSERT_EQ(mien("render " + shot.string() + " --frames 1-2").exit_code, 0);
  const MienRun queued = mien("farm status " + shot.string() + " --json");
  ASSERT_EQ(queued.exit_code, 0) << queued.err;
  const nlohmann::json q = nlohmann::json::parse(queued.out);
  EXPECT_EQ(q["frames_done"], 2);
  EXPECT_EQ(q["frames_total"], frames);
  EXPECT_EQ(q["accounting"], false);
  EXPECT_EQ(q["tasks"][0]["state"], "NOT_QUEUED");  // ended, and only accounting would know how
  EXPECT_EQ(q["tasks"][0]["frames_done"], std::min(2, chunk));
  EXPECT_EQ(q["tasks"][1]["state"], "RUNNING");
  EXPECT_EQ(q["tasks"][2]["state"], "PENDING");
  EXPECT_EQ(q["tasks"][3]["state"], "PENDING");
  EXPECT_EQ(q["preview"]["state"], "PENDING");
  const MienRun text = mien("farm status " + shot.string());
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("2 of " + std::to_string(frames) + " frames done"), std::string::npos) << text.out;

  // With accounting, sacct knows the jobs that left the queue (squeue has forgotten them).
  write_program(slurm / "sacct", "printf '100_0|COMPLETED\\n100_1|CANCELLED by 0\\n100_2|COMPLETED\\n'\n");
  write_program(slurm / "squeue", "echo 'slurm_load_jobs error: Invalid job id specified' >&2\nexit 1\n");
  const nlohmann::json a = nlohmann::json::parse(mien("farm status " + shot.string() + " --json").out);
  EXPECT_EQ(a["accounting"], true);
  EXPECT_EQ(a["tasks"][0]["state"], "COMPLETED");
  EXPECT_EQ(a["tasks"][1]["state"], "CANCELLED");
  EXPECT_EQ(a["tasks"][3]["state"], "UNKNOWN");

  // Requeueing a task also sets the preview's dependency again.
  write_program(slurm / "scontrol", "echo \"$@\" >> " + (slurm / "scontrol.args").string() + "\n");
  const MienRun requeued = mien("farm requeue " + shot.string() + " 1");
  ASSERT_EQ(requeued.exit_code, 0) << requeued.err;
  EXPECT_EQ(file_bytes(slurm / "scontrol.args"),
            "requeue 100_1\nupdate JobId=101 Dependency=afterok:100_0:100_1:100_2:100_3\n");
  const MienRun no_task = mien("farm requeue " + shot.string() + " 4");
  EXPECT_EQ(no_task.exit_code, 2) << no_task.err;
  EXPECT_NE(no_task.err.find("task 4"), std::string::npos) << no_task.err;
}

TEST(MienFarm, BadInputExitsTwoAndAFailedSbatchOne) {
  const fs::path shot = scratch("farm_bad"), slurm = scratch("failing_slurm");
  ASSERT_EQ(mien("plan " + data("tiny.script") + " -o " + shot.string() + kSmallShot).exit_code, 0);
  const auto one_line_naming = [](const MienRun& r, const std::string& what) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  one_line_naming(mien("farm submit " + (shot / "nothing").string() + " --chunk 4"), (shot / "nothing").string());
  one_line_naming(mien("farm submit " + shot.string() + " --chunk 0"), "--chunk");
  one_line_naming(mien("farm submit " + shot.string() + " --chunk 4 --mem 1X"), "--mem");
  one_line_naming(mien("farm status " + shot.string()), "jobs.json");
  {
    const std::string saved = std::getenv("PATH");
    ::setenv("PATH", (slurm / "empty").c_str(), 1);  // no sbatch anywhere
    const MienRun no_sbatch = mien("farm submit " + shot.string() + " --chunk 4");
    ::setenv("PATH", saved.c_str(), 1);
    one_line_naming(no_sbatch, "sbatch");
  }
  EXPECT_FALSE(fs::exists(shot / "farm"));  // nothing written for bad input

  write_program(slurm / "sbatch", "echo 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n");
  const PathPrefix path(slurm.string());
  const MienRun failed = mien("farm submit " + shot.string() + " --chunk 4 --partition nope");
  EXPECT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_NE(failed.err.find("sbatch: error: invalid partition specified: nope"), std::string::npos) << failed.err;
  EXPECT_FALSE(fs::exists(shot / "farm" / "jobs.json"));
}

// `mien export` (bench/cycles): the frame's subdivided mesh, its materials and the camera.
TEST(MienExport, WritesTheRenderersMeshAndCamera) {
  const fs::path dir = scratch("export");
  const std::string plan = (dir / "plan").string();
  ASSERT_EQ(mien("plan " + data("tiny.script") + " -o " + plan + " --character mediapipe --resolution 16x9 --samples 1").exit_code, 0);
  const MienRun r = mien("export " + plan + " --frame 3 -o " + (dir / "x").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json scene = nlohmann::json::parse(read_text(dir / "x" / "tiny.0003.scene.json"));
  EXPECT_EQ(scene.at("mesh"), "tiny.0003.obj");
  EXPECT_EQ(scene.at("area_lights").size(), 3u);  // the portrait rig

  // The OBJ: as many normals as positions, every face's indices among them, materials named.
  std::ifstream obj(dir / "x" / "tiny.0003.obj");
  long positions = 0, normals = 0, faces = 0, bad = 0;
  std::set<std::string> used;
  for (std::string line; std::getline(obj, line);) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "v") ++positions;
    if (tag == "vn") ++normals;
    if (tag == "usemtl") used.insert(line.substr(7));
    if (tag != "f") continue;
    ++faces;
    for (std::string corner; in >> corner;) {
      const long v = std::stol(corner);
      const long n = std::stol(corner.substr(corner.rfind('/') + 1));
      bad += v < 1 || v > positions || n < 1 || n > normals;
    }
  }
  EXPECT_GT(positions, 468);  // subdivided: more than the mask's control points
  EXPECT_EQ(normals, positions);
  EXPECT_GT(faces, positions);
  EXPECT_EQ(bad, 0);
  for (const std::string& name : used) EXPECT_TRUE(scene.at("materials").contains(name)) << name;

  // The camera looks at the mesh: the positions' centroid lies ahead of it, inside the
  // horizontal field of view the exported film width gives.
  std::ifstream again(dir / "x" / "tiny.0003.obj");
  Imath::V3f centroid(0.0f);
  for (std::string line; std::getline(again, line);) {
    std::istringstream in(line);
    std::string tag;
    float x, y, z;
    if (in >> tag >> x >> y >> z && tag == "v") centroid += Imath::V3f(x, y, z) / static_cast<float>(positions);
  }
  const auto v3 = [](const nlohmann::json& a) { return Imath::V3f(a[0], a[1], a[2]); };
  const nlohmann::json& camera = scene.at("camera");
  const Imath::V3f to_mesh = centroid - v3(camera.at("position"));
  const Imath::V3f forward = (v3(camera.at("look_at")) - v3(camera.at("position"))).normalized();
  const Imath::V3f right = forward.cross(v3(camera.at("up"))).normalized();
  const float depth = to_mesh.dot(forward);
  EXPECT_GT(depth, 0.0f);
  EXPECT_LT(std::abs(to_mesh.dot(right)) / depth,
            0.5f * camera.at("image_width_mm").get<float>() / camera.at("focal_length_mm").get<float>());

  const MienRun late = mien("export " + plan + " --frame 999 -o " + (dir / "y").string());
  EXPECT_EQ(late.exit_code, 2);
  EXPECT_EQ(std::count(late.err.begin(), late.err.end(), '\n'), 1) << late.err;
  EXPECT_FALSE(fs::exists(dir / "y"));
}

// The ICT head's lash cards are cutouts: the export names the map whose alpha cuts them and the
// cutoff, so that another renderer (bench/cycles) makes the same holes.
TEST(MienExport, CarriesTheLashesCutout) {
  const fs::path dir = scratch("export_cutout");
  const std::string plan = (dir / "plan").string();
  ASSERT_EQ(mien("plan " + data("tiny.script") + " -o " + plan + " --resolution 16x9 --samples 1").exit_code, 0);
  const MienRun r = mien("export " + plan + " --frame 3 -o " + (dir / "x").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json materials = nlohmann::json::parse(read_text(dir / "x" / "tiny.0003.scene.json")).at("materials");
  const nlohmann::json& lashes = materials.at("lashes");
  ASSERT_TRUE(lashes.at("opacity_map").is_object());
  EXPECT_EQ(lashes.at("opacity_map").at("value"), "alpha channel (data)");
  EXPECT_EQ(lashes.at("opacity_map").at("file"), lashes.at("base_color_map").at("file"));
  EXPECT_FLOAT_EQ(lashes.at("alpha_cutoff").get<float>(), 0.5f);
  EXPECT_TRUE(materials.at("skin").at("opacity_map").is_null());
}

}  // namespace

namespace {

// The lashes (docs/LOOK.md, "Lashes"): a close-up of the ICT head's left eye (tests/e2e/data/
// left_eye.scene.json, 96 x 48 pixels over 6 x 3 cm, 8 samples at the preview preset). The
// strands are there: their matte id.lashes covers more than 0.5 % of the crop (measured 1.2 %).
// They are thin strands, not a band: under 2 % of the pixels are fully lash (id.lashes above
// 0.9; measured 0, and 16 % with the cards opaque) and under 6 % dark (the beauty's mean below
// 0.02, which the pupil is too; measured 3.0 %, and 11.6 % with the cards opaque). Their
// determinism across threads: Maps.ACutoutIsAHoleWhereItsAlphaIsBelowTheCutoff and the
// three-frame test above, whose frames show them.
TEST(MienRender, LashesAreThinDarkStrandsNotABand) {
  const fs::path dir = scratch("lashes");
  const MienRun r = mien("render " + data("tiny.script") + " -o " + dir.string() +
                         " --frames 1-1 --resolution 96x48 --samples 8 --scene " + data("left_eye.scene.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const OIIO::ImageBuf frame = read_exr(dir / "tiny.0001.exr");
  const int lashes = frame.spec().channelindex("id.lashes");
  const int rgb[3] = {frame.spec().channelindex("R"), frame.spec().channelindex("G"), frame.spec().channelindex("B")};
  ASSERT_GE(lashes, 0);
  for (int c : rgb) ASSERT_GE(c, 0);
  double coverage = 0;
  int solid = 0, dark = 0;
  const int w = frame.spec().width, h = frame.spec().height;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float m = frame.getchannel(x, y, 0, lashes);
      coverage += m;
      solid += m > 0.9f;
      const float beauty = (frame.getchannel(x, y, 0, rgb[0]) + frame.getchannel(x, y, 0, rgb[1]) +
                            frame.getchannel(x, y, 0, rgb[2])) / 3.0f;
      dark += beauty < 0.02f;
    }
  const double pixels = static_cast<double>(w * h);
  EXPECT_GT(coverage / pixels, 0.005);
  EXPECT_LT(solid / pixels, 0.02);
  EXPECT_LT(dark / pixels, 0.06);
  fs::remove_all(dir);
}

// The plan's character hash covers the maps its materials read: a repainted skin map (here the
// roughness map copied over the albedo map, beside a copy of the ICT head) refuses the planned
// shot, as a changed glTF does, so a farm plans and renders it again.
TEST(MienRender, APlannedShotRefusesAChangedSkinMap) {
  const fs::path head = scratch("plan_maps_head"), shot = scratch("plan_maps_shot");
  fs::create_directories(head);
  fs::copy_file(MIEN_ICT_CHARACTER_GLTF, head / "head.gltf");
  copy_head_maps(head);
  nlohmann::json keypoints = nlohmann::json::parse(std::ifstream(MIEN_ICT_CHARACTER_KEYPOINTS));
  keypoints["mesh"] = "head.gltf";
  std::ofstream(head / "head.keypoints.json") << keypoints.dump();
  const MienRun plan = mien("plan " + data("tiny.script") + " -o " + shot.string() + " --resolution 8x8 --samples 1 --character " +
                            (head / "head.gltf").string());
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  fs::copy_file(head / "skin_roughness.exr", head / "skin_albedo.exr", fs::copy_options::overwrite_existing);
  const MienRun changed = mien("render " + shot.string() + " --frames 1-1");
  EXPECT_EQ(changed.exit_code, 3) << changed.err;
  EXPECT_NE(changed.err.find("the character differs from the one planned"), std::string::npos) << changed.err;
  EXPECT_FALSE(fs::exists(shot / "tiny.0001.exr"));
  fs::remove_all(head);
  fs::remove_all(shot);
}

}  // namespace
