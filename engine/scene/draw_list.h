// What the renderer draws, as plain data: mesh instances with pose and
// colour, lines (springs, force arrows, paths) and points. The engine fills it
// each frame; the UI never sees physics bodies.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>

#include "engine/core/mesh.h"

namespace tb {

// Meshes shared by draw items, each with a bounding sphere for fast picking.
// Ids are stable; `generation()` changes when meshes are added so a renderer
// knows what to upload.
class MeshLibrary {
 public:
  int add(MeshData mesh, const std::string& key = "");
  int find(const std::string& key) const;  // -1 when absent
  const MeshData& mesh(int id) const { return meshes_[size_t(id)]; }
  const Eigen::Vector3f& boundCenter(int id) const { return centers_[size_t(id)]; }
  float boundRadius(int id) const { return radii_[size_t(id)]; }
  int size() const { return int(meshes_.size()); }
  uint64_t generation() const { return generation_; }

 private:
  std::vector<MeshData> meshes_;
  std::vector<Eigen::Vector3f> centers_;
  std::vector<float> radii_;
  std::unordered_map<std::string, int> by_key_;
  uint64_t generation_ = 0;
};

struct DrawItem {
  int mesh = -1;
  Eigen::Matrix4f model = Eigen::Matrix4f::Identity();  // includes any scale
  Eigen::Vector4f color{0.7f, 0.7f, 0.7f, 1.0f};
  int pick_id = -1;         // -1: not pickable
  bool highlight = false;   // drawn brighter (hovered or grabbed)
};

struct DrawLine {
  Eigen::Vector3f a, b;
  Eigen::Vector4f color{1, 1, 0, 1};
};

struct DrawList {
  std::vector<DrawItem> items;
  std::vector<DrawLine> lines;       // drawn on top of the scene, width ~2 px
  std::vector<DrawLine> overlay_lines;  // drawn without depth test
  void clear() {
    items.clear();
    lines.clear();
    overlay_lines.clear();
  }
};

struct PickHit {
  int pick_id = -1;  // -1: nothing hit
  int item = -1;     // index into DrawList::items
  double distance = 0;  // along the ray, m
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // world
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // world, facing the ray
};

// Nearest pickable item hit by the ray (exact ray-triangle tests).
PickHit PickRay(const DrawList& list, const MeshLibrary& meshes, const Eigen::Vector3d& origin,
                const Eigen::Vector3d& direction);

}  // namespace tb
