#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <thread>

#include "render/film/contact_sheet.h"
#include "render/film/exr_writer.h"
#include "common/temporary_file.h"
#include "render/film/image_file.h"
#include "test_util.h"

namespace mien::render {
namespace {

using testing::scratch_dir;

FrameImage small_frame() {
  const auto mesh = icosphere(1);
  Renderer r(mesh.topology, testing::grey_library(), testing::sphere_scene(),
             testing::tiny_preset(24, 16, 2, 0, 2));
  return r.render(mesh.positions, 3);
}

std::vector<std::filesystem::path> listing(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path().filename());
  return out;
}

std::string bytes_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(WriteExr, ChannelsHalfChromaticitiesAndNoTempLeft) {
  const auto dir = scratch_dir("exr");
  const FrameImage img = small_frame();
  const auto file = dir / "frame_0003.exr";
  write_exr(img, file);
  EXPECT_EQ(listing(dir), std::vector<std::filesystem::path>{"frame_0003.exr"});

  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  EXPECT_EQ(spec.width, 24);
  EXPECT_EQ(spec.height, 16);
  ASSERT_EQ(spec.nchannels, 11);
  for (const char* name : {"R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B", "normal.X", "normal.Y",
                           "normal.Z", "depth.Z"})
    EXPECT_GE(spec.channelindex(name), 0) << name;
  for (int c = 0; c < spec.nchannels; ++c) EXPECT_EQ(spec.channelformat(c), OIIO::TypeDesc::HALF);
  const OIIO::ParamValue* chroma = spec.find_attribute("chromaticities");
  ASSERT_NE(chroma, nullptr);
  ASSERT_EQ(chroma->type().basetype, OIIO::TypeDesc::FLOAT);
  ASSERT_EQ(chroma->type().numelements() * chroma->type().aggregate, 8u);
  const float* c = static_cast<const float*>(chroma->data());
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(c[i], kAcesCgChromaticities[i], 1e-5f);
  EXPECT_EQ(spec.get_string_attribute("compression"), "zip");

  // Values survive (to half precision); background depth is +inf.
  std::vector<float> pixels(static_cast<std::size_t>(24) * 16 * 11);
  ASSERT_TRUE(in->read_image(0, 0, 0, 11, OIIO::TypeDesc::FLOAT, pixels.data()));
  const int r = spec.channelindex("R"), z = spec.channelindex("depth.Z");
  const int a = spec.channelindex("A");
  const std::size_t centre = 8 * 24 + 12;
  EXPECT_NEAR(pixels[centre * 11 + r], img.beauty[3 * centre], 2e-3f + 1e-3f * img.beauty[3 * centre]);
  EXPECT_NEAR(pixels[centre * 11 + a], img.alpha[centre], 1e-3f);
  EXPECT_TRUE(std::isinf(pixels[z]));  // pixel 0 is background
  in->close();

  // Deterministic bytes: the same frame written again (a second later, so no timestamp can
  // hide in the header) is byte-identical.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  const auto again = dir / "again.exr";
  write_exr(img, again);
  EXPECT_EQ(bytes_of(file), bytes_of(again));
}

TEST(WriteExr, FailureLeavesNoFileBehind) {
  const auto dir = scratch_dir("bad");
  FrameImage broken;
  broken.width = 4;
  broken.height = 4;
  EXPECT_THROW(write_exr(broken, dir / "x.exr"), std::invalid_argument);
  EXPECT_TRUE(listing(dir).empty());

  // OpenImageIO itself fails (the temporary's name is taken by an empty directory): the error
  // names the target file and the cleanup leaves neither the target nor the temporary.
  const auto file = dir / "y.exr";
  std::filesystem::create_directories(temporary_sibling(file));
  try {
    write_exr(small_frame(), file);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(listing(dir).empty());
}

TEST(ContactSheet, GridOfDisplayFrames) {
  const auto dir = scratch_dir("sheet");
  ColorConfig config(ColorConfig::default_path());
  ContactSheet sheet(2, 12, 8, config.display_processor(kDefaultDisplay, kDefaultView));
  const FrameImage img = small_frame();
  for (int i = 0; i < 3; ++i) sheet.add(img);
  const auto file = dir / "sheet.png";
  sheet.write_png(file);
  EXPECT_EQ(listing(dir), std::vector<std::filesystem::path>{"sheet.png"});
  auto in = OIIO::ImageInput::open(file.string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().width, 24);
  EXPECT_EQ(in->spec().height, 16);
  EXPECT_EQ(in->spec().nchannels, 3);
  EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT8);
  std::vector<unsigned char> px(24 * 16 * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  // Tile 0 centre shows the lit sphere; the empty 4th slot (bottom right) is black.
  EXPECT_GT(px[3 * (4 * 24 + 6)] + px[3 * (4 * 24 + 6) + 1], 20);
  EXPECT_EQ(px[3 * (12 * 24 + 18)], 0);
}

}  // namespace
}  // namespace mien::render
