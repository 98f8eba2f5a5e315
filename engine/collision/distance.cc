#include "engine/collision/distance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>

namespace tb {
namespace {

// GJK convergence tolerance (m) for pairs without a closed form; FCL's
// default 1e-6 leaves ~1e-5 m errors on curved shapes.
constexpr double kGjkTolerance = 1e-9;

// What FCL is asked about for a shape when the other side is a mesh.
Shape meshSafe(const Shape& s) {
  return s.type == ShapeType::kSphere ? CapsuleShape(s.size.x(), 0.0) : s;
}

std::shared_ptr<fcl::CollisionGeometryd> makeFclGeometry(const Shape& s) {
  switch (s.type) {
    case ShapeType::kSphere:
      return std::make_shared<fcl::Sphered>(s.size.x());
    case ShapeType::kBox:
      return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case ShapeType::kCapsule:
      return std::make_shared<fcl::Capsuled>(s.size.x(), s.size.y());
    case ShapeType::kCylinder:
      return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
    case ShapeType::kMesh: {
      if (!s.mesh || s.mesh->indices.size() < 3)
        throw std::invalid_argument("tb::Shape: mesh shape without triangles");
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> points;
      points.reserve(s.mesh->positions.size());
      for (const auto& p : s.mesh->positions) points.push_back(p.cast<double>());
      std::vector<fcl::Triangle> tris;
      tris.reserve(s.mesh->triangleCount());
      for (size_t t = 0; t + 2 < s.mesh->indices.size(); t += 3)
        tris.emplace_back(s.mesh->indices[t], s.mesh->indices[t + 1], s.mesh->indices[t + 2]);
      model->beginModel(static_cast<int>(tris.size()), static_cast<int>(points.size()));
      model->addSubModel(points, tris);
      model->endModel();
      model->computeLocalAABB();
      return model;
    }
  }
  throw std::invalid_argument("tb::Shape: unknown shape type");
}

// Unit vector from b towards a given the two witness points, falling back to
// the centre-to-centre direction when the points coincide (exact touching,
// or the mesh penetration case where FCL returns one contact point).
Eigen::Vector3d normalFromPoints(const DistanceResult& r, const Eigen::Vector3d& centre_a,
                                 const Eigen::Vector3d& centre_b) {
  Eigen::Vector3d d = r.distance > 0.0 ? Eigen::Vector3d(r.point_a - r.point_b)
                                       : Eigen::Vector3d(r.point_b - r.point_a);
  const double n = d.norm();
  if (n > 1e-12 && std::isfinite(n)) return d / n;
  d = centre_a - centre_b;
  const double m = d.norm();
  if (m > 1e-12 && std::isfinite(m)) return d / m;
  return Eigen::Vector3d::UnitZ();
}

// The core query on two prepared FCL objects. FCL's unsigned distance is
// exact for the specialised pairs (sphere-box, sphere-capsule,
// capsule-capsule, ...) but only says "-1" or garbage points when shapes
// overlap, so overlaps get a second query for the penetration depth.
DistanceResult distanceBetween(const fcl::CollisionObjectd& oa, ShapeType ta,
                               const fcl::CollisionObjectd& ob, ShapeType tb_) {
  // FCL 0.7's sphere-triangle path returns witness points in the wrong
  // frames; callers pass a zero-length capsule (same surface) instead, so a
  // sphere never meets a mesh here.
  // FCL swaps shape-vs-mesh into mesh-vs-shape internally without swapping
  // the witness points back, so always put the mesh first ourselves.
  const bool swap = (ta != ShapeType::kMesh && tb_ == ShapeType::kMesh);
  const fcl::CollisionObjectd& o1 = swap ? ob : oa;
  const fcl::CollisionObjectd& o2 = swap ? oa : ob;
  const bool both_capsules = ta == ShapeType::kCapsule && tb_ == ShapeType::kCapsule;

  DistanceResult r;
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.distance_tolerance = kGjkTolerance;
  fcl::DistanceResultd result;
  fcl::distance(&o1, &o2, request, result);
  double dist = result.min_distance;
  Eigen::Vector3d p1 = result.nearest_points[0];
  Eigen::Vector3d p2 = result.nearest_points[1];

  // Capsule-capsule is closed-form in FCL and already signed with correct
  // witness points; every other overlap asks collide() for the deepest
  // contact. (FCL's signed-distance EPA is not used: Debian's build asserts
  // and aborts inside it on some configurations.) Closed forms exist for
  // sphere-sphere/box/capsule/cylinder and box-box; the rest use libccd's MPR.
  if (dist <= 0.0 && !both_capsules) {
    fcl::CollisionRequestd creq(8, true);
    fcl::CollisionResultd cres;
    fcl::collide(&o1, &o2, creq, cres);
    int deepest = -1;
    for (size_t i = 0; i < cres.numContacts(); ++i)
      if (deepest < 0 || cres.getContact(i).penetration_depth >
                             cres.getContact(deepest).penetration_depth)
        deepest = static_cast<int>(i);
    if (deepest >= 0) {
      const auto& c = cres.getContact(deepest);
      dist = -c.penetration_depth;
      // c.normal points from o1 to o2; the deepest point of o1 inside o2
      // lies half the depth along it from the contact point.
      p1 = c.pos + 0.5 * c.penetration_depth * c.normal;
      p2 = c.pos - 0.5 * c.penetration_depth * c.normal;
    } else {
      // distance said overlap, collide disagrees: exactly touching
      dist = 0.0;
      p1 = p2 = 0.5 * (p1 + p2);
    }
  }
  r.distance = dist;
  r.point_a = swap ? p2 : p1;
  r.point_b = swap ? p1 : p2;
  r.normal = normalFromPoints(r, oa.getTranslation(), ob.getTranslation());
  return r;
}

}  // namespace

Shape SphereShape(double radius) {
  Shape s;
  s.type = ShapeType::kSphere;
  s.size = Eigen::Vector3d(radius, 0, 0);
  return s;
}

Shape BoxShape(const Eigen::Vector3d& full_extents) {
  Shape s;
  s.type = ShapeType::kBox;
  s.size = full_extents;
  return s;
}

Shape CapsuleShape(double radius, double length) {
  Shape s;
  s.type = ShapeType::kCapsule;
  s.size = Eigen::Vector3d(radius, length, 0);
  return s;
}

Shape CylinderShape(double radius, double length) {
  Shape s;
  s.type = ShapeType::kCylinder;
  s.size = Eigen::Vector3d(radius, length, 0);
  return s;
}

Shape MeshShape(std::shared_ptr<const MeshData> mesh) {
  Shape s;
  s.type = ShapeType::kMesh;
  s.mesh = std::move(mesh);
  return s;
}

DistanceResult computeDistance(const Shape& a, const Eigen::Isometry3d& pose_a, const Shape& b,
                               const Eigen::Isometry3d& pose_b) {
  const bool a_mesh = a.type == ShapeType::kMesh, b_mesh = b.type == ShapeType::kMesh;
  const Shape sa = b_mesh ? meshSafe(a) : a;
  const Shape sb = a_mesh ? meshSafe(b) : b;
  const fcl::CollisionObjectd oa(makeFclGeometry(sa), pose_a);
  const fcl::CollisionObjectd ob(makeFclGeometry(sb), pose_b);
  return distanceBetween(oa, sa.type, ob, sb.type);
}

struct DistanceQuery::Impl {
  struct Entry {
    std::string name;
    ShapeType type;
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::unique_ptr<fcl::CollisionObjectd> mesh_proxy;  // spheres only, see meshSafe()
    Eigen::Isometry3d pose;
    double radius = 0.0;  // of a sphere about the shape frame's origin holding the shape

    const fcl::CollisionObjectd& against(ShapeType other) const {
      return (other == ShapeType::kMesh && mesh_proxy) ? *mesh_proxy : *object;
    }
    ShapeType typeAgainst(ShapeType other) const {
      return (other == ShapeType::kMesh && mesh_proxy) ? ShapeType::kCapsule : type;
    }
  };
  std::vector<Entry> entries;
  mutable long queries = 0;
};

namespace {

// The radius of a sphere about the shape frame's origin that holds the shape
// (FCL's boxes, capsules and cylinders are centred there, along z).
double BoundingRadius(const Shape& s) {
  switch (s.type) {
    case ShapeType::kSphere: return s.size.x();
    case ShapeType::kBox: return 0.5 * s.size.norm();
    case ShapeType::kCapsule: return s.size.x() + 0.5 * s.size.y();
    case ShapeType::kCylinder: return std::hypot(s.size.x(), 0.5 * s.size.y());
    case ShapeType::kMesh: {
      double r = 0.0;
      for (const auto& p : s.mesh->positions) r = std::max(r, static_cast<double>(p.cast<double>().norm()));
      return r;
    }
  }
  return INFINITY;
}

}  // namespace

DistanceQuery::DistanceQuery() : impl_(std::make_unique<Impl>()) {}
DistanceQuery::~DistanceQuery() = default;
DistanceQuery::DistanceQuery(DistanceQuery&&) noexcept = default;
DistanceQuery& DistanceQuery::operator=(DistanceQuery&&) noexcept = default;

int DistanceQuery::add(const std::string& name, const Shape& shape, const Eigen::Isometry3d& pose) {
  if (id(name) >= 0) throw std::invalid_argument("DistanceQuery: duplicate shape name '" + name + "'");
  Impl::Entry e;
  e.name = name;
  e.type = shape.type;
  e.object = std::make_unique<fcl::CollisionObjectd>(makeFclGeometry(shape), pose);
  if (shape.type == ShapeType::kSphere)
    e.mesh_proxy = std::make_unique<fcl::CollisionObjectd>(makeFclGeometry(meshSafe(shape)), pose);
  e.pose = pose;
  e.radius = BoundingRadius(shape);
  impl_->entries.push_back(std::move(e));
  return static_cast<int>(impl_->entries.size()) - 1;
}

int DistanceQuery::id(const std::string& name) const {
  for (size_t i = 0; i < impl_->entries.size(); ++i)
    if (impl_->entries[i].name == name) return static_cast<int>(i);
  return -1;
}

const std::string& DistanceQuery::name(int id) const { return impl_->entries.at(id).name; }
int DistanceQuery::size() const { return static_cast<int>(impl_->entries.size()); }

void DistanceQuery::setPose(int id, const Eigen::Isometry3d& pose) {
  Impl::Entry& e = impl_->entries.at(id);
  e.pose = pose;
  e.object->setTransform(pose);
  if (e.mesh_proxy) e.mesh_proxy->setTransform(pose);
}

const Eigen::Isometry3d& DistanceQuery::pose(int id) const { return impl_->entries.at(id).pose; }

DistanceResult DistanceQuery::distance(int id_a, int id_b) const {
  const Impl::Entry& a = impl_->entries.at(id_a);
  const Impl::Entry& b = impl_->entries.at(id_b);
  ++impl_->queries;
  return distanceBetween(a.against(b.type), a.typeAgainst(b.type), b.against(a.type),
                         b.typeAgainst(a.type));
}

ClosestResult DistanceQuery::closest(int id_a, const std::vector<int>& candidates) const {
  ClosestResult best;
  const auto every_one = [&] {  // in the listed order
    for (int c : candidates) {
      const DistanceResult r = distance(id_a, c);
      if (best.which < 0 || r.distance < best.result.distance) {
        best.which = c;
        best.result = r;
      }
    }
    return best;
  };
  constexpr size_t kMaxSorted = 64;
  if (candidates.size() > kMaxSorted) return every_one();
  // Branch and bound: a candidate's signed distance is never below the gap
  // between the two bounding spheres (separated spheres: the shapes are at
  // least that far apart; overlapping ones: moving them apart by -gap
  // separates the shapes, so the depth is at most -gap), so the candidates are
  // tried by that gap, and once it exceeds the best distance found the rest
  // cannot win. The winner is the
  // one the plain loop picks (the smallest distance, ties to the first
  // listed), with the same result.
  const Impl::Entry& a = impl_->entries.at(id_a);
  std::array<std::pair<double, size_t>, kMaxSorted> order;
  const size_t n = candidates.size();
  for (size_t i = 0; i < n; ++i) {
    const Impl::Entry& c = impl_->entries.at(candidates[i]);
    const double gap = (a.pose.translation() - c.pose.translation()).norm() - a.radius - c.radius;
    if (std::isnan(gap)) return every_one();  // a non-finite pose: no bound
    order[i] = {gap, i};
  }
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n));
  size_t best_at = 0;
  for (size_t k = 0; k < n; ++k) {
    if (best.which >= 0 && order[k].first > best.result.distance) break;
    const size_t i = order[k].second;
    const DistanceResult r = distance(id_a, candidates[i]);
    if (best.which < 0 || r.distance < best.result.distance || (r.distance == best.result.distance && i < best_at)) {
      best.which = candidates[i];
      best.result = r;
      best_at = i;
    }
  }
  return best;
}

long DistanceQuery::queriesRun() const { return impl_->queries; }

}  // namespace tb
