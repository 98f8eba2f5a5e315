// Loads triangle meshes into tb::MeshData for the renderer and the physics,
// with a cache so each file is read once. STL, OBJ and Collada (.dae), the
// formats of URDF meshes, are read by our own readers, which check every value
// (engine/model/stl_obj.h, collada.h); the other formats assimp reads go
// through assimp.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include <Eigen/Core>

#include "engine/core/mesh.h"

namespace tb {

// Reads `path`, triangulates, shares identical vertices, bakes the node
// hierarchy (including a DAE file's up-axis and unit) into the vertices, then
// multiplies by `scale` (URDF <mesh scale>); normals the file lacks are the
// area-weighted normals of the faces around each vertex.
// Throws UserError "PATH: mesh: WHAT" for a missing, unreadable or empty file.
MeshData LoadMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

// Thread-safe cache of loaded meshes keyed by (path, scale).
class MeshCache {
 public:
  // Loads on first use; the returned mesh is shared and never changes.
  std::shared_ptr<const MeshData> get(const std::string& path,
                                      const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());
  size_t size() const;
  void clear();

 private:
  using Key = std::tuple<std::string, double, double, double>;
  mutable std::mutex mutex_;
  std::map<Key, std::shared_ptr<const MeshData>> meshes_;
};

}  // namespace tb
