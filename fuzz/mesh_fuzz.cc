// Mesh files (engine/model/mesh_loader.h) as a URDF <mesh> loads them:
// LoadMesh(path) with unit scale. The first input byte picks the extension
// (.obj or .stl; always .dae in fuzz_mesh_dae), the rest is the file.
// All three are read by our own readers (engine/model/stl_obj.h, collada.h).
// The loaded mesh is also checked here: an index past the vertices, a non-finite
// position or normal, or normals that do not match the positions would reach
// the renderer and the physics, and abort as a finding.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/model/mesh_loader.h"
#include "fuzz/fuzz_util.h"

namespace {

#ifdef TB_MESH_FUZZ_DAE
constexpr const char* kExtensions[] = {".dae"};
#else
constexpr const char* kExtensions[] = {".obj", ".stl"};
#endif
constexpr size_t kKinds = sizeof kExtensions / sizeof kExtensions[0];

void CheckMesh(const tb::MeshData& m) {
  bool ok = !m.indices.empty() && m.indices.size() % 3 == 0 && m.normals.size() == m.positions.size();
  for (uint32_t i : m.indices) ok = ok && i < m.positions.size();
  for (const Eigen::Vector3f& p : m.positions) ok = ok && p.allFinite();
  for (const Eigen::Vector3f& n : m.normals) ok = ok && n.allFinite();
  if (!ok) {
    std::fprintf(stderr, "mesh_fuzz: LoadMesh returned a broken mesh (%zu positions, %zu normals, %zu indices)\n",
                 m.positions.size(), m.normals.size(), m.indices.size());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  // one folder per process (tmpfs when there is one), reused for every input
  static const std::string& dir = tb::fuzz::ScratchFolder("mesh");
  const std::string path = dir + "/mesh" + kExtensions[data[0] % kKinds];
  tb::fuzz::WriteBytes(path, data + 1, size - 1);
  tb::fuzz::ExpectUserErrorOnly([&] { CheckMesh(tb::LoadMesh(path)); });
  std::remove(path.c_str());
  return 0;
}
