// Our own readers of STL (binary and ASCII) and Wavefront OBJ meshes. assimp's
// readers of both leaked the meshes they had built when they gave up, read a
// malformed number as 0, and (OBJ) allocated two 16 MB buffers per file; so
// these two formats, with Collada (engine/model/collada.h) the ones URDF
// meshes come in, never reach assimp. Every statement, number and index is
// checked; a broken file is refused with its line.
#pragma once

#include <string>

#include "engine/core/mesh.h"

namespace tb {

// The triangles of an STL file's bytes (`path` names it in errors): binary
// when its size is 84 + 50 bytes per triangle of its header, else ASCII
// ("solid", then facets). Each facet's corners share its normal (flat, as the
// format means); a zero or non-finite facet normal is left NaN for LoadMesh to
// take from the faces. Corners with the same position and normal are shared.
MeshData ReadStl(const std::string& path, const std::string& bytes);

// The faces of an OBJ text: v (x y z [w] or x y z r g b), vn, and f with v,
// v/vt, v//vn or v/vt/vn references (from 1; negative ones count back from the
// last), each polygon fan-triangulated. vt, l, p and the grouping and material
// statements are read and left out. Corners without a normal get NaN (LoadMesh
// takes them from the faces).
MeshData ReadObj(const std::string& path, const std::string& text);

}  // namespace tb
