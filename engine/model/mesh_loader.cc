#include "engine/model/mesh_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <filesystem>
#include <vector>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/module_loader.h"
#include "engine/model/assimp_reader.h"
#include "engine/model/collada.h"
#include "engine/model/stl_obj.h"

namespace tb {
namespace {

// Formats other than STL, OBJ and Collada, as assimp reads them: in the
// module libtb_model_assimp.so (assimp_module.cc), loaded on the first such
// mesh, so a process that reads none starts without assimp (about 5 ms).
MeshData ReadWithAssimp(const std::string& path) {
  const auto read = reinterpret_cast<AssimpReadFunction>(ModuleSymbolOnce(
      "libtb_model_assimp.so", "TB_MODEL_ASSIMP_MODULE", TB_MODEL_ASSIMP_MODULE, kAssimpReadSymbol, "mesh"));
  MeshData out;
  char why[512] = "";
  if (read(path.c_str(), &out, why, static_cast<int>(sizeof why)) != 0)
    ThrowUserError(path, "mesh",
                   "cannot read (" + (why[0] == '\0' ? std::string("unknown format") : std::string(why)) +
                       "); use STL, OBJ or DAE");
  return out;
}

// Multiplies a mesh by the URDF <mesh scale> (its normals by the inverse, the
// winding turned when the scale mirrors), refuses vertices that are not finite
// or lie beyond 1e6 m, and normalises the normals.
void ApplyScale(const std::string& path, MeshData& m, const Eigen::Vector3d& scale) {
  const Eigen::Vector3f s = scale.cast<float>(), inv = scale.cwiseInverse().cast<float>();
  for (Eigen::Vector3f& p : m.positions) {
    p = p.cwiseProduct(s);
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1e6f)
      ThrowUserError(path, "mesh", "has a vertex that is not finite or lies beyond 1e6 m; fix or re-export the mesh");
  }
  for (Eigen::Vector3f& n : m.normals) {
    n = n.cwiseProduct(inv);
    const float len = n.norm();
    // a file's NaN or zero normal: taken from the faces by RepairNormals
    n = std::isfinite(len) && len > 1e-12f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::Constant(std::nanf(""));
  }
  if (scale.prod() < 0.0)
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
}

// Replaces each non-finite normal by the area-weighted normal of the triangles
// around its vertex (+z when they have no area), so the renderer never gets NaN.
void RepairNormals(MeshData& m) {
  std::vector<Eigen::Vector3f> sum;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    if (m.normals[a].allFinite() && m.normals[b].allFinite() && m.normals[c].allFinite()) continue;
    if (sum.empty()) sum.assign(m.positions.size(), Eigen::Vector3f::Zero());
    const Eigen::Vector3f n = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    for (uint32_t v : {a, b, c}) sum[v] += n;
  }
  for (size_t v = 0; v < m.normals.size(); ++v) {
    if (m.normals[v].allFinite()) continue;
    const float len = sum.empty() ? 0.0f : sum[v].norm();
    m.normals[v] = len > 1e-20f && std::isfinite(len) ? Eigen::Vector3f(sum[v] / len) : Eigen::Vector3f::UnitZ();
  }
}

}  // namespace

MeshData LoadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (!IsFile(path)) ThrowUserError(path, "mesh", "file not found");
  if (!scale.allFinite() || (scale.array() == 0.0).any())
    ThrowUserError(path, "mesh", "scale must be finite and non-zero");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  // the formats URDF meshes come in are read by our own readers (stl_obj.h,
  // collada.h), which check every value; the rest by assimp
  MeshData out = ext == ".stl"   ? ReadStl(path, ReadFile(path))
                 : ext == ".obj" ? ReadObj(path, ReadFile(path))
                 : ext == ".dae" ? ReadCollada(path, ReadFile(path))
                                 : ReadWithAssimp(path);
  if (out.indices.empty()) ThrowUserError(path, "mesh", "contains no triangles");
  ApplyScale(path, out, scale);
  RepairNormals(out);
  return out;
}

std::shared_ptr<const MeshData> MeshCache::get(const std::string& path,
                                               const Eigen::Vector3d& scale) {
  const Key key{path, scale.x(), scale.y(), scale.z()};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = meshes_.find(key);
    if (it != meshes_.end()) return it->second;
  }
  // load outside the lock so one slow file does not block other lookups
  auto mesh = std::make_shared<const MeshData>(LoadMesh(path, scale));
  std::lock_guard<std::mutex> lock(mutex_);
  return meshes_.emplace(key, std::move(mesh)).first->second;
}

size_t MeshCache::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return meshes_.size();
}

void MeshCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  meshes_.clear();
}

}  // namespace tb
