// Loads triangle meshes into tb::MeshData for the renderer and the physics,
// with a cache so each file is read once. Collada (.dae) is read by our own
// reader (engine/model/collada.h); STL, OBJ and the other formats assimp
// reads go through assimp, STL and OBJ after a check of every statement.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>

#include <Eigen/Core>

#include "engine/core/mesh.h"

namespace tb {

// Reads `path`, triangulates, generates missing normals, joins identical
// vertices and bakes the node hierarchy (including a DAE file's up-axis and
// unit) into the vertices, then multiplies by `scale` (URDF <mesh scale>).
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
