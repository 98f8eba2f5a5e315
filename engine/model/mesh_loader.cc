#include "engine/model/mesh_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <filesystem>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/model/collada.h"
#include "engine/model/stl_obj.h"

namespace tb {
namespace {

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return out;
}

void AppendNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent, MeshData& out) {
  const Eigen::Matrix4d t = parent * ToEigen(node.mTransformation);
  const Eigen::Matrix3d lin = t.topLeftCorner<3, 3>();
  const Eigen::Matrix3d normal_matrix = lin.inverse().transpose();
  // a mirroring transform turns counter-clockwise triangles clockwise
  const bool flip = lin.determinant() < 0.0;

  for (unsigned mi = 0; mi < node.mNumMeshes; ++mi) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[mi]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const uint32_t base = static_cast<uint32_t>(out.positions.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      out.positions.emplace_back((t * Eigen::Vector4d(p.x, p.y, p.z, 1.0)).head<3>().cast<float>());
      Eigen::Vector3d n = Eigen::Vector3d::Constant(std::nan(""));  // from the faces when the file has none
      if (mesh.mNormals != nullptr) {
        const aiVector3D& an = mesh.mNormals[v];
        n = normal_matrix * Eigen::Vector3d(an.x, an.y, an.z);
      }
      out.normals.emplace_back(n.cast<float>());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines after triangulation
      out.indices.push_back(base + face.mIndices[0]);
      out.indices.push_back(base + face.mIndices[flip ? 2 : 1]);
      out.indices.push_back(base + face.mIndices[flip ? 1 : 2]);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) AppendNode(scene, *node.mChildren[c], t, out);
}

// Formats other than STL, OBJ and Collada, as assimp reads them.
MeshData ReadWithAssimp(const std::string& path) {
  Assimp::Importer importer;
  // we bake transforms ourselves; points and lines are of no use to us
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                aiProcess_FindDegenerates | aiProcess_ValidateDataStructure);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string why = importer.GetErrorString();
    for (char& ch : why)
      if (ch == '\n' || ch == '\r') ch = ' ';
    ThrowUserError(path, "mesh",
                   "cannot read (" + (why.empty() ? std::string("unknown format") : why) +
                       "); use STL, OBJ or DAE");
  }
  MeshData out;
  AppendNode(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), out);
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
