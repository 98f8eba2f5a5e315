#include "engine/scene/scene_runtime.h"

#include <cstdio>
#include <limits>

#include "engine/core/error.h"
#include "engine/model/mesh_loader.h"

namespace tb {

int MeshForGeometry(MeshLibrary& lib, const Geometry& g) {
  char key[512];
  switch (g.type) {
    case GeometryType::kBox:
      std::snprintf(key, sizeof key, "box:%.6g:%.6g:%.6g", g.size.x(), g.size.y(), g.size.z());
      break;
    case GeometryType::kSphere:
      std::snprintf(key, sizeof key, "sphere:%.6g", g.size.x());
      break;
    case GeometryType::kCylinder:
      std::snprintf(key, sizeof key, "cylinder:%.6g:%.6g", g.size.x(), g.size.y());
      break;
    case GeometryType::kCapsule:
      std::snprintf(key, sizeof key, "capsule:%.6g:%.6g", g.size.x(), g.size.y());
      break;
    case GeometryType::kMesh:
      std::snprintf(key, sizeof key, "mesh:%s", g.mesh_path.c_str());
      break;
  }
  int id = lib.find(key);
  if (id >= 0) return id;
  switch (g.type) {
    case GeometryType::kBox: return lib.add(MakeBox(g.size), key);
    case GeometryType::kSphere: return lib.add(MakeSphere(g.size.x()), key);
    case GeometryType::kCylinder: return lib.add(MakeCylinder(g.size.x(), g.size.y()), key);
    case GeometryType::kCapsule: return lib.add(MakeCapsule(g.size.x(), g.size.y()), key);
    case GeometryType::kMesh: return lib.add(LoadMesh(g.mesh_path, Eigen::Vector3d::Ones()), key);
  }
  return -1;
}

namespace {
Eigen::Matrix4f ModelMatrix(const Eigen::Isometry3d& pose, const Geometry& g) {
  Eigen::Matrix4d m = pose.matrix();
  if (g.type == GeometryType::kMesh) m = m * Eigen::Vector4d(g.mesh_scale.x(), g.mesh_scale.y(), g.mesh_scale.z(), 1).asDiagonal();
  return m.cast<float>();
}
}  // namespace

SceneRuntime::SceneRuntime(SceneDesc desc) : desc_(std::move(desc)) {
  for (const ObjectDesc& o : desc_.objects) {
    int mesh = MeshForGeometry(meshes_, o.geometry);
    int pick = addPickable(o.name, "object");
    static_items_.push_back({mesh, ModelMatrix(o.pose, o.geometry), o.geometry.rgba, pick});
  }
  if (desc_.person.present) {
    person_ = MakePerson(desc_.person);
    for (const PersonPart& p : person_.parts) {
      int mesh = MeshForGeometry(meshes_, p.geometry);
      int pick = addPickable(PersonBodyName(p.name), kPersonGroup);
      static_items_.push_back({mesh, ModelMatrix(p.geometry.origin, p.geometry), p.geometry.rgba, pick});
    }
  }
}

void SceneRuntime::appendStatic(DrawList& out) const {
  for (const StaticItem& s : static_items_) {
    DrawItem it;
    it.mesh = s.mesh;
    it.model = s.model;
    it.color = s.color;
    it.pick_id = s.pick_id;
    out.items.push_back(it);
  }
}

int SceneRuntime::addPickable(const std::string& name, const std::string& kind) {
  pickables_.push_back({name, kind});
  return int(pickables_.size()) - 1;
}

const Pickable* SceneRuntime::pickable(int id) const {
  if (id < 0 || id >= int(pickables_.size())) return nullptr;
  return &pickables_[size_t(id)];
}

void SceneRuntime::bounds(const DrawList& list, Eigen::Vector3d* center, double* radius) const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max()), hi = -lo;
  bool any = false;
  for (const DrawItem& it : list.items) {
    if (it.mesh < 0) continue;
    Eigen::Matrix4d m = it.model.cast<double>();
    Eigen::Vector3d c = (m * meshes_.boundCenter(it.mesh).cast<double>().homogeneous()).head<3>();
    double scale = std::max({m.block<3, 1>(0, 0).norm(), m.block<3, 1>(0, 1).norm(), m.block<3, 1>(0, 2).norm()});
    double r = meshes_.boundRadius(it.mesh) * scale;
    lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(r));
    hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(r));
    any = true;
  }
  if (!any) {
    *center = Eigen::Vector3d(0, 0, 0.5);
    *radius = 1.0;
    return;
  }
  *center = (lo + hi) / 2;
  *radius = std::max(0.1, (hi - lo).norm() / 2);
}

}  // namespace tb
