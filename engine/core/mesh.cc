#include "engine/core/mesh.h"

#include <cmath>

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

void AddQuad(MeshData& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
             const Eigen::Vector3f& c, const Eigen::Vector3f& d, const Eigen::Vector3f& n) {
  uint32_t base = static_cast<uint32_t>(m.positions.size());
  for (const auto& p : {a, b, c, d}) {
    m.positions.push_back(p);
    m.normals.push_back(n);
  }
  m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// Surface of revolution around z: rings of (radius, z, normal_r, normal_z).
struct Ring {
  double r, z, nr, nz;
};

void AddRevolution(MeshData& m, const std::vector<Ring>& rings, int slices) {
  uint32_t base = static_cast<uint32_t>(m.positions.size());
  for (const Ring& ring : rings) {
    for (int s = 0; s <= slices; ++s) {
      double a = 2.0 * kPi * s / slices;
      double c = std::cos(a), sn = std::sin(a);
      m.positions.emplace_back(float(ring.r * c), float(ring.r * sn), float(ring.z));
      Eigen::Vector3f n(float(ring.nr * c), float(ring.nr * sn), float(ring.nz));
      m.normals.push_back(n.normalized());
    }
  }
  uint32_t stride = static_cast<uint32_t>(slices + 1);
  for (size_t i = 0; i + 1 < rings.size(); ++i) {
    for (int s = 0; s < slices; ++s) {
      uint32_t a = base + uint32_t(i) * stride + uint32_t(s);
      uint32_t b = a + stride;
      // rings go from bottom (low z) to top, so (a, a+1, b+1) faces outwards
      m.indices.insert(m.indices.end(), {a, a + 1, b + 1, a, b + 1, b});
    }
  }
}

}  // namespace

MeshData MakeBox(const Eigen::Vector3d& size) {
  MeshData m;
  Eigen::Vector3f h = (size * 0.5).cast<float>();
  float x = h.x(), y = h.y(), z = h.z();
  using V = Eigen::Vector3f;
  AddQuad(m, V(x, -y, -z), V(x, y, -z), V(x, y, z), V(x, -y, z), V(1, 0, 0));
  AddQuad(m, V(-x, y, -z), V(-x, -y, -z), V(-x, -y, z), V(-x, y, z), V(-1, 0, 0));
  AddQuad(m, V(x, y, -z), V(-x, y, -z), V(-x, y, z), V(x, y, z), V(0, 1, 0));
  AddQuad(m, V(-x, -y, -z), V(x, -y, -z), V(x, -y, z), V(-x, -y, z), V(0, -1, 0));
  AddQuad(m, V(-x, -y, z), V(x, -y, z), V(x, y, z), V(-x, y, z), V(0, 0, 1));
  AddQuad(m, V(-x, y, -z), V(x, y, -z), V(x, -y, -z), V(-x, -y, -z), V(0, 0, -1));
  return m;
}

MeshData MakeSphere(double radius, int slices, int stacks) {
  MeshData m;
  std::vector<Ring> rings;
  for (int i = 0; i <= stacks; ++i) {
    double phi = -kPi / 2 + kPi * i / stacks;
    rings.push_back({radius * std::cos(phi), radius * std::sin(phi), std::cos(phi), std::sin(phi)});
  }
  AddRevolution(m, rings, slices);
  return m;
}

MeshData MakeCylinder(double radius, double length, int slices) {
  MeshData m;
  double h = length / 2;
  AddRevolution(m, {{radius, -h, 1, 0}, {radius, h, 1, 0}}, slices);
  // caps
  AddRevolution(m, {{0, -h, 0, -1}, {radius, -h, 0, -1}}, slices);
  AddRevolution(m, {{radius, h, 0, 1}, {0, h, 0, 1}}, slices);
  return m;
}

MeshData MakeCapsule(double radius, double length, int slices, int stacks) {
  MeshData m;
  double h = length / 2;
  std::vector<Ring> rings;
  for (int i = 0; i <= stacks; ++i) {  // bottom hemisphere
    double phi = -kPi / 2 + (kPi / 2) * i / stacks;
    rings.push_back({radius * std::cos(phi), -h + radius * std::sin(phi), std::cos(phi), std::sin(phi)});
  }
  for (int i = 0; i <= stacks; ++i) {  // top hemisphere
    double phi = (kPi / 2) * i / stacks;
    rings.push_back({radius * std::cos(phi), h + radius * std::sin(phi), std::cos(phi), std::sin(phi)});
  }
  AddRevolution(m, rings, slices);
  return m;
}

MeshData MakePlane(double half_extent) {
  MeshData m;
  float e = float(half_extent);
  using V = Eigen::Vector3f;
  AddQuad(m, V(-e, -e, 0), V(e, -e, 0), V(e, e, 0), V(-e, e, 0), V(0, 0, 1));
  return m;
}

}  // namespace tb
