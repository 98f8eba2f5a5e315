#include "engine/core/mesh.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tb {
namespace {

// Volume by the divergence theorem: sum over triangles of a.(b x c)/6.
// Checks both the geometry and that every triangle winds outwards.
double SignedVolume(const MeshData& m) {
  double v = 0;
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    Eigen::Vector3d a = m.positions[m.indices[t]].cast<double>();
    Eigen::Vector3d b = m.positions[m.indices[t + 1]].cast<double>();
    Eigen::Vector3d c = m.positions[m.indices[t + 2]].cast<double>();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

TEST(MeshTest, BoxVolumeIsProductOfExtents) {
  EXPECT_NEAR(SignedVolume(MakeBox({0.1, 0.2, 0.3})), 0.1 * 0.2 * 0.3, 1e-9);
}

TEST(MeshTest, SphereVolumeApproachesClosedForm) {
  double r = 0.5;
  double exact = 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(SignedVolume(MakeSphere(r, 64, 32)), exact, 0.01 * exact);
}

TEST(MeshTest, CapsuleVolumeApproachesClosedForm) {
  double r = 0.043, l = 0.279;
  double exact = M_PI * r * r * l + 4.0 / 3.0 * M_PI * r * r * r;
  EXPECT_NEAR(SignedVolume(MakeCapsule(r, l, 64, 16)), exact, 0.01 * exact);
}

TEST(MeshTest, CylinderVolumeApproachesClosedForm) {
  double exact = M_PI * 0.2 * 0.2 * 0.5;
  EXPECT_NEAR(SignedVolume(MakeCylinder(0.2, 0.5, 64)), exact, 0.01 * exact);
}

TEST(MeshTest, NormalsAreUnit) {
  MeshData m = MakeCapsule(0.1, 0.2);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (auto& n : m.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);
}

}  // namespace
}  // namespace tb
