// Capsules and ellipsoids: inside tests against closed forms, ray entry
// points against a brute-force march, bounds against samples.
#include "topopose/synth/subject.h"

#include <gtest/gtest.h>

#include <random>

using topopose::synth::Primitive;
using topopose::synth::Subject;

namespace {

#if defined(TOPOPOSE_SANITIZED)
constexpr int kRays = 80;
#else
constexpr int kRays = 300;
#endif

std::vector<Primitive> samplePrimitives() {
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return {Primitive::capsule("c", Eigen::Vector3d(-0.3, 0.1, 0.2), Eigen::Vector3d(0.4, -0.2, 0.5), 0.15),
          Primitive::capsule("ball", Eigen::Vector3d(0.1, 0.1, 0.1), Eigen::Vector3d(0.1, 0.1, 0.1), 0.2),
          Primitive::ellipsoid("e", Eigen::Vector3d(0.05, -0.1, 0.3), R, Eigen::Vector3d(0.4, 0.15, 0.25))};
}

}  // namespace

TEST(Primitive, CapsuleInsideIsDistanceToSegment) {
  const Primitive c = Primitive::capsule("c", Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1), 0.25);
  EXPECT_TRUE(c.contains({0, 0, 0.5}));
  EXPECT_TRUE(c.contains({0.249, 0, 0.5}));
  EXPECT_FALSE(c.contains({0.251, 0, 0.5}));
  EXPECT_TRUE(c.contains({0, 0, 1.249}));   // in the end cap
  EXPECT_FALSE(c.contains({0, 0, 1.251}));
  EXPECT_FALSE(c.contains({0.2, 0, -0.2}));  // outside the cap ball: 0.283 from a
  EXPECT_TRUE(c.contains({0.15, 0, -0.15}));
}

TEST(Primitive, EllipsoidInsideFollowsItsAxes) {
  // Long axis (0.5) along world y after a 90 degree turn about z.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Primitive e = Primitive::ellipsoid("e", Eigen::Vector3d(1, 1, 1), R, Eigen::Vector3d(0.5, 0.1, 0.2));
  EXPECT_TRUE(e.contains({1, 1.49, 1}));
  EXPECT_FALSE(e.contains({1.49, 1, 1}));
  EXPECT_TRUE(e.contains({1.09, 1, 1}));
  EXPECT_FALSE(e.contains({1.11, 1, 1}));
  EXPECT_TRUE(e.contains({1, 1, 1.19}));
  EXPECT_FALSE(e.contains({1, 1, 1.21}));
}

TEST(Primitive, RayEntryMatchesBruteForceMarch) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (const Primitive& p : samplePrimitives()) {
    int hits = 0;
    for (int k = 0; k < kRays; ++k) {
      const Eigen::Vector3d o = 1.5 * Eigen::Vector3d(U(gen), U(gen), U(gen)).normalized();
      // Aim near the primitive so that about half of the rays hit.
      const Eigen::Vector3d target = 0.35 * Eigen::Vector3d(U(gen), U(gen), U(gen));
      const Eigen::Vector3d d = (target - o) * (0.5 + 0.5 * (U(gen) + 1.0));  // any length
      const auto t = p.intersect(o, d);
      // March from the origin: first sample inside.
      const double step = 1e-4 / d.norm();
      double first = -1;
      for (double s = 0; s < 3.0 / d.norm(); s += step)
        if (p.contains(o + s * d)) {
          first = s;
          break;
        }
      if (first < 0) {
        EXPECT_FALSE(t.has_value()) << p.part << " ray " << k;
      } else {
        ASSERT_TRUE(t.has_value()) << p.part << " ray " << k;
        EXPECT_NEAR(*t * d.norm(), first * d.norm(), 2e-4) << p.part << " ray " << k;
        ++hits;
      }
    }
    EXPECT_GT(hits, kRays / 6) << p.part;
    EXPECT_LT(hits, kRays - kRays / 30) << p.part;
  }
}

TEST(Primitive, RayFromInsideStartsAtZeroAndRaysMissBehind) {
  for (const Primitive& p : samplePrimitives()) {
    const Eigen::Vector3d c = p.bounds().center();
    ASSERT_TRUE(p.contains(c)) << p.part;
    EXPECT_EQ(p.intersect(c, Eigen::Vector3d(1, 0, 0)).value_or(-1), 0.0) << p.part;
    // Pointing away from it, far outside: no hit.
    EXPECT_FALSE(p.intersect(c + Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(1, 0, 0)).has_value());
    EXPECT_TRUE(p.intersect(c + Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(-1, 0, 0)).has_value());
  }
}

TEST(Primitive, BoundsAreTightAndContainTheShape) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (const Primitive& p : samplePrimitives()) {
    const Eigen::AlignedBox3d b = p.bounds();
    Eigen::AlignedBox3d seen;
    seen.setEmpty();
    for (int k = 0; k < 200000; ++k) {
      const Eigen::Vector3d x = b.min() + (b.max() - b.min()).cwiseProduct(
                                              Eigen::Vector3d(U(gen), U(gen), U(gen)));
      if (p.contains(x)) seen.extend(x);
    }
    // Outside the bounds nothing is inside.
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d x = b.min() - 0.5 * (b.max() - b.min()) +
                                2.0 * (b.max() - b.min()).cwiseProduct(Eigen::Vector3d(U(gen), U(gen), U(gen)));
      if (!b.contains(x)) {
        EXPECT_FALSE(p.contains(x)) << p.part;
      }
    }
    EXPECT_TRUE(((seen.min() - b.min()).array() < 0.02).all()) << p.part;
    EXPECT_TRUE(((b.max() - seen.max()).array() < 0.02).all()) << p.part;
  }
}

TEST(Primitive, MirroredAndMovedPrimitivesKeepTheirShape) {
  Eigen::Affine3d T = Eigen::Affine3d::Identity();
  T.linear() = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  T.translation() = Eigen::Vector3d(0.2, 0.0, -0.1);
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> U(-0.8, 0.8);
  for (const Primitive& p : samplePrimitives()) {
    const Primitive q = p.transformed(T);
    for (int k = 0; k < 2000; ++k) {
      const Eigen::Vector3d x(U(gen), U(gen), U(gen));
      EXPECT_EQ(p.contains(x), q.contains(T * x)) << p.part;
    }
  }
}
