#include "engine/collision/distance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <random>

#include <gtest/gtest.h>

#include "engine/core/mesh.h"

namespace tb {
namespace {

// Independent reference: the minimum of |P(s) - Q(t)| over [0,1]^2 is either
// the interior stationary point or lies on one of the four edges of the
// parameter square, each a clamped point-to-segment distance. (FCL uses the
// Ericson clamping recursion instead.)
double pointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

double segmentSegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                              const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  double best = std::min({pointSegmentDistance(p0, q0, q1), pointSegmentDistance(p1, q0, q1),
                          pointSegmentDistance(q0, p0, p1), pointSegmentDistance(q1, p0, p1)});
  // interior: solve the 2x2 normal equations of |p0 + s u - q0 - t v|^2
  const Eigen::Vector3d u = p1 - p0, v = q1 - q0, w = p0 - q0;
  Eigen::Matrix2d m;
  m << u.dot(u), -u.dot(v), -u.dot(v), v.dot(v);
  const Eigen::Vector2d rhs(-u.dot(w), v.dot(w));
  if (std::abs(m.determinant()) > 1e-12) {
    const Eigen::Vector2d st = m.inverse() * rhs;
    if (st.x() >= 0 && st.x() <= 1 && st.y() >= 0 && st.y() <= 1)
      best = std::min(best, (p0 + st.x() * u - q0 - st.y() * v).norm());
  }
  return best;
}

Eigen::Isometry3d randomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::normal_distribution<double> n(0, 1);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return t;
}

TEST(DistanceTest, CapsuleCapsuleMatchesSegmentDistance) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(0.01, 0.1), length(0.0, 0.4);
  int separated = 0, penetrating = 0;
  for (int i = 0; i < 500; ++i) {
    const double ra = radius(rng), rb = radius(rng), la = length(rng), lb = length(rng);
    const Eigen::Isometry3d pa = randomPose(rng, 0.3), pb = randomPose(rng, 0.3);
    const Eigen::Vector3d a0 = pa * Eigen::Vector3d(0, 0, -la / 2), a1 = pa * Eigen::Vector3d(0, 0, la / 2);
    const Eigen::Vector3d b0 = pb * Eigen::Vector3d(0, 0, -lb / 2), b1 = pb * Eigen::Vector3d(0, 0, lb / 2);
    const double expected = segmentSegmentDistance(a0, a1, b0, b1) - ra - rb;
    const DistanceResult r = computeDistance(CapsuleShape(ra, la), pa, CapsuleShape(rb, lb), pb);
    ASSERT_NEAR(r.distance, expected, 1e-9) << "case " << i;
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-9);
    if (expected > 1e-6) {
      ++separated;
      // witness points on the surfaces, normal from b to a
      EXPECT_NEAR(pointSegmentDistance(r.point_a, a0, a1), ra, 1e-9);
      EXPECT_NEAR(pointSegmentDistance(r.point_b, b0, b1), rb, 1e-9);
      EXPECT_NEAR((r.point_a - r.point_b).norm(), expected, 1e-9);
      EXPECT_GT(r.normal.dot(r.point_a - r.point_b), 0.0);
    } else if (expected < -1e-6) {
      ++penetrating;
    }
  }
  EXPECT_GT(separated, 50);
  EXPECT_GT(penetrating, 20);
}

TEST(DistanceTest, CapsulePenetrationNormalPushesAOut) {
  // two parallel capsules along z, a at x = 0.05, b at x = 0: overlap 0.05 m
  Eigen::Isometry3d pa = Eigen::Isometry3d::Identity(), pb = Eigen::Isometry3d::Identity();
  pa.translation() = Eigen::Vector3d(0.05, 0, 0);
  pa.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const DistanceResult r = computeDistance(CapsuleShape(0.05, 0.2), pa, CapsuleShape(0.05, 0.2), pb);
  EXPECT_NEAR(r.distance, -0.05, 1e-9);
  EXPECT_NEAR(r.normal.x(), 1.0, 1e-9);
}

// sphere vs box, closed form in the box frame
double sphereBoxReference(double r, const Eigen::Vector3d& c_world, const Eigen::Vector3d& size,
                          const Eigen::Isometry3d& box_pose) {
  const Eigen::Vector3d c = box_pose.inverse() * c_world;
  const Eigen::Vector3d h = size / 2;
  const Eigen::Vector3d clamped = c.cwiseMax(-h).cwiseMin(h);
  if ((c - clamped).norm() > 0) return (c - clamped).norm() - r;
  // centre inside: the nearest face is the smallest slack
  return -((h - c.cwiseAbs()).minCoeff() + r);
}

TEST(DistanceTest, SphereBoxMatchesClosedForm) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> side(0.05, 0.4), radius(0.01, 0.1);
  int penetrating = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d size(side(rng), side(rng), side(rng));
    const double r = radius(rng);
    const Eigen::Isometry3d box_pose = randomPose(rng, 0.2);
    const Eigen::Isometry3d sphere_pose = randomPose(rng, 0.3);
    const double expected = sphereBoxReference(r, sphere_pose.translation(), size, box_pose);
    const DistanceResult d = computeDistance(SphereShape(r), sphere_pose, BoxShape(size), box_pose);
    if (expected > 1e-6) {
      ASSERT_NEAR(d.distance, expected, 1e-9) << "case " << i;
      // closest point on the box is on its surface
      const Eigen::Vector3d pb = box_pose.inverse() * d.point_b;
      EXPECT_NEAR(((size / 2) - pb.cwiseAbs()).minCoeff(), 0.0, 1e-9);
      EXPECT_NEAR((d.point_a - sphere_pose.translation()).norm(), r, 1e-9);
      EXPECT_NEAR(d.normal.dot((d.point_a - d.point_b).normalized()), 1.0, 1e-9);
    } else if (expected < -1e-3) {
      ++penetrating;
      EXPECT_NEAR(d.distance, expected, 1e-9) << "case " << i;
    }
  }
  EXPECT_GT(penetrating, 5);
}

TEST(DistanceTest, SphereBoxPenetrationNormalPointsOutOfBox) {
  // sphere centre 0.04 below the top face of a 0.2 box: depth 0.04 + r
  Eigen::Isometry3d sphere = Eigen::Isometry3d::Identity();
  sphere.translation() = Eigen::Vector3d(0.01, 0.02, 0.06);
  const DistanceResult d = computeDistance(SphereShape(0.05), sphere, BoxShape(Eigen::Vector3d(0.2, 0.2, 0.2)),
                                           Eigen::Isometry3d::Identity());
  EXPECT_NEAR(d.distance, -0.09, 1e-9);
  EXPECT_GT(d.normal.z(), 0.99);
}

TEST(DistanceTest, MeshBoxMatchesPrimitiveBox) {
  const Eigen::Vector3d size(0.3, 0.2, 0.1);
  const Shape mesh = MeshShape(std::make_shared<MeshData>(MakeBox(size)));
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    Eigen::Isometry3d sphere = randomPose(rng, 0.6);
    if (sphereBoxReference(0.05, sphere.translation(), size, Eigen::Isometry3d::Identity()) < 0.01) continue;
    const DistanceResult a = computeDistance(SphereShape(0.05), sphere, mesh, Eigen::Isometry3d::Identity());
    const DistanceResult b =
        computeDistance(SphereShape(0.05), sphere, BoxShape(size), Eigen::Isometry3d::Identity());
    EXPECT_NEAR(a.distance, b.distance, 1e-6);
    EXPECT_LT((a.point_b - b.point_b).norm(), 1e-4);
    EXPECT_LT((a.point_a - b.point_a).norm(), 1e-4);
    // shape-vs-mesh order gives the same answer with roles swapped
    const DistanceResult c = computeDistance(mesh, Eigen::Isometry3d::Identity(), SphereShape(0.05), sphere);
    EXPECT_NEAR(c.distance, b.distance, 1e-6);
    EXPECT_LT((c.point_a - b.point_b).norm(), 1e-4);
    EXPECT_NEAR(c.normal.dot(-b.normal), 1.0, 1e-4);
  }
}

TEST(DistanceTest, CylinderSphereAxisGap) {
  Eigen::Isometry3d sphere = Eigen::Isometry3d::Identity();
  sphere.translation() = Eigen::Vector3d(0.3, 0, 0.05);
  const DistanceResult d =
      computeDistance(SphereShape(0.05), sphere, CylinderShape(0.1, 0.4), Eigen::Isometry3d::Identity());
  EXPECT_NEAR(d.distance, 0.15, 1e-6);
  EXPECT_NEAR(d.normal.x(), 1.0, 1e-6);
}

TEST(DistanceQueryTest, ClosestAmongArmCapsules) {
  DistanceQuery query;
  const int pad = query.add("pad", BoxShape(Eigen::Vector3d(0.1, 0.05, 0.01)));
  Eigen::Isometry3d upper = Eigen::Isometry3d::Identity(), fore = Eigen::Isometry3d::Identity();
  upper.translation() = Eigen::Vector3d(0, 0, -0.3);
  fore.translation() = Eigen::Vector3d(0.5, 0, -0.2);
  const int a = query.add("upper_arm", CapsuleShape(0.043, 0.279), upper);
  const int b = query.add("forearm", CapsuleShape(0.033, 0.257), fore);
  EXPECT_EQ(query.id("forearm"), b);
  EXPECT_EQ(query.id("nope"), -1);
  EXPECT_THROW(query.add("pad", SphereShape(1)), std::invalid_argument);

  ClosestResult c = query.closest(pad, {a, b});
  EXPECT_EQ(c.which, a);
  // capsule top at z = -0.3 + 0.1395 + 0.043, pad bottom at -0.005
  EXPECT_NEAR(c.result.distance, -0.005 - (-0.3 + 0.1395 + 0.043), 1e-6);
  EXPECT_NEAR(c.result.normal.z(), 1.0, 1e-6);  // from the capsule up to the pad
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.translation() = Eigen::Vector3d(0.5, 0, 0.1);
  query.setPose(pad, moved);
  c = query.closest(pad, {a, b});
  EXPECT_EQ(c.which, b);
  EXPECT_NEAR(c.result.distance, 0.1 - 0.005 - (-0.2 + 0.1285 + 0.033), 1e-6);
  EXPECT_EQ(query.closest(pad, {}).which, -1);
}

// closest() tries the candidates by the gap between bounding spheres and
// stops once that gap exceeds the best distance found: the same winner and
// the same result as asking every candidate in the listed order (the
// independent reference here), ties to the first listed, and fewer queries.
TEST(DistanceQueryTest, ClosestIsTheNearestOfEveryCandidateWithFewerQueries) {
  auto mesh = std::make_shared<MeshData>();
  mesh->positions = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}, {0, 0, 0.1f}};
  mesh->indices = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  const std::vector<Shape> kinds = {SphereShape(0.05), BoxShape(Eigen::Vector3d(0.1, 0.05, 0.02)),
                                    CapsuleShape(0.03, 0.2), CylinderShape(0.04, 0.15), MeshShape(mesh)};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // within 0.35 m of the origin: the tool often overlaps several parts at once
  // (signed distances < 0), and is often clear of all
  auto random_pose = [&] {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    t.translation() = 0.35 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    return t;
  };
  DistanceQuery q;
  const int tool = q.add("tool", BoxShape(Eigen::Vector3d(0.09, 0.04, 0.005)));
  std::vector<int> parts;
  for (int i = 0; i < 30; ++i) parts.push_back(q.add("p" + std::to_string(i), kinds[size_t(i) % kinds.size()], random_pose()));
  // a tie: two spheres at one place away from the rest, the later-added one listed first
  Eigen::Isometry3d twin = random_pose();
  twin.translation() = Eigen::Vector3d(2, 2, 2);
  const int t1 = q.add("twin1", SphereShape(0.05), twin), t2 = q.add("twin2", SphereShape(0.05), twin);
  parts.push_back(t2);
  parts.push_back(t1);
  long asked = 0, plain = 0;
  int overlaps = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::Isometry3d pose = random_pose();
    if (trial % 10 == 0) pose.translation() = twin.translation() + Eigen::Vector3d(0.2, 0, 0);  // the twins nearest
    q.setPose(tool, pose);
    int which = -1;
    DistanceResult best;
    for (int c : parts) {
      const DistanceResult r = q.distance(tool, c);
      if (which < 0 || r.distance < best.distance) {
        which = c;
        best = r;
      }
    }
    plain += long(parts.size());
    overlaps += best.distance < 0.0;
    const long before = q.queriesRun();
    const ClosestResult c = q.closest(tool, parts);
    asked += q.queriesRun() - before;
    ASSERT_EQ(c.which, which) << trial;
    EXPECT_EQ(c.result.distance, best.distance) << trial;
    EXPECT_EQ(c.result.point_a, best.point_a) << trial;
    EXPECT_EQ(c.result.normal, best.normal) << trial;
    if (trial % 10 == 0) {
      EXPECT_EQ(c.which, t2) << "the first listed of the tie";
    }
  }
  EXPECT_GT(overlaps, 30);
  EXPECT_LT(asked, plain / 2) << asked << " queries against " << plain;
}

}  // namespace
}  // namespace tb
