// The entry point of the assimp module (libtb_model_assimp.so,
// assimp_module.cc), which mesh_loader.cc loads on the first mesh in a format
// other than STL, OBJ and Collada.
#pragma once

#include "engine/core/mesh.h"

namespace tb {

// Reads `path` into `out` (positions and normals with the file's node
// transforms baked in; NaN normals where the file has none): 0, or 1 and the
// reason in `why` (a buffer of `why_size` bytes, one line).
using AssimpReadFunction = int (*)(const char* path, MeshData* out, char* why, int why_size);
constexpr const char* kAssimpReadSymbol = "tb_model_assimp_read_v1";

}  // namespace tb
