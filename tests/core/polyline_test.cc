// Polyline arc length, projection, interpolation, slicing and curvature.
#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry.h"

namespace g2dp {
namespace {

Polyline Elbow() { return Polyline({{0, 0}, {10, 0}, {10, 10}}); }

TEST(PolylineTest, ArcLengthsAndDuplicates) {
  const Polyline p({{0, 0}, {0, 0}, {3, 4}, {3, 4}, {3, 10}});
  ASSERT_EQ(p.points().size(), 3u);
  EXPECT_DOUBLE_EQ(p.arc_lengths()[1], 5.0);
  EXPECT_DOUBLE_EQ(p.length(), 11.0);
  EXPECT_FALSE(p.empty());
  EXPECT_TRUE(Polyline({{1, 1}}).empty());
  EXPECT_TRUE(Polyline().empty());
  EXPECT_DOUBLE_EQ(Polyline().length(), 0.0);
}

TEST(PolylineTest, ProjectSignedLateralOffset) {
  const Polyline p = Elbow();
  PolylineProjection left = p.Project({5, 2});
  EXPECT_NEAR(left.arc_length, 5.0, 1e-12);
  EXPECT_NEAR(left.lateral_offset, 2.0, 1e-12);
  EXPECT_NEAR(left.heading, 0.0, 1e-12);
  EXPECT_EQ(left.segment, 0);
  EXPECT_NEAR(p.Project({5, -2}).lateral_offset, -2.0, 1e-12);
  // Heading north on the second segment: east is to the right.
  const PolylineProjection right = p.Project({12, 5});
  EXPECT_NEAR(right.arc_length, 15.0, 1e-12);
  EXPECT_NEAR(right.lateral_offset, -2.0, 1e-12);
  EXPECT_NEAR(right.heading, kPi / 2.0, 1e-12);
  EXPECT_EQ(right.segment, 1);
  // Before the start: clamped to s = 0, distance to the first point.
  const PolylineProjection before = p.Project({-3, 4});
  EXPECT_NEAR(before.arc_length, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(before.lateral_offset), 5.0, 1e-12);
}

TEST(PolylineTest, ProjectIsGlobal) {
  // A hairpin: the point is near the return leg, far along the arc.
  const Polyline p({{0, 0}, {20, 0}, {20, 2}, {0, 2}});
  const PolylineProjection proj = p.Project({3, 2.4});
  EXPECT_NEAR(proj.arc_length, 20 + 2 + 17, 1e-12);
  EXPECT_NEAR(proj.lateral_offset, -0.4, 1e-12);  // travelling -x: +y is to the right
  EXPECT_EQ(proj.segment, 2);
}

TEST(PolylineTest, PointHeadingPoseAt) {
  const Polyline p = Elbow();
  EXPECT_TRUE(p.PointAt(15).isApprox(Vec2(10, 5)));
  EXPECT_TRUE(p.PointAt(-1).isApprox(Vec2(0, 0)));
  EXPECT_TRUE(p.PointAt(100).isApprox(Vec2(10, 10)));
  EXPECT_NEAR(p.HeadingAt(3), 0.0, 1e-12);
  EXPECT_NEAR(p.HeadingAt(15), kPi / 2.0, 1e-12);
  EXPECT_NEAR(p.HeadingAt(100), kPi / 2.0, 1e-12);
  const Pose2 pose = p.PoseAt(12);
  EXPECT_NEAR(pose.x, 10, 1e-12);
  EXPECT_NEAR(pose.y, 2, 1e-12);
  EXPECT_NEAR(pose.heading, kPi / 2.0, 1e-12);
  // Projecting a point on the line gives back its arc length.
  for (double s = 0.5; s < 20; s += 1.3) EXPECT_NEAR(p.Project(p.PointAt(s)).arc_length, s, 1e-9);
}

TEST(PolylineTest, ResampleAndSlice) {
  const std::vector<Vec2> r = Elbow().Resample(5);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_TRUE(r[1].isApprox(Vec2(5, 0)));
  EXPECT_TRUE(r[2].isApprox(Vec2(10, 0)));
  EXPECT_TRUE(r[3].isApprox(Vec2(10, 5)));
  EXPECT_TRUE(r[4].isApprox(Vec2(10, 10)));
  const Polyline slice = Elbow().Slice(5, 15);
  ASSERT_EQ(slice.points().size(), 3u);
  EXPECT_TRUE(slice.points().front().isApprox(Vec2(5, 0)));
  EXPECT_TRUE(slice.points()[1].isApprox(Vec2(10, 0)));
  EXPECT_TRUE(slice.points().back().isApprox(Vec2(10, 5)));
  EXPECT_NEAR(slice.length(), 10.0, 1e-12);
  EXPECT_NEAR(Elbow().Slice(-5, 50).length(), 20.0, 1e-12);
  EXPECT_TRUE(Elbow().Slice(8, 8).empty());
}

TEST(PolylineTest, CurvatureOfCircleAndLine) {
  std::vector<Vec2> circle;
  const double radius = 10.0;
  for (int i = 0; i <= 100; ++i) {
    const double a = kPi * i / 100.0;
    circle.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  const Polyline arc(circle);
  EXPECT_NEAR(arc.CurvatureAt(arc.length() / 2), 1.0 / radius, 1e-3);
  std::vector<Vec2> cw(circle.rbegin(), circle.rend());
  EXPECT_NEAR(Polyline(cw).CurvatureAt(arc.length() / 2), -1.0 / radius, 1e-3);
  EXPECT_NEAR(Polyline({{0, 0}, {1, 0}, {2, 0}, {5, 0}}).CurvatureAt(1.5), 0.0, 1e-12);
}

}  // namespace
}  // namespace g2dp
