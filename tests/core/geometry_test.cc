// Known answers for angles, frame transforms, oriented boxes and polygons.
#include "core/geometry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace g2dp {
namespace {

OrientedBox Box(double x, double y, double heading, double length, double width) {
  return OrientedBox{Vec2(x, y), heading, length, width};
}

// Euclidean distance between two disjoint convex polygons (closest features are vertex-edge).
double PolygonDistance(const Polygon& a, const Polygon& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& p : a) best = std::min(best, DistanceToBoundary(b, p));
  for (const Vec2& p : b) best = std::min(best, DistanceToBoundary(a, p));
  return best;
}

TEST(WrapAngleTest, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(1.5 * kPi), -0.5 * kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-1.5 * kPi), 0.5 * kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(2.0 * kPi + 0.25), 0.25, 1e-12);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = WrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
  }
}

TEST(FrameTest, LocalGlobalKnownAnswerAndRoundTrip) {
  const Pose2 frame{1.0, 2.0, kPi / 2.0};
  const Vec2 local = ToLocal(frame, Vec2(1.0, 5.0));
  EXPECT_NEAR(local.x(), 3.0, 1e-12);  // 3 m ahead along +y
  EXPECT_NEAR(local.y(), 0.0, 1e-12);
  const Vec2 left = ToLocal(frame, Vec2(0.0, 2.0));
  EXPECT_NEAR(left.y(), 1.0, 1e-12);  // -x is to the left when facing +y
  const Pose2 p{-3.0, 4.0, 2.5};
  const Pose2 back = ToGlobal(frame, ToLocal(frame, p));
  EXPECT_NEAR(back.x, p.x, 1e-12);
  EXPECT_NEAR(back.y, p.y, 1e-12);
  EXPECT_NEAR(back.heading, p.heading, 1e-12);
  EXPECT_NEAR(ToLocal(frame, p).heading, WrapAngle(2.5 - kPi / 2.0), 1e-12);
}

TEST(FrameTest, AdvanceAlongHeading) {
  const Pose2 p = AdvanceAlongHeading({1.0, 1.0, kPi / 4.0}, std::sqrt(2.0));
  EXPECT_NEAR(p.x, 2.0, 1e-12);
  EXPECT_NEAR(p.y, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.heading, kPi / 4.0);
}

TEST(OrientedBoxTest, CornersInNuplanOrder) {
  const auto c = Box(0, 0, 0, 4, 2).Corners();
  EXPECT_TRUE(c[0].isApprox(Vec2(2, 1)));    // front-left
  EXPECT_TRUE(c[1].isApprox(Vec2(-2, 1)));   // rear-left
  EXPECT_TRUE(c[2].isApprox(Vec2(-2, -1)));  // rear-right
  EXPECT_TRUE(c[3].isApprox(Vec2(2, -1)));   // front-right
  const auto r = Box(1, 1, kPi / 2.0, 4, 2).Corners();
  EXPECT_NEAR(r[0].x(), 0.0, 1e-12);  // front-left of a box facing +y
  EXPECT_NEAR(r[0].y(), 3.0, 1e-12);
  EXPECT_GT(SignedArea(Box(0, 0, 0.3, 4, 2).AsPolygon()), 0.0);  // counter-clockwise
  EXPECT_NEAR(SignedArea(Box(0, 0, 0.3, 4, 2).AsPolygon()), 8.0, 1e-12);
}

TEST(SignedDistanceTest, AxisAlignedKnownAnswers) {
  const OrientedBox a = Box(0, 0, 0, 4, 2);
  EXPECT_NEAR(SignedDistance(a, Box(4, 0, 0, 2, 2)), 1.0, 1e-12);     // 1 m apart
  EXPECT_NEAR(SignedDistance(a, Box(2.5, 0, 0, 2, 2)), -0.5, 1e-12);  // 0.5 m overlap
  EXPECT_NEAR(SignedDistance(a, Box(3, 0, 0, 2, 2)), 0.0, 1e-12);     // touching
  EXPECT_NEAR(SignedDistance(a, Box(0, 3.5, 0, 4, 2)), 1.5, 1e-12);   // side by side
  EXPECT_NEAR(SignedDistance(a, a), -2.0, 1e-12);  // smallest penetration: across the width
  EXPECT_TRUE(Intersects(a, Box(3, 0, 0, 2, 2)));
  EXPECT_TRUE(Intersects(a, Box(2.5, 0, 0, 2, 2)));
  EXPECT_FALSE(Intersects(a, Box(4, 0, 0, 2, 2)));
}

TEST(SignedDistanceTest, RotatedFortyFiveDegrees) {
  // Unit-half squares; b is rotated 45 deg so its corner points at a's face.
  const OrientedBox a = Box(0, 0, 0, 2, 2);
  const OrientedBox b = Box(4, 0, kPi / 4.0, 2, 2);
  // a's x axis: 4 - (1 + sqrt2); b's diagonal axis: 4/sqrt2 - (sqrt2 + 1).
  EXPECT_NEAR(SignedDistance(a, b), 3.0 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(SignedDistance(b, a), 3.0 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(PolygonDistance(a.AsPolygon(), b.AsPolygon()), 3.0 - std::sqrt(2.0), 1e-12);
  // Corner-to-corner: separating axis is b's diagonal, a lower bound of the true distance.
  const OrientedBox c = Box(4, 4, kPi / 4.0, 2, 2);
  const double d = SignedDistance(a, c);
  EXPECT_NEAR(d, 4.0 * std::sqrt(2.0) - std::sqrt(2.0) - 1.0, 1e-12);
  EXPECT_LE(d, PolygonDistance(a.AsPolygon(), c.AsPolygon()) + 1e-12);
}

TEST(SignedDistanceTest, SignAgreesWithPolygonOverlapAndBoundsDistance) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-6.0, 6.0), ang(-kPi, kPi), size(0.5, 5.0);
  int separated = 0, overlapping = 0;
  for (int i = 0; i < 2000; ++i) {
    const OrientedBox a = Box(0, 0, ang(rng), size(rng), size(rng));
    const OrientedBox b = Box(pos(rng), pos(rng), ang(rng), size(rng), size(rng));
    const double d = SignedDistance(a, b);
    EXPECT_NEAR(d, SignedDistance(b, a), 1e-9);
    const bool overlap = PolygonsIntersect(a.AsPolygon(), b.AsPolygon());
    if (std::abs(d) < 1e-9) continue;
    EXPECT_EQ(d < 0.0, overlap) << "box " << i;
    if (d > 0.0) {
      ++separated;
      EXPECT_LE(d, PolygonDistance(a.AsPolygon(), b.AsPolygon()) + 1e-9);
    } else {
      ++overlapping;
    }
  }
  EXPECT_GT(separated, 100);
  EXPECT_GT(overlapping, 100);
}

TEST(PolygonTest, ContainsCountsBoundaryAsInside) {
  const Polygon square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(Contains(square, Vec2(1, 1)));
  EXPECT_TRUE(Contains(square, Vec2(2, 1)));  // edge
  EXPECT_TRUE(Contains(square, Vec2(0, 0)));  // vertex
  EXPECT_FALSE(Contains(square, Vec2(2.01, 1)));
  EXPECT_FALSE(Contains(square, Vec2(-1, 1)));
  const Polygon ell = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};  // concave L
  EXPECT_TRUE(Contains(ell, Vec2(0.5, 2.5)));
  EXPECT_TRUE(Contains(ell, Vec2(2.5, 0.5)));
  EXPECT_FALSE(Contains(ell, Vec2(2, 2)));
  EXPECT_FALSE(Contains(Polygon{}, Vec2(0, 0)));
}

// A curved lane strip of 2 * (n + 1) vertices: the left border out, the right border back.
Polygon CurvedStrip(int n) {
  Polygon strip;
  for (int i = 0; i <= n; ++i) strip.emplace_back(i * 1.0, 0.02 * i * i + 1.75);
  for (int i = n; i >= 0; --i) strip.emplace_back(i * 1.0, 0.02 * i * i - 1.75);
  return strip;
}

TEST(PolygonTest, IndexedPolygonAnswersAsContainsDoes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 1.1), t(0.0, 1.0);
  const Polygon ell = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  for (const Polygon& polygon : {CurvedStrip(80), ell, Polygon{{0, 0}, {4, 0}, {4, 4}}}) {
    const IndexedPolygon indexed(polygon);
    int inside = 0, outside = 0;
    auto check = [&](const Vec2& p) {
      const bool expected = Contains(polygon, p);
      ASSERT_EQ(indexed.Contains(p), expected) << p.transpose();
      ASSERT_EQ(indexed.DistanceTo(p), DistanceToPolygon(polygon, p)) << p.transpose();
      (expected ? inside : outside)++;
    };
    const Aabb box = Aabb::Of(polygon);
    for (int k = 0; k < 20000; ++k) {
      check(Vec2(box.min_x + u(rng) * (box.max_x - box.min_x),
                 box.min_y + u(rng) * (box.max_y - box.min_y)));
    }
    for (size_t i = 0; i < polygon.size(); ++i) {  // vertices, edge points, points just beside
      const Vec2& a = polygon[i];
      const Vec2& b = polygon[(i + 1) % polygon.size()];
      check(a);
      check(a + t(rng) * (b - a));
      const Vec2 normal = Vec2(b.y() - a.y(), a.x() - b.x()).normalized();
      check(a + 0.5 * (b - a) + 1e-7 * normal);
      check(a + 0.5 * (b - a) - 1e-7 * normal);
    }
    EXPECT_GT(inside, 100);
    EXPECT_GT(outside, 100);
  }
  EXPECT_FALSE(IndexedPolygon(Polygon{}).Contains(Vec2(0, 0)));
  EXPECT_TRUE(IndexedPolygon(Polygon{{1, 1}}).Contains(Vec2(1, 1)));  // fewer than 3 vertices
  EXPECT_FALSE(IndexedPolygon(ell).Contains(Vec2(std::nan(""), 1.0)));
}

TEST(PolygonTest, Distances) {
  const Polygon square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(DistanceToPolygon(square, Vec2(1, 1)), 0.0);
  EXPECT_NEAR(DistanceToPolygon(square, Vec2(5, 1)), 3.0, 1e-12);
  EXPECT_NEAR(DistanceToPolygon(square, Vec2(5, 6)), 5.0, 1e-12);  // to corner (2, 2)
  EXPECT_NEAR(DistanceToBoundary(square, Vec2(1, 0.5)), 0.5, 1e-12);
  EXPECT_NEAR(DistanceToSegment(Vec2(0, 1), Vec2(-1, 0), Vec2(1, 0)), 1.0, 1e-12);
  EXPECT_NEAR(DistanceToSegment(Vec2(3, 0), Vec2(-1, 0), Vec2(1, 0)), 2.0, 1e-12);
  EXPECT_NEAR(DistanceToSegment(Vec2(3, 4), Vec2(0, 0), Vec2(0, 0)), 5.0, 1e-12);
  EXPECT_NEAR(SignedArea(square), 4.0, 1e-12);
  const Polygon clockwise(square.rbegin(), square.rend());
  EXPECT_NEAR(SignedArea(clockwise), -4.0, 1e-12);
}

TEST(PolygonTest, SegmentsIntersect) {
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));     // cross
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {1, 0}, {1, 0}, {1, 5}));     // touch at endpoint
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 0}, {1, 0}, {1, 5}));     // T junction
  EXPECT_TRUE(SegmentsIntersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));     // collinear overlap
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));    // collinear disjoint
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));    // parallel
  EXPECT_FALSE(SegmentsIntersect({0, 0}, {1, 1}, {2, 0}, {1.6, 1}));  // lines cross off-segment
}

TEST(PolygonTest, PolygonsIntersect) {
  const Polygon big = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
  const Polygon small = {{4, 4}, {5, 4}, {5, 5}, {4, 5}};
  const Polygon apart = {{11, 0}, {12, 0}, {12, 1}};
  const Polygon touching = {{10, 5}, {12, 5}, {12, 6}};
  EXPECT_TRUE(PolygonsIntersect(big, small));  // containment without edge crossing
  EXPECT_TRUE(PolygonsIntersect(small, big));
  EXPECT_FALSE(PolygonsIntersect(big, apart));
  EXPECT_TRUE(PolygonsIntersect(big, touching));
}

}  // namespace
}  // namespace g2dp
