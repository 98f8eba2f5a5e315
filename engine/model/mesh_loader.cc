#include "engine/model/mesh_loader.h"

#include <cctype>
#include <filesystem>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "engine/core/error.h"

namespace tb {
namespace {

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return out;
}

void AppendNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent,
                const Eigen::Vector3d& scale, MeshData& out, bool* bad_vertex) {
  const Eigen::Matrix4d world = parent * ToEigen(node.mTransformation);
  Eigen::Matrix4d scaled = Eigen::Matrix4d::Identity();
  scaled.topLeftCorner<3, 3>() = scale.asDiagonal();
  const Eigen::Matrix4d t = scaled * world;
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
      const Eigen::Vector4d hp = t * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
      if (!hp.allFinite() || hp.head<3>().cwiseAbs().maxCoeff() > 1e6) {
        *bad_vertex = true;  // reported by LoadMesh with the file
        return;
      }
      out.positions.emplace_back(hp.head<3>().cast<float>());
      Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
      if (mesh.mNormals != nullptr) {
        const aiVector3D& an = mesh.mNormals[v];
        n = normal_matrix * Eigen::Vector3d(an.x, an.y, an.z);
        if (n.norm() > 1e-12) n.normalize();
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
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    AppendNode(scene, *node.mChildren[c], world, scale, out, bad_vertex);
}

}  // namespace

MeshData LoadMesh(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    ThrowUserError(path, "mesh", "file not found");
  if (!scale.allFinite() || (scale.array() == 0.0).any())
    ThrowUserError(path, "mesh", "scale must be finite and non-zero");
  Assimp::Importer importer;
  // we bake transforms ourselves; points and lines are of no use to us
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_GenSmoothNormals | aiProcess_JoinIdenticalVertices |
                aiProcess_SortByPType | aiProcess_FindDegenerates | aiProcess_ValidateDataStructure);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    std::string why = importer.GetErrorString();
    for (char& ch : why)
      if (ch == '\n' || ch == '\r') ch = ' ';
    ThrowUserError(path, "mesh",
                   "cannot read (" + (why.empty() ? std::string("unknown format") : why) +
                       "); use STL, OBJ or DAE");
  }
  // assimp turns every Collada file Y-up (a Z_UP file gets rotated z -> y).
  // URDF meshes are z-up, so undo that with +90 deg about x: a Z_UP file comes
  // back as authored and a Y_UP file ends with its up axis along z, as in ROS.
  Eigen::Matrix4d root = Eigen::Matrix4d::Identity();
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".dae") root.topLeftCorner<3, 3>() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  MeshData out;
  bool bad_vertex = false;
  AppendNode(*scene, *scene->mRootNode, root, scale, out, &bad_vertex);
  if (bad_vertex)
    ThrowUserError(path, "mesh", "has a vertex that is not finite or lies beyond 1e6 m; fix or re-export the mesh");
  if (out.indices.empty()) ThrowUserError(path, "mesh", "contains no triangles");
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
