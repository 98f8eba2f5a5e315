// Triangle meshes as plain data (what the renderer uploads and the physics
// turns into trimeshes), plus generators for the primitive shapes.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

namespace tb {

// Indexed triangle mesh with per-vertex normals, in metres.
struct MeshData {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;
  std::vector<uint32_t> indices;  // 3 per triangle, counter-clockwise outside

  size_t triangleCount() const { return indices.size() / 3; }
};

// Axis-aligned box centred at the origin with full extents `size`.
MeshData MakeBox(const Eigen::Vector3d& size);
// Sphere centred at the origin.
MeshData MakeSphere(double radius, int slices = 32, int stacks = 16);
// Cylinder along z centred at the origin, `length` between the caps.
MeshData MakeCylinder(double radius, double length, int slices = 32);
// Capsule along z centred at the origin: `length` is the cylinder part, the
// hemispherical caps add `radius` on each end.
MeshData MakeCapsule(double radius, double length, int slices = 32, int stacks = 8);
// Square in the xy-plane, normal +z.
MeshData MakePlane(double half_extent);

}  // namespace tb
