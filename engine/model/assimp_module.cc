// The assimp module (libtb_model_assimp.so): meshes in the formats our own
// readers do not cover (PLY, 3DS, FBX, ...). The only file that includes
// assimp; loaded by mesh_loader.cc on the first such mesh (assimp_reader.h).
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "engine/model/assimp_reader.h"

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

}  // namespace
}  // namespace tb

extern "C" __attribute__((visibility("default"))) int tb_model_assimp_read_v1(const char* path, tb::MeshData* out,
                                                                             char* why, int why_size) {
  auto say = [&](std::string text) {
    for (char& ch : text)
      if (ch == '\n' || ch == '\r') ch = ' ';
    if (why_size > 0) std::snprintf(why, static_cast<size_t>(why_size), "%s", text.c_str());
  };
  if (why_size > 0) why[0] = '\0';
  try {
    Assimp::Importer importer;
    // we bake transforms ourselves; points and lines are of no use to us
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const aiScene* scene = importer.ReadFile(
        path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType |
                  aiProcess_FindDegenerates | aiProcess_ValidateDataStructure);
    if (scene == nullptr || scene->mRootNode == nullptr) {
      say(importer.GetErrorString());
      return 1;
    }
    *out = tb::MeshData();
    tb::AppendNode(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), *out);
    return 0;
  } catch (const std::exception& e) {  // nothing crosses the C boundary
    say(e.what());
    return 1;
  }
}
