// The meshes `mien animate` writes (docs/exports.md): the point caches (PC2, MDD) read back by
// a reader of the formats' own, and the OBJ read back as text.
#include "anim/exporters/obj_mesh.h"
#include "anim/exporters/point_cache.h"
#include "anim/timeline/timeline.h"
#include "base/data_path.h"

#include <gtest/gtest.h>

#include "tests/anim/built_in_characters.h"
#include "tests/anim/timeline/loaded_timeline_models.h"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace mien::anim {
namespace {

namespace fs = std::filesystem;

// A fresh directory for one test (ctest runs the tests of this file in parallel processes).
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mien_mesh_exports_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The formats' fields, read in their byte order: PC2 little-endian, MDD big-endian.
struct Reader {
  const std::string& data;
  bool big_endian;
  std::size_t at = 0;
  std::uint32_t u32() {
    if (at + 4 > data.size()) throw std::out_of_range("read past the end");
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const auto byte = static_cast<std::uint32_t>(static_cast<unsigned char>(data[at + i]));
      v |= byte << (big_endian ? 24 - 8 * i : 8 * i);
    }
    at += 4;
    return v;
  }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32() {
    const std::uint32_t u = u32();
    float f;
    std::memcpy(&f, &u, 4);
    return f;
  }
};

const ExpressionRig& rig() {
  static const ExpressionRig r = load_expression_rig(data_path("anim/expression/data/expression_rig.json"));
  return r;
}

// A two-line shot on the ICT head and its frames 20-60 (speech, a smile, the head moving).
struct PosedShot {
  const Character& character = test::built_in(true);
  const FaceAnimator animator{character, rig()};
  const Timeline timeline = plan_timeline(timeline_models(), parse_script(
      "[shot cache]\n{happiness=1 intensity=0.8} Bob, a big blue boat!\n妈妈八点出门。\n", "cache.script"));
  const PointCacheFrames frames{20, 41, timeline.fps};
  std::vector<Imath::V3f> pose(int frame) const { return animator.pose(timeline.frames.at(frame - 1)); }
};

const PosedShot& posed() {
  static const PosedShot p;
  return p;
}

// Every point of every frame as the pose gives it, bit for bit (float in, float out), and the
// face moves between the frames checked.
void expect_frames_are_the_poses(Reader& r, const PosedShot& p) {
  float moved = 0;
  for (int k = 0; k < p.frames.count; ++k) {
    const std::vector<Imath::V3f> expected = p.pose(p.frames.first + k);
    std::size_t wrong = 0;
    for (const Imath::V3f& e : expected) {
      Imath::V3f got;
      for (int axis = 0; axis < 3; ++axis) got[axis] = r.f32();  // in order: x, y, z
      wrong += got != e;
      moved = std::max(moved, (got - p.character.positions[&e - expected.data()]).length());
    }
    EXPECT_EQ(wrong, 0u) << "frame " << p.frames.first + k;
  }
  EXPECT_GT(moved, 0.005f);  // metres: the lips, jaw and head moved
  EXPECT_EQ(r.at, r.data.size());
}

TEST(PointCache, Pc2HasItsHeaderAndEveryFramesPose) {
  const PosedShot& p = posed();
  ASSERT_GE(static_cast<int>(p.timeline.frames.size()), 60);
  const fs::path file = scratch("pc2") / "cache.pc2";
  write_point_cache(PointCacheFormat::pc2, file, p.character.positions.size(), p.frames, [&](int n) { return p.pose(n); });
  const std::string data = bytes_of(file);
  ASSERT_EQ(data.size(), 32 + p.frames.count * p.character.positions.size() * 12);
  EXPECT_EQ(std::memcmp(data.data(), "POINTCACHE2\0", 12), 0);
  Reader r{data, false, 12};
  EXPECT_EQ(r.i32(), 1);  // version
  EXPECT_EQ(r.i32(), static_cast<std::int32_t>(p.character.positions.size()));
  EXPECT_EQ(r.f32(), 20.0f);  // start frame
  EXPECT_EQ(r.f32(), 1.0f);   // one sample a frame
  EXPECT_EQ(r.i32(), 41);
  expect_frames_are_the_poses(r, p);
}

TEST(PointCache, MddHasItsHeaderTimesAndEveryFramesPose) {
  const PosedShot& p = posed();
  const fs::path file = scratch("mdd") / "cache.mdd";
  write_point_cache(PointCacheFormat::mdd, file, p.character.positions.size(), p.frames, [&](int n) { return p.pose(n); });
  const std::string data = bytes_of(file);
  ASSERT_EQ(data.size(), 8 + p.frames.count * (4 + p.character.positions.size() * 12));
  Reader r{data, true};
  EXPECT_EQ(r.i32(), 41);
  EXPECT_EQ(r.i32(), static_cast<std::int32_t>(p.character.positions.size()));
  for (int k = 0; k < p.frames.count; ++k)  // frame n at (n - 1) / fps seconds, as timeline.json has it
    EXPECT_EQ(r.f32(), static_cast<float>((19 + k) / p.timeline.fps)) << k;
  expect_frames_are_the_poses(r, p);
}

// A failure part-way (a pose that throws, a frame of the wrong size, a missing directory)
// leaves neither the cache nor its temporary.
TEST(PointCache, AFailureLeavesNothing) {
  const PosedShot& p = posed();
  const fs::path dir = scratch("failure");
  const std::size_t n = p.character.positions.size();
  const auto failing = [&](int frame) {
    if (frame == 30) throw std::runtime_error("pose failed");
    return p.pose(frame);
  };
  EXPECT_THROW(write_point_cache(PointCacheFormat::pc2, dir / "a.pc2", n, p.frames, failing), std::runtime_error);
  EXPECT_THROW(write_point_cache(PointCacheFormat::mdd, dir / "a.mdd", n + 1, p.frames, [&](int f) { return p.pose(f); }),
               std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_THROW(write_point_cache(PointCacheFormat::pc2, dir / "missing" / "a.pc2", n, p.frames, [&](int f) { return p.pose(f); }),
               std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir));
}

// The OBJ's numbers read back as the pose's floats exactly; its texture coordinates and faces
// are the character's.
TEST(ObjMesh, ReadsBackAsThePoseWithTheCharactersFacesAndUvs) {
  const PosedShot& p = posed();
  const Character& c = p.character;
  ASSERT_FALSE(c.triangle_uvs.empty());
  const fs::path file = scratch("obj") / "frame.obj";
  const std::vector<Imath::V3f> pose = p.pose(40);
  ObjMeshWriter(c, ObjMeshWriter::Uvs::with).write(pose, file);
  std::ifstream in(file);
  std::string line;
  std::vector<Imath::V3f> v;
  std::vector<Imath::V2f> vt;
  std::size_t faces = 0, wrong_faces = 0, materials = 0;
  const auto number = [](const char*& s, const char* end, auto& value) {
    while (s < end && *s == ' ') ++s;
    const auto [next, error] = std::from_chars(s, end, value);
    if (error != std::errc()) throw std::runtime_error("not a number");
    s = next;
  };
  while (std::getline(in, line)) {
    const char* s = line.data() + 2;
    const char* end = line.data() + line.size();
    if (line.rfind("v ", 0) == 0) {
      Imath::V3f x;
      number(s, end, x.x), number(s, end, x.y), number(s, end, x.z);
      v.push_back(x);
    } else if (line.rfind("vt ", 0) == 0) {
      Imath::V2f uv;
      ++s;
      number(s, end, uv.x), number(s, end, uv.y);
      vt.push_back(uv);
    } else if (line.rfind("usemtl ", 0) == 0) {
      ++materials;
    } else if (line.rfind("f ", 0) == 0) {
      bool same = faces < c.triangles.size();
      for (int k = 0; k < 3 && same; ++k) {
        int vertex = 0, uv = 0;
        number(s, end, vertex);
        ++s;  // '/'
        number(s, end, uv);
        same = vertex - 1 == c.triangles[faces][k] && uv - 1 == c.triangle_uvs[faces][k];
      }
      wrong_faces += !same;
      ++faces;
    }
  }
  ASSERT_EQ(v.size(), pose.size());
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < v.size(); ++i) wrong += v[i] != pose[i];
  EXPECT_EQ(wrong, 0u);
  ASSERT_EQ(vt.size(), c.uvs.size());
  for (std::size_t i = 0; i < vt.size(); ++i) ASSERT_EQ(vt[i], Imath::V2f(c.uvs[i].x, 1.0f - c.uvs[i].y)) << i;
  EXPECT_EQ(faces, c.triangles.size());
  EXPECT_EQ(wrong_faces, 0u);
  EXPECT_GT(materials, 1u);
  EXPECT_THROW(ObjMeshWriter(c, ObjMeshWriter::Uvs::with).write(std::vector<Imath::V3f>(3), file), std::invalid_argument);
  // A frame of a sequence: the same vertices and faces, no texture coordinates.
  const fs::path plain = file.parent_path() / "plain.obj";
  ObjMeshWriter(c, ObjMeshWriter::Uvs::without).write(pose, plain);
  std::ifstream plain_in(plain);
  std::size_t plain_v = 0, plain_vt = 0, plain_f = 0, first_face_ok = 0;
  while (std::getline(plain_in, line)) {
    plain_v += line.rfind("v ", 0) == 0;
    plain_vt += line.rfind("vt ", 0) == 0;
    if (line.rfind("f ", 0) == 0 && plain_f++ == 0) {
      const auto& t0 = c.triangles[0];
      first_face_ok = line == "f " + std::to_string(t0[0] + 1) + ' ' + std::to_string(t0[1] + 1) + ' ' + std::to_string(t0[2] + 1);
    }
  }
  EXPECT_EQ(plain_v, pose.size());
  EXPECT_EQ(plain_vt, 0u);
  EXPECT_EQ(plain_f, c.triangles.size());
  EXPECT_TRUE(first_face_ok);
}

}  // namespace
}  // namespace mien::anim
