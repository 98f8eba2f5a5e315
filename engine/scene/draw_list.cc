#include "engine/scene/draw_list.h"

#include <limits>

namespace tb {

int MeshLibrary::add(MeshData mesh, const std::string& key) {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = -lo;
  for (const auto& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Vector3f c = mesh.positions.empty() ? Eigen::Vector3f::Zero() : Eigen::Vector3f((lo + hi) / 2);
  float r = 0;
  for (const auto& p : mesh.positions) r = std::max(r, (p - c).norm());
  meshes_.push_back(std::move(mesh));
  centers_.push_back(c);
  radii_.push_back(r);
  int id = int(meshes_.size()) - 1;
  if (!key.empty()) by_key_[key] = id;
  ++generation_;
  return id;
}

int MeshLibrary::find(const std::string& key) const {
  auto it = by_key_.find(key);
  return it == by_key_.end() ? -1 : it->second;
}

PickHit PickRay(const DrawList& list, const MeshLibrary& meshes, const Eigen::Vector3d& origin,
                const Eigen::Vector3d& direction) {
  PickHit best;
  double best_t = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < list.items.size(); ++i) {
    const DrawItem& it = list.items[i];
    if (it.pick_id < 0 || it.mesh < 0) continue;
    Eigen::Matrix4d m = it.model.cast<double>();
    // bounding-sphere rejection in world space (scale from the largest column)
    double scale = std::max({m.block<3, 1>(0, 0).norm(), m.block<3, 1>(0, 1).norm(), m.block<3, 1>(0, 2).norm()});
    Eigen::Vector3d c = (m * meshes.boundCenter(it.mesh).cast<double>().homogeneous()).head<3>();
    double r = meshes.boundRadius(it.mesh) * scale;
    Eigen::Vector3d oc = c - origin;
    double tc = oc.dot(direction);
    if (oc.squaredNorm() - tc * tc > r * r) continue;
    if (tc + r < 0) continue;
    const MeshData& mesh = meshes.mesh(it.mesh);
    Eigen::Matrix3d lin = m.block<3, 3>(0, 0);
    Eigen::Vector3d tr = m.block<3, 1>(0, 3);
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      Eigen::Vector3d a = lin * mesh.positions[mesh.indices[t]].cast<double>() + tr;
      Eigen::Vector3d b = lin * mesh.positions[mesh.indices[t + 1]].cast<double>() + tr;
      Eigen::Vector3d cc = lin * mesh.positions[mesh.indices[t + 2]].cast<double>() + tr;
      // Moller-Trumbore
      Eigen::Vector3d e1 = b - a, e2 = cc - a;
      Eigen::Vector3d p = direction.cross(e2);
      double det = e1.dot(p);
      if (std::abs(det) < 1e-14) continue;
      double inv = 1.0 / det;
      Eigen::Vector3d s = origin - a;
      double u = s.dot(p) * inv;
      if (u < 0 || u > 1) continue;
      Eigen::Vector3d q = s.cross(e1);
      double v = direction.dot(q) * inv;
      if (v < 0 || u + v > 1) continue;
      double tt = e2.dot(q) * inv;
      if (tt > 1e-9 && tt < best_t) {
        best_t = tt;
        best.pick_id = it.pick_id;
        best.item = int(i);
        best.distance = tt;
        best.point = origin + tt * direction;
        Eigen::Vector3d n = e1.cross(e2).normalized();
        best.normal = n.dot(direction) > 0 ? -n : n;
      }
    }
  }
  return best;
}

}  // namespace tb
