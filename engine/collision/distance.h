// Distance and closest points between convex primitives (and triangle meshes),
// answered by FCL: the tool pad to each arm capsule, proximity to avoid zones.
// FCL types stay inside distance.cc; this header speaks Eigen only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/core/mesh.h"

namespace tb {

enum class ShapeType { kSphere, kBox, kCapsule, kCylinder, kMesh };

// A collision shape in its own frame, with the same size convention as
// tb::Geometry: sphere (radius, 0, 0); box full extents (x, y, z); capsule and
// cylinder (radius, length, 0) along local z, capsule length excluding the
// hemispherical caps. Metres. Meshes are shared, never copied per query.
struct Shape {
  ShapeType type = ShapeType::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::shared_ptr<const MeshData> mesh;  // kMesh only, in the shape frame
};

Shape SphereShape(double radius);
Shape BoxShape(const Eigen::Vector3d& full_extents);
Shape CapsuleShape(double radius, double length);
Shape CylinderShape(double radius, double length);
Shape MeshShape(std::shared_ptr<const MeshData> mesh);

// Result of one distance query between shape a and shape b (world frame).
//  distance > 0: separated by that gap (m); point_a/point_b are the closest
//                points on the two surfaces.
//  distance <= 0: touching or penetrating; -distance is the penetration depth
//                and point_a/point_b are the deepest points of each shape
//                inside the other (as FCL reports them). For meshes in
//                penetration FCL only gives a contact point, so both points
//                coincide there.
// normal: unit vector at point_b pointing from b towards a (the direction to
// move a to increase the distance), in world coordinates.
struct DistanceResult {
  double distance = 0.0;
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

// One-shot query: builds the FCL geometry every call (meshes too), so use a
// DistanceQuery for per-step queries.
DistanceResult computeDistance(const Shape& a, const Eigen::Isometry3d& pose_a,
                               const Shape& b, const Eigen::Isometry3d& pose_b);

// The nearest of several shapes: `which` is the id of the winner (-1 when the
// candidate list was empty).
struct ClosestResult {
  int which = -1;
  DistanceResult result;
};

// A set of named shapes with their FCL objects built once up front; per-step
// callers only move them (setPose) and query, which allocates nothing on our
// side. Ids are dense ints in the order of add().
class DistanceQuery {
 public:
  DistanceQuery();
  ~DistanceQuery();
  DistanceQuery(DistanceQuery&&) noexcept;
  DistanceQuery& operator=(DistanceQuery&&) noexcept;
  DistanceQuery(const DistanceQuery&) = delete;
  DistanceQuery& operator=(const DistanceQuery&) = delete;

  // Adds a shape and returns its id. Names must be unique (throws
  // std::invalid_argument otherwise).
  int add(const std::string& name, const Shape& shape,
          const Eigen::Isometry3d& pose = Eigen::Isometry3d::Identity());
  int id(const std::string& name) const;  // -1 when absent
  const std::string& name(int id) const;
  int size() const;

  void setPose(int id, const Eigen::Isometry3d& pose);
  const Eigen::Isometry3d& pose(int id) const;

  DistanceResult distance(int id_a, int id_b) const;
  // The shape among `candidates` nearest to id_a (ties: the first listed).
  // Queries only the candidates whose bounding spheres are nearer than the
  // best distance found (up to 64 candidates; more: every one).
  ClosestResult closest(int id_a, const std::vector<int>& candidates) const;
  // Narrow-phase queries run so far (distance() and inside closest()).
  long queriesRun() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
