#include "engine/model/mesh_loader.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/common/child_process.h"
#include "tests/engine/model/test_util.h"

namespace tb {
namespace {

using ::testing::HasSubstr;
using testing_util::ScratchDir;

// Unit cube [0,1]^3 as 6 quads: triangulated into 12 triangles.
const char* kCubeObj = R"(# unit cube
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
)";

Eigen::AlignedBox3f Bounds(const MeshData& m) {
  Eigen::AlignedBox3f b;
  for (const auto& p : m.positions) b.extend(p);
  return b;
}

// True when every triangle's winding normal points away from `centre`.
bool OutwardWinding(const MeshData& m, const Eigen::Vector3f& centre) {
  for (size_t t = 0; t < m.triangleCount(); ++t) {
    const Eigen::Vector3f& a = m.positions[m.indices[3 * t]];
    const Eigen::Vector3f& b = m.positions[m.indices[3 * t + 1]];
    const Eigen::Vector3f& c = m.positions[m.indices[3 * t + 2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    if (n.dot((a + b + c) / 3.0f - centre) <= 0.0f) return false;
  }
  return true;
}

// Writes each (text, message) case to badN.EXT and expects LoadMesh to refuse
// it with one printable line holding "badN.EXT: " + message.
void ExpectEachRefused(ScratchDir& dir, const std::string& ext,
                       const std::vector<std::pair<std::string, std::string>>& cases) {
  int n = 0;
  for (const auto& [text, message] : cases) {
    const std::string name = "bad" + std::to_string(n++) + ext;
    try {
      LoadMesh(dir.write(name, text));
      ADD_FAILURE() << name << ": no error";
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), HasSubstr(name + ": " + message));
      for (char c : std::string(e.what())) EXPECT_TRUE(c >= 0x20 && c <= 0x7e) << name << ": " << e.what();
    }
  }
}

TEST(MeshLoader, ObjCubeTrianglesAndBounds) {
  ScratchDir dir("obj");
  const std::string path = dir.write("cube.obj", kCubeObj);
  const MeshData m = LoadMesh(path);
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_EQ(m.normals.size(), m.positions.size());
  const Eigen::AlignedBox3f b = Bounds(m);
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(1, 1, 1)));
  EXPECT_TRUE(OutwardWinding(m, Eigen::Vector3f(0.5f, 0.5f, 0.5f)));
  for (const auto& n : m.normals) EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);
}

TEST(MeshLoader, ScaleIncludingMirrorKeepsOutwardWinding) {
  ScratchDir dir("scale");
  const std::string path = dir.write("cube.obj", kCubeObj);
  const MeshData m = LoadMesh(path, Eigen::Vector3d(2.0, -1.0, 0.5));
  const Eigen::AlignedBox3f b = Bounds(m);
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(0, -1, 0)));
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(2, 0, 0.5f)));
  EXPECT_TRUE(OutwardWinding(m, Eigen::Vector3f(1.0f, -0.5f, 0.25f)));
}

TEST(MeshLoader, AsciiStl) {
  ScratchDir dir("stl");
  const std::string path = dir.write("tri.stl", R"(solid t
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 0.5 0 0
  vertex 0 0.25 0
 endloop
endfacet
endsolid t
)");
  const MeshData m = LoadMesh(path);
  EXPECT_EQ(m.triangleCount(), 1u);
  EXPECT_TRUE(Bounds(m).max().isApprox(Eigen::Vector3f(0.5f, 0.25f, 0.0f)));
}

std::string Dae(const std::string& up) {
  // one triangle at (0,0,0) (100,0,0) (0,0,200) cm
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>)" + up + R"(</up_axis></asset>
  <library_geometries><geometry id="tri"><mesh>
    <source id="pos"><float_array id="pa" count="9">0 0 0 100 0 0 0 0 200</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#pos"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n">
    <instance_geometry url="#tri"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

TEST(MeshLoader, ColladaUnitAndUpAxis) {
  ScratchDir dir("dae");
  // Z_UP: taken as authored (z stays up), centimetres become metres
  const MeshData z = LoadMesh(dir.write("z.dae", Dae("Z_UP")));
  ASSERT_EQ(z.triangleCount(), 1u);
  Eigen::AlignedBox3f bz = Bounds(z);
  EXPECT_TRUE(bz.min().isApprox(Eigen::Vector3f(0, 0, 0), 1e-5f));
  EXPECT_NEAR(bz.max().x(), 1.0f, 1e-5f);
  EXPECT_NEAR(bz.max().z(), 2.0f, 1e-5f);
  EXPECT_NEAR(bz.max().y() - bz.min().y(), 0.0f, 1e-5f);
  // Y_UP: the file's up axis (y) ends up along z; its z axis along -y
  const MeshData y = LoadMesh(dir.write("y.dae", Dae("Y_UP")));
  Eigen::AlignedBox3f by = Bounds(y);
  EXPECT_NEAR(by.min().y(), -2.0f, 1e-5f);
  EXPECT_NEAR(by.max().x(), 1.0f, 1e-5f);
  EXPECT_NEAR(by.max().z() - by.min().z(), 0.0f, 1e-5f);
}

TEST(MeshLoader, BundledNaoMeshes) {
  const MeshData head = LoadMesh(std::string(TB_ASSETS_DIR) + "/robots/nao/meshes/head.obj");
  // UV ellipsoid, 16 slices x 10 stacks: 2*16 cap triangles + 8*16*2 band triangles
  EXPECT_EQ(head.triangleCount(), 16u * 2 + 8u * 16 * 2);
  const Eigen::AlignedBox3f b = Bounds(head);
  EXPECT_NEAR(b.max().z(), 0.06f, 1e-5f);
  EXPECT_NEAR(b.min().z(), -0.06f, 1e-5f);
  EXPECT_NEAR(b.max().x(), 0.055f, 1e-5f);
  EXPECT_TRUE(OutwardWinding(head, Eigen::Vector3f::Zero()));
}

TEST(MeshLoader, MissingAndBrokenFilesAreUserErrors) {
  ScratchDir dir("bad");
  try {
    LoadMesh(dir.file("nope.stl"));
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("nope.stl: mesh: file not found"));
  }
  const std::string junk = dir.write("junk.stl", "this is not a mesh\x01\x02");
  try {
    LoadMesh(junk);
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("junk.stl: mesh: "));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  const std::string empty = dir.write("empty.obj", "# nothing\n");
  EXPECT_THROW(LoadMesh(empty), UserError);
}

// Formats other than STL, OBJ and Collada go through the assimp module,
// loaded on the first such mesh: a process that reads none never maps it
// (nor libassimp, AppCli.StartsWithoutTheLazyModules). Each case runs in a fresh child (a threadsafe death test
// re-executes this binary): a process loads the module once.
const char* kTetraPly = R"(ply
format ascii 1.0
element vertex 4
property float x
property float y
property float z
element face 4
property list uchar int vertex_indices
end_header
0 0 0
1 0 0
0 1 0
0 0 1
3 0 2 1
3 0 1 3
3 0 3 2
3 1 2 3
)";

using testing_util::ExitChild;

// The module (this test binary links assimp itself, for mesh_readers_test).
bool AssimpModuleMapped() { return testing_util::LibraryMapped("libtb_model_assimp"); }

void ReadAPlyInTheChild() {
  ScratchDir dir("ply");
  LoadMesh(dir.write("cube.obj", kCubeObj));
  if (AssimpModuleMapped()) ExitChild(1, "the assimp module is mapped before any mesh needed it");
  // the tetrahedron scaled by 2: 4 triangles, corners at 0 and 2, outward winding
  const MeshData m = LoadMesh(dir.write("tetra.ply", kTetraPly), Eigen::Vector3d::Constant(2.0));
  if (!AssimpModuleMapped()) ExitChild(2, "the assimp module is not mapped after reading a PLY");
  if (m.triangleCount() != 4) ExitChild(3, "triangles: " + std::to_string(m.triangleCount()));
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
  for (const Eigen::Vector3f& p : m.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (!lo.isZero(0) || !(hi.array() == 2.0f).all()) ExitChild(4, "bounds");
  // divergence theorem: the volume of the tetrahedron, 2^3 / 6, positive for outward faces
  double volume = 0.0;
  for (size_t t = 0; t < m.indices.size(); t += 3)
    volume += m.positions[m.indices[t]].cast<double>().dot(
                  m.positions[m.indices[t + 1]].cast<double>().cross(m.positions[m.indices[t + 2]].cast<double>())) /
              6.0;
  if (std::abs(volume - 8.0 / 6.0) > 1e-6) ExitChild(5, "volume " + std::to_string(volume));
  for (const Eigen::Vector3f& n : m.normals)
    if (!n.allFinite() || std::abs(n.norm() - 1.0f) > 1e-5f) ExitChild(6, "normal");
  try {
    LoadMesh(dir.write("junk.ply", "ply\nthis is not a mesh\n"));
    ExitChild(7, "no error for junk.ply");
  } catch (const UserError& e) {
    const std::string what = e.what();
    if (what.find("junk.ply: mesh: cannot read (") == std::string::npos ||
        what.find("use STL, OBJ or DAE") == std::string::npos || what.find('\n') != std::string::npos)
      ExitChild(8, "unexpected message: " + what);
  }
  std::_Exit(0);
}

TEST(MeshLoaderAssimpModule, APlyIsReadThroughTheModuleLoadedOnFirstUse) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(ReadAPlyInTheChild(), ::testing::ExitedWithCode(0), "");
}

void ReadWithoutTheModuleInTheChild() {
  setenv("TB_MODEL_ASSIMP_MODULE", "/nonexistent/libtb_model_assimp.so", 1);
  ScratchDir dir("ply_missing");
  const std::string ply = dir.write("tetra.ply", kTetraPly);
  for (int attempt = 0; attempt < 2; ++attempt) {
    try {
      LoadMesh(ply);
      ExitChild(1, "no error");
    } catch (const UserError& e) {
      const std::string what = e.what();
      if (what.find("teachbench: cannot load the mesh module libtb_model_assimp.so (searched "
                    "/nonexistent/libtb_model_assimp.so): ") != 0 ||
          what.find("No such file") == std::string::npos)
        ExitChild(2, "unexpected message: " + what);
    }
  }
  // our own formats need no module
  if (LoadMesh(dir.write("cube.obj", kCubeObj)).triangleCount() != 12) ExitChild(3, "obj");
  std::_Exit(0);
}

TEST(MeshLoaderAssimpModule, AMissingModuleIsAOneLineUserError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(ReadWithoutTheModuleInTheChild(), ::testing::ExitedWithCode(0), "");
}

// assimp's ASCII STL reader gave up on these (and leaked the mesh it had
// built; found in fuzzing); our reader refuses each with the line.
TEST(MeshLoader, MalformedAsciiStlNamesTheLine) {
  ScratchDir dir("stl_bad");
  struct Case {
    const char* name;
    std::string text;
    const char* message;
  };
  const std::string head = "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 0.5 0 0\n";
  const Case cases[] = {
      {"two_vertices.stl", head + " endloop\nendfacet\nendsolid t\n",
       "two_vertices.stl: line 6: expected 'vertex' (a facet has three vertices), got 'endloop'"},
      {"facet_cut.stl", head + "  vertex 0 1 0\n endloop\nendfacet\nfacet normal 0 0 1\nendsolid t\n",
       "facet_cut.stl: line 10: expected 'outer' after the facet normal, got 'endsolid'"},
      {"nul.stl", head + "  v" + std::string(1, '\0') + " 0 0\n endloop\nendfacet\nendsolid t\n",
       "nul.stl: line 6: has a NUL byte"},
      {"bad_number.stl", head + "  vertex 0 1x 0\n endloop\nendfacet\nendsolid t\n",
       "bad_number.stl: line 6: expected a number in 'vertex', got '1x'"},
  };
  for (const Case& c : cases) {
    try {
      LoadMesh(dir.write(c.name, c.text));
      ADD_FAILURE() << c.name << ": no error";
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), HasSubstr(c.message));
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
  // a well-formed one with two solids and exponents still loads
  const MeshData m = LoadMesh(dir.write("two.stl", R"(solid a
facet normal 0 0 1
 outer loop
  vertex 0 0 0
  vertex 5e-1 0 0
  vertex 0 +2.5E-1 0
 endloop
endfacet
endsolid a
solid b
  facet normal 0 0 -1 outer loop vertex 0 0 1 vertex 0 1 1 vertex 1 0 1 endloop endfacet
endsolid b
)"));
  EXPECT_GE(m.triangleCount(), 1u);
}

// assimp's OBJ reader gave up on a face that refers to a missing texture
// coordinate (and leaked the meshes it had built; found in fuzzing); our
// reader refuses such files with the line.
TEST(MeshLoader, MalformedObjNamesTheLine) {
  ScratchDir dir("obj_bad");
  const std::string tri = "v 0 0 0\nv 0 1 0\nv 0 0 1\n";
  ExpectEachRefused(dir, ".obj", {
      {tri + "f 1/1/1 3/3/1 2/2/1\ng sides\nl\xdc\xce 2\n", "line 4: 'f' refers to texture coordinate 1 of 0 defined above"},
      {tri + "f 1 2 9\n", "line 4: 'f' refers to vertex 9 of 3 defined above"},
      {tri + "f 1 2 -4\n", "line 4: 'f' refers to vertex -4 of 3 defined above"},
      {tri + "l 0 2\n", "line 4: 'l' has '0', not an index like 3, 3/1, 3//2 or 3/1/2"},
      {"v 0 0 0\nv 1 0 \x06\n", "line 2: 'v' has '?', which is not a finite number"},
      {tri + "f 1 2 3\nl\xdc\xce 2\n", "line 5: 'l?\?' is not an OBJ statement"},
      {tri + std::string("f 1 2 3\0\n", 9), "line 4: has a NUL byte"},
  });
  // negative indices, texture coordinates, normals, groups and comments still load
  const MeshData m = LoadMesh(dir.write("good.obj", tri + "vt 0 0\nvt 1 0\nvn 0 0 1 # up\ng a\ns 1\n"
                                                          "f -3/1/1 -2/2/1 -1//1\nf 1//1 2//1 3//1\n"));
  EXPECT_EQ(m.triangleCount(), 2u);
}

// A word that is not a number in a Collada index list made assimp loop,
// allocating without end, and an array without its count made it read past
// the array (found in fuzzing); our reader names a bad word with its line.
TEST(MeshLoader, MalformedColladaArraysNameTheLine) {
  ScratchDir dir("dae_bad");
  const std::string good = Dae("Z_UP");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  ExpectEachRefused(dir, ".dae", {
      {with("</triangles>", "</triangles><polylist count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
                           "<vcount>4</vcount><p>0 1 / 3</p></polylist>"),
       "line 10: <p> has '/', which is not an index (a whole number >= 0)"},
      {with("<p>0 1 2</p>", "<p>0 -1 2</p>"), "line 10: <p> has '-1', which is not an index"},
      {with("<p>0 1 2</p>", "<p>0 1 99999999999999999999</p>"), "line 10: <p> has '99999999999999999999'"},
      {with(">0 0 0 ", ">0 0 x "), "line 5: <float_array> has 'x', which is not a finite number"},
      {good + std::string("\0", 1), "line 16: has a NUL byte"},
      // an array without its count or with a wrong one made assimp read past it (found in fuzzing)
      {with("count=\"9\"", "cq3st=\"9\""), "line 5: <float_array> holds 9 numbers but its count attribute is not that number"},
      {with("count=\"9\"", "count=\"12\""), "line 5: <float_array> holds 9 numbers but its count"},
  });
  // the well-formed file, with its empty and self-closed elements, still loads
  const std::string extra = "</mesh><extra><technique profile=\"x\"><v/><vcount></vcount></technique></extra>";
  EXPECT_EQ(LoadMesh(dir.write("good.dae", with("</mesh>", extra))).triangleCount(), 1u);
  // so does a count in single quotes, with spaces and a line break around it
  EXPECT_EQ(LoadMesh(dir.write("quoted.dae", with("id=\"pa\" count=\"9\"", "id=\"pa\"\n  count = '9'"))).triangleCount(), 1u);
}

// A binary STL whose facet normal is NaN (assimp handed the NaN on as the
// vertex normals): they are taken from the triangle instead.
TEST(MeshLoader, NanNormalsComeFromTheFaces) {
  ScratchDir dir("nan_normal");
  std::string stl(80, ' ');
  const uint32_t one = 1;
  stl.append(reinterpret_cast<const char*>(&one), 4);
  const float facet[12] = {std::nanf(""), 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};  // normal, then (0,0,0) (1,0,0) (0,1,0)
  stl.append(reinterpret_cast<const char*>(facet), sizeof facet);
  stl.append(2, '\0');
  const MeshData m = LoadMesh(dir.write("nan.stl", stl));
  ASSERT_EQ(m.triangleCount(), 1u);
  for (const auto& n : m.normals) EXPECT_TRUE(n.isApprox(Eigen::Vector3f::UnitZ())) << n.transpose();
}

TEST(MeshCache, LoadsOncePerPathAndScale) {
  ScratchDir dir("cache");
  const std::string path = dir.write("cube.obj", kCubeObj);
  MeshCache cache;
  const auto a = cache.get(path);
  const auto b = cache.get(path);
  const auto c = cache.get(path, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(a.get(), b.get());
  EXPECT_NE(a.get(), c.get());
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_NEAR(Bounds(*c).max().x(), 2.0f, 1e-6f);
  cache.clear();
  EXPECT_EQ(cache.size(), 0u);
}

}  // namespace
}  // namespace tb
