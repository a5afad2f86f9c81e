#include "anim/dffd/sibson_coordinates.h"

#include <gtest/gtest.h>

#include <numeric>
#include <vector>

namespace mien::anim {
namespace {

const std::vector<Imath::V2d> kSquare = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}};

TEST(SibsonCoordinates, ControlPointHasWeightOneOnItself) {
  const std::vector<Imath::V2d> points = {{0.5, 0.5}, {1, 0}};
  SibsonCoordinates coords(kSquare, points);
  ASSERT_EQ(coords.neighbours(0).size(), 1u);
  EXPECT_EQ(coords.neighbours(0)[0], 4);
  EXPECT_NEAR(coords.weights(0)[0], 1.0, 1e-12);
  ASSERT_EQ(coords.neighbours(1).size(), 1u);
  EXPECT_EQ(coords.neighbours(1)[0], 1);
}

TEST(SibsonCoordinates, WeightsArePartitionOfUnityAndReproducePosition) {
  // Sibson coordinates have linear precision: Σ u_i p_i = p.
  const std::vector<Imath::V2d> points = {{0.2, 0.3}, {0.7, 0.6}, {0.51, 0.12}};
  SibsonCoordinates coords(kSquare, points);
  for (std::size_t p = 0; p < points.size(); ++p) {
    const auto n = coords.neighbours(p);
    const auto w = coords.weights(p);
    ASSERT_FALSE(n.empty());
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0), 1.0, 1e-12);
    Imath::V2d reproduced(0.0);
    for (std::size_t k = 0; k < n.size(); ++k) reproduced += kSquare[n[k]] * w[k];
    EXPECT_NEAR(reproduced.x, points[p].x, 1e-9);
    EXPECT_NEAR(reproduced.y, points[p].y, 1e-9);
  }
}

TEST(SibsonCoordinates, OutsideHullStaysStill) {
  const std::vector<Imath::V2d> points = {{2, 2}, {-0.1, 0.5}};
  SibsonCoordinates coords(kSquare, points);
  EXPECT_TRUE(coords.neighbours(0).empty());
  EXPECT_TRUE(coords.neighbours(1).empty());
  std::vector<Imath::V3f> moved(5, Imath::V3f(1, 2, 3));
  std::vector<Imath::V3f> displacement(points.size(), Imath::V3f(0.0f));
  coords.accumulate(moved, displacement);
  EXPECT_EQ(displacement[0], Imath::V3f(0.0f));
}

TEST(SibsonCoordinates, Equation1MovesPointsByWeightedControlDisplacement) {
  // Moving only the centre control point moves a point near it most, a far one less.
  const std::vector<Imath::V2d> points = {{0.45, 0.5}, {0.1, 0.1}};
  SibsonCoordinates coords(kSquare, points);
  std::vector<Imath::V3f> control_displacement(5, Imath::V3f(0.0f));
  control_displacement[4] = Imath::V3f(0, 1, 0);
  std::vector<Imath::V3f> displacement(points.size(), Imath::V3f(0.0f));
  coords.accumulate(control_displacement, displacement);
  EXPECT_GT(displacement[0].y, 0.5f);
  EXPECT_LT(displacement[1].y, displacement[0].y);
  EXPECT_GE(displacement[1].y, 0.0f);
  EXPECT_FLOAT_EQ(displacement[0].x, 0.0f);
}

TEST(SibsonCoordinates, CoincidentControlPointsAreRejected) {
  const std::vector<Imath::V2d> controls = {{0, 0}, {1, 0}, {0, 1}, {1, 0}};
  EXPECT_THROW(SibsonCoordinates(controls, std::vector<Imath::V2d>{}), std::invalid_argument);
}

}  // namespace
}  // namespace mien::anim
