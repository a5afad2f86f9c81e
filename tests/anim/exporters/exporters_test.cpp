// The exports of `mien animate` (docs/exports.md): ARKit weights as Live Link Face CSV and JSON,
// Rhubarb mouth cues, the animated glTF binary.
#include "base/data_path.h"
#include "base/read_file.h"
#include "anim/exporters/arkit.h"
#include "anim/exporters/gltf_animation.h"
#include "anim/exporters/rhubarb.h"
#include "anim/face/gltf_model.h"
#include "anim/timeline/motion.h"

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <Imath/ImathMatrix.h>
#include <Imath/ImathQuat.h>
#include <gtest/gtest.h>

#include "tests/anim/timeline/loaded_timeline_models.h"
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/anim/built_in_characters.h"

namespace mien::anim {
namespace {

const ExpressionRig& rig() {
  static const ExpressionRig r = load_expression_rig(data_path("anim/expression/data/expression_rig.json"));
  return r;
}

const ArkitMapping& arkit() {
  static const ArkitMapping mapping = ArkitMapping::load_default(timeline_models().lips);
  return mapping;
}

const FaceAnimator& head_animator() {
  static const FaceAnimator animator(test::built_in(true), rig());
  return animator;
}

// Both eyes turned alike, as with parallel lines of sight.
EyeTurns parallel(const FrameState& f) { return {GazeDirection{f.gaze_yaw, f.gaze_pitch}, GazeDirection{f.gaze_yaw, f.gaze_pitch}}; }

const Timeline& shot() {
  static const Timeline t = plan_timeline(timeline_models(), parse_script(
      "[shot exports]\nMy brother bought a big blue boat before the summer began.\n"
      "{surprise=1 intensity=1} What a wonderful surprise, I never expected to see you here!\n"
      "妈妈每天早上八点半出门。\n",
      "exports.script"));
  return t;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  const double n = static_cast<double>(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) sa += a[i], sb += b[i], saa += a[i] * a[i], sbb += b[i] * b[i], sab += a[i] * b[i];
  return (sab - sa * sb / n) / std::sqrt((saa - sa * sa / n) * (sbb - sb * sb / n));
}

TEST(Arkit, HasTheFiftyTwoShapesInLiveLinkOrder) {
  const ArkitMapping& m = arkit();
  EXPECT_EQ(m.column(0), "EyeBlinkLeft");
  EXPECT_EQ(m.column(17), "JawOpen");
  EXPECT_EQ(m.column(51), "TongueOut");
  EXPECT_EQ(m.name(m.index("mouthSmileLeft")), "mouthSmileLeft");
  EXPECT_THROW(m.index("notAShape"), std::out_of_range);
}

TEST(Arkit, JawOpenRisesWithTheJawAngleAndBlinksReachTheirMiddle) {
  const ArkitMapping& m = arkit();
  const Timeline& t = shot();
  const FaceAnimator& animator = head_animator();
  std::vector<double> jaw_open, angle;
  for (const FrameState& f : t.frames) {
    jaw_open.push_back(m.weights(f, rig(), animator.eye_turns(f))[m.index("jawOpen")]);
    angle.push_back(animator.jaw_angle(f));
  }
  EXPECT_GT(pearson(jaw_open, angle), 0.9);
  EXPECT_GT(*std::max_element(jaw_open.begin(), jaw_open.end()), 0.5);
  // A blink's middle: eyeBlinkLeft and Right at least 0.9.
  std::vector<double> weight;
  for (const FrameState& f : t.frames) weight.push_back(f.speech_weight);
  const std::vector<Blink> blinks = plan_blinks(t, weight, timeline_models().performance, timeline_models().lips, shot_seed(t.shot));
  ASSERT_FALSE(blinks.empty());
  for (const Blink& b : blinks) {
    FrameState f = t.frames[static_cast<std::size_t>(std::floor(b.shut * t.fps))];
    f.blink = blink_closure(b, (b.shut + b.open) / 2);
    const auto w = m.weights(f, rig(), animator.eye_turns(f));
    EXPECT_GE(w[m.index("eyeBlinkLeft")], 0.9);
    EXPECT_GE(w[m.index("eyeBlinkRight")], 0.9);
  }
}

TEST(Arkit, EmotionsAndGazeDriveTheirShapes) {
  const ArkitMapping& m = arkit();
  FrameState f{};
  f.emotion[static_cast<std::size_t>(Emotion::happiness)] = 1;
  f.intensity = 1;
  f.simple_au = timeline_models().emotion.simple_au(f.emotion, 1);
  f.lip = {0.0, 0.3, 1.0};
  f.gaze_yaw = 15 * M_PI / 180;  // towards the character's left, both eyes alike
  const auto w = m.weights(f, rig(), parallel(f));
  EXPECT_GT(w[m.index("mouthSmileLeft")], 0.3);
  EXPECT_EQ(w[m.index("mouthSmileLeft")], w[m.index("mouthSmileRight")]);
  EXPECT_NEAR(w[m.index("eyeLookOutLeft")], 0.5, 1e-9);
  EXPECT_NEAR(w[m.index("eyeLookInRight")], 0.5, 1e-9);
  EXPECT_EQ(w[m.index("eyeLookInLeft")], 0.0);
  EXPECT_EQ(w[m.index("jawOpen")], 0.0);  // the lips are held at rest
  f.lip = {0.14, 0.14, 0.0};  // u
  f.speech_weight = 1;
  EXPECT_NEAR(m.weights(f, rig(), parallel(f))[m.index("mouthPucker")], 1.0, 1e-9);
  for (double v : m.weights(f, rig(), parallel(f))) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
}

TEST(Arkit, EachEyeLooksInWhenTheEyesConvergeOnTheCamera) {
  // A camera fixation at the portrait scene's distance: each eye turns towards the nose, so both
  // eyeLookIn weights rise (yaw over gaze_full_degrees) and neither eyeLookOut does.
  const ArkitMapping& m = arkit();
  FrameState f{};
  f.gaze_distance = 0.9;
  const EyeTurns eyes = head_animator().eye_turns(f);
  const auto w = m.weights(f, rig(), eyes);
  const double full = 30 * M_PI / 180;  // arkit_mapping.json's gaze_full_degrees
  EXPECT_GT(w[m.index("eyeLookInLeft")], 0.0);
  EXPECT_GT(w[m.index("eyeLookInRight")], 0.0);
  EXPECT_NEAR(w[m.index("eyeLookInLeft")], -eyes[0].yaw / full, 1e-12);
  EXPECT_NEAR(w[m.index("eyeLookInRight")], eyes[1].yaw / full, 1e-12);
  EXPECT_EQ(w[m.index("eyeLookOutLeft")], 0.0);
  EXPECT_EQ(w[m.index("eyeLookOutRight")], 0.0);
  // Looking 15 degrees left at the same distance: the left eye looks out, the right in, further.
  f.gaze_yaw = 15 * M_PI / 180;
  const auto left = m.weights(f, rig(), head_animator().eye_turns(f));
  EXPECT_GT(left[m.index("eyeLookOutLeft")], 0.0);
  EXPECT_EQ(left[m.index("eyeLookInLeft")], 0.0);
  EXPECT_GT(left[m.index("eyeLookInRight")], left[m.index("eyeLookOutLeft")]);
}

TEST(Arkit, CsvHasLiveLinkFaceColumnsAndOneRowPerFrame) {
  const auto file = std::filesystem::temp_directory_path() / "mien_arkit_test.csv";
  write_arkit_csv(shot(), head_animator(), arkit(), file);
  std::istringstream in(read_file(file));
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("Timecode,BlendShapeCount,EyeBlinkLeft,EyeLookDownLeft,", 0), 0u);
  EXPECT_NE(header.find(",JawOpen,MouthClose,"), std::string::npos);
  EXPECT_NE(header.find(",TongueOut,HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,RightEyeRoll"),
            std::string::npos);
  std::size_t rows = 0;
  while (std::getline(in, row)) {
    if (rows == 25) EXPECT_EQ(row.rfind("00:00:01:01.000,61,", 0), 0u) << row;  // frame 26 at 24 fps
    EXPECT_EQ(std::count(row.begin(), row.end(), ','), std::count(header.begin(), header.end(), ','));
    ++rows;
  }
  EXPECT_EQ(rows, shot().frames.size());
  std::filesystem::remove(file);
}

TEST(Arkit, JsonHasTheNamesAndEveryFrame) {
  const auto file = std::filesystem::temp_directory_path() / "mien_arkit_test.json";
  write_arkit_json(shot(), head_animator(), arkit(), file);
  const nlohmann::json j = nlohmann::json::parse(read_file(file));
  ASSERT_EQ(j["names"].size(), kArkitShapeCount);
  EXPECT_EQ(j["names"][17], "jawOpen");
  ASSERT_EQ(j["frames"].size(), shot().frames.size());
  EXPECT_EQ(j["frames"][3]["weights"].size(), kArkitShapeCount);
  EXPECT_EQ(j["frames"][3]["frame"], 4);
  // Each eye's own turn: converging on the camera, the left eye's yaw is below the right's.
  const nlohmann::json& eyes = j["frames"][3]["eyes"];
  EXPECT_LT(eyes["left"]["yaw"].get<double>(), eyes["right"]["yaw"].get<double>());
  std::filesystem::remove(file);
}

TEST(Arkit, MalformedMappingIsAnInputErrorNamingTheFile) {
  const std::string shipped = read_file(data_path("anim/exporters/data/arkit_mapping.json"));
  const auto file = std::filesystem::temp_directory_path() / "mien_bad_arkit.json";
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"\"signal\": \"blink\"", "\"signal\": \"wink\""}, {"\"name\": \"tongueOut\"", "\"name\": \"jawOpen\""},
           {"\"format\": \"mien-arkit-mapping\"", "\"format\": \"x\""}}) {
    std::string text = shipped;
    text.replace(text.find(from), from.size(), to);
    std::ofstream(file) << text;
    try {
      ArkitMapping::load(file, timeline_models().lips);
      ADD_FAILURE() << "expected InputError for " << to;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file.string());
    }
  }
  std::filesystem::remove(file);
}

TEST(Rhubarb, ShapesFollowThePhonemesAndTheCuesTheSpeech) {
  const LipShapeTable& table = timeline_models().lips;
  EXPECT_EQ(rhubarb_shape(table.phoneme("b")), 'A');
  EXPECT_EQ(rhubarb_shape(table.phoneme("m")), 'A');
  EXPECT_EQ(rhubarb_shape(table.phoneme("f")), 'G');
  EXPECT_EQ(rhubarb_shape(table.phoneme("l")), 'H');
  EXPECT_EQ(rhubarb_shape(table.phoneme("a")), 'D');
  EXPECT_EQ(rhubarb_shape(table.phoneme("u")), 'F');
  EXPECT_EQ(rhubarb_shape(table.phoneme("o")), 'E');
  EXPECT_EQ(rhubarb_shape(table.phoneme("s")), 'B');
  const Timeline& t = shot();
  const std::vector<MouthCue> cues = mouth_cues(t.audio.phonemes, table);
  ASSERT_GT(cues.size(), 10u);
  EXPECT_EQ(cues.front().shape, 'X');
  EXPECT_EQ(cues.back().shape, 'X');
  int closed = 0;
  for (std::size_t i = 1; i < cues.size(); ++i) {
    EXPECT_GT(cues[i].start, cues[i - 1].start);
    EXPECT_NE(cues[i].shape, cues[i - 1].shape);
    EXPECT_NE(std::string("ABCDEFGHX").find(cues[i].shape), std::string::npos);
    closed += cues[i].shape == 'A';
  }
  EXPECT_GE(closed, 8);  // my brother bought a big blue boat before the summer began; 妈妈每...八...半
  const auto file = std::filesystem::temp_directory_path() / "mien_rhubarb_test.tsv";
  write_rhubarb_tsv(cues, file);
  std::istringstream in(read_file(file));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "0.00\tX");
  std::filesystem::remove(file);
}

// The animated glTF binary: read back with tinygltf and evaluated by the glTF 2.0
// specification's rules (morph targets, then skinning by the animated joints), every frame
// reproduces the posed control mesh within 0.01 mm.

// An accessor's elements as doubles (count × components), dense data then sparse substitutes.
std::vector<double> read_accessor(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<std::size_t>(index));
  const int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  const int size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  const auto element = [&](const unsigned char* p, int component_type) -> double {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t u; std::memcpy(&u, p, 2); return u; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t u; std::memcpy(&u, p, 4); return u; }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    }
    ADD_FAILURE() << "component type " << component_type;
    return 0;
  };
  const auto view_data = [&](int view, std::size_t offset) {
    const tinygltf::BufferView& v = m.bufferViews.at(static_cast<std::size_t>(view));
    return std::pair(m.buffers.at(static_cast<std::size_t>(v.buffer)).data.data() + v.byteOffset + offset, v.byteStride);
  };
  std::vector<double> out(a.count * static_cast<std::size_t>(components), 0.0);
  if (a.bufferView >= 0) {
    const auto [data, declared_stride] = view_data(a.bufferView, a.byteOffset);
    const std::size_t stride = declared_stride ? declared_stride : static_cast<std::size_t>(components * size);
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < components; ++c)
        out[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
            element(data + i * stride + static_cast<std::size_t>(c * size), a.componentType);
  }
  if (a.sparse.isSparse) {
    const auto [indices, unused_i] = view_data(a.sparse.indices.bufferView, static_cast<std::size_t>(a.sparse.indices.byteOffset));
    const auto [values, unused_v] = view_data(a.sparse.values.bufferView, static_cast<std::size_t>(a.sparse.values.byteOffset));
    const int index_size = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.sparse.indices.componentType));
    for (int k = 0; k < a.sparse.count; ++k) {
      const auto i = static_cast<std::size_t>(element(indices + k * index_size, a.sparse.indices.componentType));
      for (int c = 0; c < components; ++c)
        out[i * static_cast<std::size_t>(components) + static_cast<std::size_t>(c)] =
            element(values + static_cast<std::size_t>((k * components + c) * size), a.componentType);
    }
  }
  return out;
}

// The glTF file evaluated at the time of animation key `key`: each node's local transform
// (its own, or the channels' output at that key), the mesh's morph weights, the skin.
// `read_accessor` is the accessor reader, `read_target` a morph target's nonzero elements
// (both cached: every key reads the same accessors).
template <class Reader, class TargetReader>
std::vector<Imath::V3d> evaluate(const tinygltf::Model& m, std::size_t key, Reader& read_accessor,
                                 TargetReader& read_target) {
  std::vector<std::vector<double>> translation(m.nodes.size()), rotation(m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n) translation[n] = m.nodes[n].translation, rotation[n] = m.nodes[n].rotation;
  std::vector<double> weights = m.meshes.at(0).weights;
  const tinygltf::Animation& animation = m.animations.at(0);
  for (const tinygltf::AnimationChannel& ch : animation.channels) {
    const std::vector<double>& out = read_accessor(m, animation.samplers.at(static_cast<std::size_t>(ch.sampler)).output);
    const std::size_t width = ch.target_path == "weights" ? weights.size() : ch.target_path == "rotation" ? 4 : 3;
    const std::vector<double> value(out.begin() + static_cast<std::ptrdiff_t>(key * width),
                                    out.begin() + static_cast<std::ptrdiff_t>((key + 1) * width));
    if (ch.target_path == "weights") weights = value;
    else if (ch.target_path == "rotation") rotation[static_cast<std::size_t>(ch.target_node)] = value;
    else if (ch.target_path == "translation") translation[static_cast<std::size_t>(ch.target_node)] = value;
    else ADD_FAILURE() << "unexpected channel " << ch.target_path;
  }
  // Global transforms (Imath's row vectors: p * local * parent).
  std::vector<int> parent(m.nodes.size(), -1);
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    for (int child : m.nodes[n].children) parent[static_cast<std::size_t>(child)] = static_cast<int>(n);
  const std::function<Imath::M44d(std::size_t)> global = [&](std::size_t n) {
    Imath::M44d local;
    if (rotation[n].size() == 4)
      local = Imath::Quatd(rotation[n][3], rotation[n][0], rotation[n][1], rotation[n][2]).toMatrix44();
    if (translation[n].size() == 3)
      for (int k = 0; k < 3; ++k) local[3][k] = translation[n][static_cast<std::size_t>(k)];
    return parent[n] < 0 ? local : local * global(static_cast<std::size_t>(parent[n]));
  };
  const tinygltf::Primitive& primitive = m.meshes[0].primitives.at(0);
  const std::vector<double>& base = read_accessor(m, primitive.attributes.at("POSITION"));
  std::vector<double> morphed = base;
  for (std::size_t t = 0; t < primitive.targets.size(); ++t) {
    if (weights[t] == 0) continue;
    for (const auto& [i, value] : read_target(m, primitive.targets[t].at("POSITION"))) morphed[i] += weights[t] * value;
  }
  const tinygltf::Skin& skin = m.skins.at(static_cast<std::size_t>(m.nodes.at(0).skin));
  const std::vector<double>& inverse_binds = read_accessor(m, skin.inverseBindMatrices);
  std::vector<Imath::M44d> joint_matrices;
  for (std::size_t j = 0; j < skin.joints.size(); ++j) {
    Imath::M44d inverse_bind;
    for (int k = 0; k < 16; ++k) inverse_bind[k / 4][k % 4] = inverse_binds[16 * j + static_cast<std::size_t>(k)];
    joint_matrices.push_back(inverse_bind * global(static_cast<std::size_t>(skin.joints[j])));
  }
  const std::vector<double>& joints = read_accessor(m, primitive.attributes.at("JOINTS_0"));
  const std::vector<double>& joint_weights = read_accessor(m, primitive.attributes.at("WEIGHTS_0"));
  std::vector<Imath::V3d> out(base.size() / 3, Imath::V3d(0.0));
  for (std::size_t v = 0; v < out.size(); ++v) {
    const Imath::V3d p(morphed[3 * v], morphed[3 * v + 1], morphed[3 * v + 2]);
    for (std::size_t k = 0; k < 4; ++k)
      out[v] += joint_weights[4 * v + k] * (p * joint_matrices.at(static_cast<std::size_t>(joints[4 * v + k])));
  }
  return out;
}

class GltfAnimation : public ::testing::TestWithParam<bool> {};

TEST_P(GltfAnimation, EveryFrameReadBackIsThePosedMesh) {
  const Character& c = test::built_in(GetParam());
  const FaceAnimator animator(c, rig());
  const Timeline& t = shot();
  const auto file = std::filesystem::temp_directory_path() / (std::string("mien_glb_test_") + test::character_name({GetParam(), 0}) + ".glb");
  write_animated_glb(c, animator, t, "exports.wav", file);

  tinygltf::Model m;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&m, &error, &warning, file.string())) << error;
  // Every primitive shares the vertices, the targets and the skin's attributes.
  for (const tinygltf::Primitive& p : m.meshes.at(0).primitives) {
    EXPECT_EQ(p.attributes.at("POSITION"), m.meshes[0].primitives[0].attributes.at("POSITION"));
    EXPECT_EQ(p.targets, m.meshes[0].primitives[0].targets);
  }
  // The shot's time range at its frame rate, the sound's range beside it.
  ASSERT_EQ(m.animations.size(), 1u);
  const std::vector<double> times = read_accessor(m, m.animations[0].samplers.at(0).input);
  ASSERT_EQ(times.size(), t.frames.size());
  EXPECT_EQ(times.front(), 0.0);
  EXPECT_NEAR(times.back(), (t.frames.size() - 1) / t.fps, 1e-6);
  const tinygltf::Value& extras = m.scenes.at(0).extras.Get("mien");
  EXPECT_EQ(extras.Get("audio").Get("uri").Get<std::string>(), "exports.wav");
  EXPECT_DOUBLE_EQ(extras.Get("audio").Get("end").GetNumberAsDouble(), t.duration);
  EXPECT_DOUBLE_EQ(extras.Get("fps").GetNumberAsDouble(), t.fps);

  std::map<int, std::vector<double>> decoded;
  const auto cached = [&](const tinygltf::Model& model, int index) -> const std::vector<double>& {
    auto it = decoded.find(index);
    return it != decoded.end() ? it->second : decoded.emplace(index, read_accessor(model, index)).first->second;
  };
  std::map<int, std::vector<std::pair<std::size_t, double>>> targets;
  const auto target = [&](const tinygltf::Model& model, int index) -> const std::vector<std::pair<std::size_t, double>>& {
    auto it = targets.find(index);
    if (it != targets.end()) return it->second;
    std::vector<std::pair<std::size_t, double>> nonzero;
    const std::vector<double> dense = read_accessor(model, index);
    for (std::size_t i = 0; i < dense.size(); ++i)
      if (dense[i] != 0) nonzero.emplace_back(i, dense[i]);
    return targets.emplace(index, std::move(nonzero)).first->second;
  };
  // Every glTF vertex, a UV seam's copy too, is its character vertex posed.
  const std::vector<int> source = gltf_vertex_sources(c);
  double worst = 0, largest_motion = 0;
  for (std::size_t f = 0; f < t.frames.size(); ++f) {
    const std::vector<Imath::V3d> read = evaluate(m, f, cached, target);
    const std::vector<Imath::V3f> posed = animator.pose(t.frames[f]);
    ASSERT_EQ(read.size(), source.size());
    for (std::size_t g = 0; g < read.size(); ++g) {
      const Imath::V3f& p = posed[static_cast<std::size_t>(source[g])];
      worst = std::max(worst, (read[g] - Imath::V3d(p)).length());
      largest_motion = std::max(largest_motion, (Imath::V3d(p) - Imath::V3d(c.positions[static_cast<std::size_t>(source[g])])).length());
    }
  }
  // Each eye's joint turns by its own yaw (quaternion y = sin(yaw / 2) cos(pitch / 2)): on the
  // first frame the eyes converge on the camera, the left eye (+x) turning to -x, the right to +x.
  if (animator.eyes()) {
    std::map<std::string, double> first_yaw_sign;
    for (const tinygltf::AnimationChannel& ch : m.animations[0].channels) {
      const std::string& name = m.nodes.at(static_cast<std::size_t>(ch.target_node)).name;
      if ((name == "eye_l" || name == "eye_r") && ch.target_path == "rotation")
        first_yaw_sign[name] = read_accessor(m, m.animations[0].samplers.at(static_cast<std::size_t>(ch.sampler)).output).at(1);
    }
    ASSERT_EQ(first_yaw_sign.size(), 2u);
    EXPECT_LT(first_yaw_sign["eye_l"], 0.0);
    EXPECT_GT(first_yaw_sign["eye_r"], 0.0);
  }
  // The texture coordinates (TEXCOORD_0, face-varying through the copies) read back as the
  // character's, corner by corner.
  Character read_back;
  load_character_mesh(file, read_back);
  ASSERT_EQ(read_back.triangles, c.triangles);
  ASSERT_EQ(read_back.triangle_uvs.size(), c.triangle_uvs.size());
  for (std::size_t tri = 0; tri < c.triangle_uvs.size(); ++tri)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(read_back.uvs[static_cast<std::size_t>(read_back.triangle_uvs[tri][k])],
                c.uvs[static_cast<std::size_t>(c.triangle_uvs[tri][k])]) << tri;
  std::printf("glb round trip (%s, %zu frames, %zu targets, %ju bytes): worst %.3g mm, largest motion %.3g mm\n",
              test::character_name({GetParam(), 0}).c_str(), t.frames.size(), m.meshes[0].primitives[0].targets.size(),
              static_cast<std::uintmax_t>(std::filesystem::file_size(file)), worst * 1e3, largest_motion * 1e3);
  EXPECT_GT(largest_motion, 2e-3);  // the face speaks: the round trip is not of a still mesh
  EXPECT_LT(worst, 1e-5);           // 0.01 mm
  std::filesystem::remove(file);
}

INSTANTIATE_TEST_SUITE_P(BuiltIn, GltfAnimation, ::testing::Bool(), test::character_name);

}  // namespace
}  // namespace mien::anim
