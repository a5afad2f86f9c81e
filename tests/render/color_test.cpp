#include <gtest/gtest.h>

#include <algorithm>

#include "render/color/color.h"

namespace mien::render {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(ColorConfig, LoadsWithAcesCgWorkingSpaceAndSrgbViews) {
  ColorConfig config(ColorConfig::default_path());
  EXPECT_EQ(config.working_space(), "ACEScg");
  ASSERT_TRUE(contains(config.displays(), "sRGB"));
  const auto views = config.views("sRGB");
  EXPECT_TRUE(contains(views, "ACES 1.0 SDR-video"));
  EXPECT_TRUE(contains(views, "Un-tone-mapped"));
}

TEST(ColorConfig, MidGreyToDisplay) {
  ColorConfig config(ColorConfig::default_path());
  float plain[3] = {0.18f, 0.18f, 0.18f};
  config.display_processor("sRGB", "Un-tone-mapped").apply(plain, 1);
  for (float v : plain) EXPECT_NEAR(v, 0.4614f, 0.005f);  // sRGB OETF of 0.18
  float aces[3] = {0.18f, 0.18f, 0.18f};
  config.display_processor(kDefaultDisplay, kDefaultView).apply(aces, 1);
  for (float v : aces) {
    EXPECT_GT(v, 0.30f);  // ACES 1.0 SDR maps mid grey to ~0.36 sRGB code value
    EXPECT_LT(v, 0.42f);
  }
  EXPECT_NEAR(aces[0], aces[1], 1e-3f);
}

TEST(ColorConfig, WorkingToLinearSrgbAndAp0) {
  ColorConfig config(ColorConfig::default_path());
  float white[3] = {1.0f, 1.0f, 1.0f};
  config.colorspace_processor("Linear sRGB").apply(white, 1);
  for (float v : white) EXPECT_NEAR(v, 1.0f, 2e-3f);
  float red[3] = {1.0f, 0.0f, 0.0f};
  config.colorspace_processor("Linear sRGB").apply(red, 1);
  EXPECT_GT(red[0], 1.5f);  // AP1 red lies outside Rec.709
  EXPECT_LT(red[1], 0.0f);
  float grey[3] = {0.18f, 0.18f, 0.18f};
  config.colorspace_processor("ACES2065-1").apply(grey, 1);
  for (float v : grey) EXPECT_NEAR(v, 0.18f, 1e-3f);
}

TEST(ColorConfig, MissingFileAndBadViewThrow) {
  EXPECT_THROW(ColorConfig("/nonexistent/config.ocio"), std::runtime_error);
  ColorConfig config(ColorConfig::default_path());
  EXPECT_THROW(config.display_processor("sRGB", "No such view"), std::runtime_error);
}

}  // namespace
}  // namespace mien::render
