// A loaded scene ready to draw and pick: meshes built for every object and
// person part, and the mapping from pick ids back to names. Physics-driven
// state (robots) is layered on by the simulation session.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/scene/draw_list.h"
#include "engine/scene/person.h"
#include "engine/scene/scene.h"

namespace tb {

// Mesh id for a geometry in `lib`, building (or loading) it on first use.
// The returned scale is what the model matrix must apply (mesh scale).
int MeshForGeometry(MeshLibrary& lib, const Geometry& g);

struct Pickable {
  std::string name;   // "bed", "person/right_forearm", "sawyer/right_l3"
  std::string kind;   // "object", "person", "robot"
};

class SceneRuntime {
 public:
  explicit SceneRuntime(SceneDesc desc);

  const SceneDesc& desc() const { return desc_; }
  const PersonBody& person() const { return person_; }
  MeshLibrary& meshes() { return meshes_; }
  const MeshLibrary& meshes() const { return meshes_; }

  // Appends the static objects and the person to `out` (does not clear it).
  void appendStatic(DrawList& out) const;
  // Registers a pickable name and returns its id.
  int addPickable(const std::string& name, const std::string& kind);
  const Pickable* pickable(int id) const;

  // Bounding sphere of everything in the scene (for "frame all").
  void bounds(const DrawList& list, Eigen::Vector3d* center, double* radius) const;

 private:
  struct StaticItem {
    int mesh;
    Eigen::Matrix4f model;
    Eigen::Vector4f color;
    int pick_id;
  };
  SceneDesc desc_;
  PersonBody person_;
  MeshLibrary meshes_;
  std::vector<StaticItem> static_items_;
  std::vector<Pickable> pickables_;
};

}  // namespace tb
