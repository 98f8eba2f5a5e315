// Our own reader of the triangles in a Collada (.dae) file, the mesh format
// of most ROS robot descriptions. assimp 5.2's Collada reader crashes (heap
// overflow), loops and leaks on malformed files (docs/fuzzing.md), so a .dae
// a user gives never reaches it: this reader checks every element, reference
// and index it uses and refuses anything else with the file and line.
//
// What it reads (COLLADA 1.4 and 1.5):
//   <asset>: <unit meter> and <up_axis> (Y_UP when missing, as the spec says);
//   <library_geometries>: each <mesh>'s <source> (<float_array> with its
//     <accessor> count, stride and offset), <vertices> (POSITION, NORMAL) and
//     its <triangles>, <polylist>, <polygons>, <trifans> and <tristrips>
//     (VERTEX and NORMAL inputs at their offsets; other inputs are skipped);
//     polygons are fan-triangulated; <lines> and <linestrips> are skipped;
//   <library_visual_scenes> and <library_nodes>: the scene <scene> names (the
//     first one when it names none), its nodes' <matrix>, <translate>,
//     <rotate> and <scale> in document order, <instance_geometry> and
//     <instance_node>. A file without a visual scene gives every geometry once.
// Everything else (materials, texture coordinates, animation, controllers) is
// skipped.
#pragma once

#include <string>

#include "engine/core/mesh.h"

namespace tb {

// The triangles of the Collada text `xml` (read from `path`, which errors
// name), in metres with z up: the node transforms, the unit and the up axis
// are baked in (a Y_UP file's y ends along z, its z along -y, as assimp and ROS
// give it). Counter-clockwise winding is kept under mirroring transforms.
// Vertices are shared where a primitive refers to the same position and
// normal; normals are not normalised, and NaN where the file has none (LoadMesh
// takes those from the faces). Throws UserError "PATH: line N: WHAT; fix or
// re-export the mesh".
MeshData ReadCollada(const std::string& path, const std::string& xml);

}  // namespace tb
