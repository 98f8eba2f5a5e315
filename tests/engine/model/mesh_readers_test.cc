// Our STL, OBJ and Collada readers (engine/model/stl_obj.h, collada.h, through
// LoadMesh), checked two independent ways: against assimp's readers, which
// LoadMesh used before and which read well-formed files correctly, on files
// with every statement, primitive kind, transform and up axis; and against
// figures worked out by hand (a moved cube's bounds, volume, normals and
// winding). Then hostile files: each is refused with its line, none crashes.
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/model/mesh_loader.h"
#include "tests/engine/model/test_util.h"

namespace tb {
namespace {

using ::testing::HasSubstr;
using testing_util::ScratchDir;
using Triangle = std::array<float, 9>;

// A triangle's corners rounded to 1e-4, starting at the smallest corner (so the
// winding is kept but not the starting corner).
Triangle Canonical(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  std::array<std::array<float, 3>, 3> v;
  const Eigen::Vector3f in[3] = {a, b, c};
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) v[i][k] = std::round(in[i][k] * 1e4f) / 1e4f + 0.0f;  // -0 -> 0
  const int first = int(std::min_element(v.begin(), v.end()) - v.begin());
  Triangle t;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) t[size_t(3 * i + k)] = v[size_t((first + i) % 3)][size_t(k)];
  return t;
}

std::vector<Triangle> Sorted(std::vector<Triangle> t) {
  std::sort(t.begin(), t.end());
  return t;
}

std::vector<Triangle> TrianglesOf(const MeshData& m) {
  std::vector<Triangle> out;
  for (size_t i = 0; i + 2 < m.indices.size(); i += 3)
    out.push_back(Canonical(m.positions[m.indices[i]], m.positions[m.indices[i + 1]], m.positions[m.indices[i + 2]]));
  return Sorted(out);
}

// assimp's reading of the file: every node's meshes under its transform, then
// +90 deg about x (assimp turns every file Y-up; we want z up, as ROS does);
// under a mirroring transform the winding is turned back, as LoadMesh did with
// assimp (and does), so that triangles stay counter-clockwise seen from outside.
void AssimpNode(const aiScene& s, const aiNode& n, const aiMatrix4x4& parent, std::vector<Triangle>& out) {
  const aiMatrix4x4 t = parent * n.mTransformation;
  for (unsigned i = 0; i < n.mNumMeshes; ++i) {
    const aiMesh& m = *s.mMeshes[n.mMeshes[i]];
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      if (m.mFaces[f].mNumIndices != 3) continue;
      Eigen::Vector3f c[3];
      for (int k = 0; k < 3; ++k) {
        const aiVector3D p = t * m.mVertices[m.mFaces[f].mIndices[k]];
        c[k] = Eigen::Vector3f(p.x, p.y, p.z);
      }
      if (t.Determinant() < 0) std::swap(c[1], c[2]);
      out.push_back(Canonical(c[0], c[1], c[2]));
    }
  }
  for (unsigned i = 0; i < n.mNumChildren; ++i) AssimpNode(s, *n.mChildren[i], t, out);
}

// (Collada only: assimp leaves STL and OBJ as authored.)
std::vector<Triangle> AssimpTriangles(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(path, aiProcess_Triangulate);
  if (s == nullptr || s->mRootNode == nullptr) {
    ADD_FAILURE() << "assimp cannot read " << path << ": " << importer.GetErrorString();
    return {};
  }
  const bool dae = path.size() > 4 && path.compare(path.size() - 4, 4, ".dae") == 0;
  const aiMatrix4x4 z_up = dae ? aiMatrix4x4(1, 0, 0, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, 0, 0, 1) : aiMatrix4x4();
  std::vector<Triangle> out;
  AssimpNode(*s, *s->mRootNode, z_up, out);
  return Sorted(out);
}

// A Collada document: `asset` inside <asset>, `libraries` after it.
std::string Doc(const std::string& asset, const std::string& libraries) {
  return "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "  <asset>" + asset + "</asset>\n" + libraries + "</COLLADA>\n";
}

// A <source id=ID> of 3-vectors.
std::string Source(const std::string& id, const std::vector<double>& xyz) {
  std::ostringstream s;
  s << "<source id=\"" << id << "\"><float_array id=\"" << id << "-a\" count=\"" << xyz.size() << "\">";
  for (double v : xyz) s << v << ' ';
  s << "</float_array><technique_common><accessor source=\"#" << id << "-a\" count=\"" << xyz.size() / 3
    << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
       "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n";
  return s.str();
}

// The unit cube [0,1]^3 (corners numbered as x + 2y + 4z), its six faces as
// counter-clockwise quads seen from outside.
const std::vector<double> kCubeCorners = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1, 1, 1, 1};
const char* kCubeQuads = "0 2 3 1  4 5 7 6  0 1 5 4  2 6 7 3  0 4 6 2  1 3 7 5";

std::string CubeGeometry(const std::string& id) {
  return "<geometry id=\"" + id + "\"><mesh>" + Source(id + "-p", kCubeCorners) + "<vertices id=\"" + id +
         "-v\"><input semantic=\"POSITION\" source=\"#" + id + "-p\"/></vertices>"
         "<polylist count=\"6\"><input semantic=\"VERTEX\" source=\"#" + id + "-v\" offset=\"0\"/>"
         "<vcount>4 4 4 4 4 4</vcount><p>" + kCubeQuads + "</p></polylist></mesh></geometry>\n";
}

// Every primitive kind in one mesh, with normals on their own index (offset 1).
std::string AllPrimitives() {
  const std::vector<double> points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0, 3, 0.5, 0, 0.5, 2, 0.2};
  return "<library_geometries><geometry id=\"g\"><mesh>" + Source("p", points) +
         Source("n", {0, 0, 1, 0, 0, -1}) +
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>"
         "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
         "<input semantic=\"NORMAL\" source=\"#n\" offset=\"1\"/><p>0 0 1 0 2 0</p></triangles>\n"
         "<polylist count=\"2\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
         "<input semantic=\"NORMAL\" source=\"#n\" offset=\"1\"/><vcount>4 3</vcount>"
         "<p>1 0 4 0 5 0 2 0  5 1 4 1 6 1</p></polylist>\n"
         "<polygons count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
         "<input semantic=\"NORMAL\" source=\"#n\" offset=\"1\"/><p>0 0 2 0 3 0</p></polygons>\n"
         "<trifans count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
         "<input semantic=\"NORMAL\" source=\"#n\" offset=\"1\"/><p>7 0 3 0 2 0 5 0</p></trifans>\n"
         "<tristrips count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
         "<input semantic=\"NORMAL\" source=\"#n\" offset=\"1\"/><p>0 0 1 0 3 0 2 0 7 0</p></tristrips>\n"
         "<lines count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1</p></lines>\n"
         "</mesh></geometry></library_geometries>\n";
}

const char* kScene = "<scene><instance_visual_scene url=\"#s\"/></scene>\n";

// The files both readers must agree on.
std::vector<std::pair<std::string, std::string>> AgreementCases() {
  return {
      // nested nodes with every transform kind, centimetres, Y_UP
      {"nodes.dae",
       Doc("<unit meter=\"0.01\"/><up_axis>Y_UP</up_axis>",
           "<library_geometries>" + CubeGeometry("c") + "</library_geometries>\n"
           "<library_visual_scenes><visual_scene id=\"s\">"
           "<node id=\"a\"><translate>10 20 30</translate><rotate>0 0 1 30</rotate><instance_geometry url=\"#c\"/>"
           "<node id=\"b\"><matrix>1 0 0 5  0 0 -1 0  0 1 0 7  0 0 0 1</matrix><scale>2 3 4</scale>"
           "<rotate>0.6 0.8 0 45</rotate><instance_geometry url=\"#c\"/></node></node>"
           "<node id=\"m\"><scale>-1 1 1</scale><instance_geometry url=\"#c\"/></node>"
           "</visual_scene></library_visual_scenes>\n" + kScene)},
      // every primitive kind, Z_UP
      {"prims.dae", Doc("<up_axis>Z_UP</up_axis>", AllPrimitives() +
                        "<library_visual_scenes><visual_scene id=\"s\"><node><rotate>0 1 0 20</rotate>"
                        "<instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>\n" + kScene)},
      // X_UP, a node from <library_nodes> instanced twice
      {"xup.dae",
       Doc("<up_axis>X_UP</up_axis>",
           "<library_geometries>" + CubeGeometry("c") + "</library_geometries>\n"
           "<library_nodes><node id=\"lib\"><translate>0 0 2</translate><instance_geometry url=\"#c\"/></node></library_nodes>\n"
           "<library_visual_scenes><visual_scene id=\"s\"><node><instance_node url=\"#lib\"/></node>"
           "<node><translate>3 0 0</translate><instance_node url=\"#lib\"/></node></visual_scene></library_visual_scenes>\n" +
           kScene)},
  };
}

// Both readers give the same triangles, in any order, each with its winding.
void ExpectSameTriangles(const std::string& name, const std::vector<Triangle>& ours, const std::vector<Triangle>& theirs) {
  ASSERT_EQ(ours.size(), theirs.size()) << name;
  for (size_t i = 0; i < ours.size(); ++i)
    for (size_t k = 0; k < 9; ++k) {
      if (std::abs(ours[i][k] - theirs[i][k]) > 2e-4f) {
        std::string a, b;
        for (size_t j = 0; j < 9; ++j) a += std::to_string(ours[i][j]) + " ", b += std::to_string(theirs[i][j]) + " ";
        ADD_FAILURE() << name << " triangle " << i << "\n ours   " << a << "\n theirs " << b;
        return;
      }
    }
}

// Loads each (name, text) case (a bundled NAO mesh when the text is empty)
// with LoadMesh and with assimp, and expects the same triangles, at least `least`.
void ExpectAgreementWithAssimp(const std::string& folder, const std::vector<std::pair<std::string, std::string>>& cases,
                               size_t least) {
  ScratchDir dir(folder);
  for (const auto& [name, text] : cases) {
    const std::string path = text.empty() ? std::string(TB_ASSETS_DIR) + "/robots/nao/meshes/" + name.substr(4)
                                          : dir.write(name, text);
    const std::vector<Triangle> ours = TrianglesOf(LoadMesh(path));
    EXPECT_GE(ours.size(), least) << name;
    ExpectSameTriangles(name, ours, AssimpTriangles(path));
  }
}

// A binary STL: 80 header bytes, the count, then per triangle its normal, three corners and 2 bytes.
std::string BinaryStl(const std::vector<std::array<float, 12>>& triangles) {
  std::string out(80, ' ');
  const uint32_t n = uint32_t(triangles.size());
  out.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : triangles) {
    out.append(reinterpret_cast<const char*>(t.data()), sizeof(float) * 12);
    out.append(2, '\0');
  }
  return out;
}

// STL and OBJ files both readers must agree on (OBJ faces convex: assimp
// triangulates them as a fan too).
std::vector<std::pair<std::string, std::string>> StlObjCases() {
  return {
      {"statements.obj",
       "# every statement we read or skip\nmtllib m.mtl\no part\nv 0 0 0\nv 1 0 0\nv 1 1 0 1.0\nv 0 1 0 0.5 0.5 0.5\n"
       "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 -1\nvn 0 0 1\n"
       "g bottom\nusemtl a\ns 1\nf 1/1/1 4/2/1 3/3/1 2/1/1\ng top\nf -4//2 -3//2 -2//2 -1//2\n"
       "f 1/1 2/2 6/3 5/1\nf 2 3 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5 8\nl 1 2\np 3\n"},
      {"nao_head.obj", std::string()},  // the bundled meshes, read below
      {"nao_hand.obj", std::string()},
      {"tetra_ascii.stl",
       "solid tetra\n facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n"
       "  endloop\n endfacet\n facet normal 0 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
       "   vertex 0 0 1\n  endloop\n endfacet\nendsolid tetra\nsolid second\n facet normal 1 1 1\n outer loop\n"
       " vertex 1 0 0\n vertex 0 1 0\n vertex 0 0 1\n endloop\n endfacet\nendsolid\n"},
      {"tetra_binary.stl", BinaryStl({{0, 0, -1, 0, 0, 0, 0, 1, 0, 1, 0, 0},
                                      {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
                                      {0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 1, 0},
                                      {1, 1, 1, 1, 0, 0, 0, 1, 0, 0, 0, 1}})},
  };
}

TEST(StlObj, AgreeWithAssimpOnWellFormedFiles) { ExpectAgreementWithAssimp("stl_obj_agree", StlObjCases(), 3); }

TEST(StlObj, NormalsWorkedByHand) {
  ScratchDir dir("stl_obj_normals");
  // the OBJ's vn are kept (normalised): the bottom quad's corners come with
  // (0,0,-1), the top's with (0,0,1); corners of one position with two
  // normals are two vertices
  const std::string obj = dir.write("n.obj",
                                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 -3\nvn 0 0 2\n"
                                    "f 1//1 4//1 3//1 2//1\nf 1//2 2//2 3//2 4//2\n");
  const MeshData m = LoadMesh(obj);
  ASSERT_EQ(m.triangleCount(), 4u);
  EXPECT_EQ(m.positions.size(), 8u);
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const Eigen::Vector3f n = m.normals[m.indices[t]];
    const Eigen::Vector3f& a = m.positions[m.indices[t]];
    const Eigen::Vector3f w = (m.positions[m.indices[t + 1]] - a).cross(m.positions[m.indices[t + 2]] - a);
    EXPECT_TRUE(n.isApprox(w.normalized(), 1e-6f)) << t;  // the file's normal agrees with the winding here
  }
  // an STL facet's normal is shared by its three corners (flat); a zero one is
  // taken from the winding: (0,0,0) (1,0,0) (0,0,1) turns about -y
  const MeshData s = LoadMesh(dir.write("t.stl", BinaryStl({{0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1},
                                                               {0, 0, 2, 0, 0, 0, 0, 1, 0, 1, 0, 0}})));
  ASSERT_EQ(s.triangleCount(), 2u);
  EXPECT_EQ(s.positions.size(), 6u);  // (0,0,0) and (1,0,0) are in both, with other normals
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(s.normals[s.indices[size_t(c)]].isApprox(Eigen::Vector3f(0, -1, 0), 1e-6f));
    EXPECT_TRUE(s.normals[s.indices[size_t(3 + c)]].isApprox(Eigen::Vector3f(0, 0, 1), 1e-6f));
  }
}

TEST(StlObj, HostileFilesAreRefused) {
  ScratchDir dir("stl_obj_hostile");
  auto refused = [&](const std::string& name, const std::string& bytes, const std::string& message) {
    try {
      LoadMesh(dir.write(name, bytes));
      ADD_FAILURE() << name << ": no error, expected " << message;
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), HasSubstr(name + ": " + message));
    }
  };
  refused("huge.obj", "v 0 0 0\nv 1e999 0 0\n", "line 2: 'v' has '1e999', which is not a finite number");
  refused("nan.stl", BinaryStl({{0, 0, 1, 0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0}}),
          "triangle 1: has a corner that is not a finite number");
  std::string cut = BinaryStl({{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}});
  cut.pop_back();
  refused("cut.stl", cut, "mesh: is neither an ASCII STL ('solid ...') nor a binary one: 133 bytes where its header's 1 triangles take 134");
  refused("far.obj", "v 0 0 0\nv 2e6 0 0\nv 0 1 0\nf 1 2 3\n", "mesh: has a vertex that is not finite or lies beyond 1e6 m");
  refused("lines.obj", "v 0 0 0\nv 1 0 0\nl 1 2\n", "mesh: contains no triangles");
}

TEST(Collada, AgreesWithAssimpOnWellFormedFiles) { ExpectAgreementWithAssimp("dae_agree", AgreementCases(), 10); }

TEST(Collada, AMovedCubeWorkedByHand) {
  ScratchDir dir("dae_cube");
  // translate (1,2,3), rotate 90 deg about z, scale 2, applied right to left:
  // [0,1]^3 -> [0,2]^3 -> x in [-2,0], y in [0,2] -> x in [-1,1], y in [2,4], z in [3,5]
  const std::string text =
      Doc("<up_axis>Z_UP</up_axis>", "<library_geometries>" + CubeGeometry("c") + "</library_geometries>\n"
          "<library_visual_scenes><visual_scene id=\"s\"><node><translate>1 2 3</translate><rotate>0 0 1 90</rotate>"
          "<scale>2 2 2</scale><instance_geometry url=\"#c\"/></node></visual_scene></library_visual_scenes>\n" + kScene);
  const MeshData m = LoadMesh(dir.write("cube.dae", text));
  ASSERT_EQ(m.triangleCount(), 12u);  // 6 quads, 2 triangles each
  EXPECT_EQ(m.positions.size(), 8u);  // corners shared: the file has no normals to tell them apart
  Eigen::AlignedBox3f b;
  for (const auto& p : m.positions) b.extend(p);
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3f(-1, 2, 3), 1e-5f)) << b.min().transpose();
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3f(1, 4, 5), 1e-5f)) << b.max().transpose();
  // volume by the divergence theorem: sum of a . (b x c) / 6 = 2^3, positive for outward winding
  double volume = 0.0;
  const Eigen::Vector3f centre(0, 3, 4);
  for (size_t i = 0; i < m.indices.size(); i += 3) {
    const Eigen::Vector3d a = (m.positions[m.indices[i]] - centre).cast<double>();
    const Eigen::Vector3d bb = (m.positions[m.indices[i + 1]] - centre).cast<double>();
    const Eigen::Vector3d c = (m.positions[m.indices[i + 2]] - centre).cast<double>();
    volume += a.dot(bb.cross(c)) / 6.0;
  }
  EXPECT_NEAR(volume, 8.0, 1e-4);
  // a corner's normal is the area-weighted sum of its triangles' normals. Each
  // quad is a fan from its first corner, so corner 0 is in both triangles of
  // its three faces: (-2,-2,-2) in the cube's axes; corner 1 is in one
  // triangle of the bottom (-z) and front (-y) faces and both of the right
  // face (+x): (2,-1,-1). The node turns both 90 deg about z: (x,y,z) -> (-y,x,z).
  auto normalAt = [&](const Eigen::Vector3f& p) {
    for (size_t v = 0; v < m.positions.size(); ++v)
      if (m.positions[v].isApprox(p, 1e-5f)) return m.normals[v];
    ADD_FAILURE() << "no vertex at " << p.transpose();
    return Eigen::Vector3f(0, 0, 0);
  };
  EXPECT_TRUE(normalAt(Eigen::Vector3f(1, 2, 3)).isApprox(Eigen::Vector3f(1, -1, -1).normalized(), 1e-5f));
  EXPECT_TRUE(normalAt(Eigen::Vector3f(1, 4, 3)).isApprox(Eigen::Vector3f(1, 2, -1).normalized(), 1e-5f));
  // a user's mirroring scale keeps the volume positive (the winding turns)
  const MeshData mirrored = LoadMesh(dir.file("cube.dae"), Eigen::Vector3d(-1, 1, 1));
  double mv = 0.0;
  for (size_t i = 0; i < mirrored.indices.size(); i += 3)
    mv += mirrored.positions[mirrored.indices[i]].cast<double>().dot(
              mirrored.positions[mirrored.indices[i + 1]].cast<double>().cross(
                  mirrored.positions[mirrored.indices[i + 2]].cast<double>())) / 6.0;
  EXPECT_NEAR(mv, 8.0, 1e-3);
}

TEST(Collada, NormalsOnTheirOwnIndexAreKeptAndSplitTheVertices) {
  ScratchDir dir("dae_normals");
  const MeshData m = LoadMesh(dir.write("prims.dae", Doc("<up_axis>Z_UP</up_axis>", AllPrimitives())));
  // no scene: the geometry once, as authored; the first polylist triangle's
  // corners come with normal 0 (+z), the second polygon's with normal 1 (-z)
  ASSERT_GT(m.triangleCount(), 4u);
  int up = 0, down = 0;
  for (const auto& n : m.normals) {
    up += n.isApprox(Eigen::Vector3f::UnitZ(), 1e-6f);
    down += n.isApprox(-Eigen::Vector3f::UnitZ(), 1e-6f);
  }
  EXPECT_EQ(up + down, int(m.normals.size()));
  EXPECT_EQ(down, 3);  // corners 5, 4, 6 with normal 1: their own vertices
}

// Writes each case to badN.dae and expects a one-line UserError holding "badN.dae: " + message.
void ExpectEachRefused(ScratchDir& dir, const std::vector<std::pair<std::string, std::string>>& cases) {
  int n = 0;
  for (const auto& [text, message] : cases) {
    const std::string name = "bad" + std::to_string(n++) + ".dae";
    try {
      LoadMesh(dir.write(name, text));
      ADD_FAILURE() << name << ": no error, expected " << message;
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), HasSubstr(name + ": " + message));
      for (char c : std::string(e.what())) EXPECT_TRUE(c >= 0x20 && c <= 0x7e) << name << ": " << e.what();
    }
  }
}

TEST(Collada, HostileFilesAreRefusedWithTheirLine) {
  ScratchDir dir("dae_hostile");
  const std::string tri = "<library_geometries><geometry id=\"g\"><mesh>" + Source("p", {0, 0, 0, 1, 0, 0, 0, 1, 0}) +
                          "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
                          "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
                          "<p>0 1 2</p></triangles></mesh></geometry></library_geometries>\n";
  auto scene = [](const std::string& nodes) {
    return "<library_visual_scenes><visual_scene id=\"s\">" + nodes + "</visual_scene></library_visual_scenes>\n" +
           kScene;
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = Doc("", tri + scene("<node><instance_geometry url=\"#g\"/></node>"));
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  // a node that instances the next one twice, 40 deep: 2^40 visits
  std::string library = "<library_nodes>";
  for (int i = 0; i < 40; ++i)
    library += "<node id=\"n" + std::to_string(i) + "\"><instance_node url=\"#n" + std::to_string(i + 1) +
               "\"/><instance_node url=\"#n" + std::to_string(i + 1) + "\"/></node>";
  library += "<node id=\"n40\"/></library_nodes>\n";
  std::string deep;
  for (int i = 0; i < 300; ++i) deep += "<node>";
  for (int i = 0; i < 300; ++i) deep += "</node>";
  ExpectEachRefused(dir, {
      {with("url=\"#g\"", "url=\"#nothing\""), "line 7: <instance_geometry url=\"#nothing\"> names no element of the file"},
      {with("url=\"#g\"", "url=\"arm.dae#g\""), "line 7: <instance_geometry url=\"arm.dae#g\"> refers to another file"},
      {with("url=\"#g\"", "url=\"#p-a\""), "line 7: <instance_geometry url=\"#p-a\"> names a <float_array>, not a <geometry>"},
      {with("<p>0 1 2</p>", "<p>0 1 7</p>"), "line 6: <p> has the position index 7 but the source holds 3"},
      {with("<p>0 1 2</p>", "<p>0 1</p>"), "line 6: <p> holds 2 corners but its <triangles> needs 3"},
      {with("<p>0 1 2</p>", "<p>0 1 x</p>"), "line 6: <p> has 'x', which is not an index"},
      // a count of 2^31 - 1 is refused, not allocated
      {with("count=\"1\"", "count=\"2147483647\""), "line 6: <p> holds 3 corners but its <triangles> needs 6442450941"},
      {with("stride=\"3\"", "stride=\"2\""), "line 4: <accessor> has a stride of 2; a position or normal takes 3"},
      {with("count=\"3\" stride", "count=\"4\" stride"), "line 4: <accessor> reads 4 items of stride 3 from offset 0, past the 9 numbers"},
      {with("count=\"9\"", "count=\"10\""), "line 4: <float_array> holds 9 numbers but its count attribute is not that number"},
      {with("0 1 0 ", "0 1e999 0 "), "line 4: <float_array> has '1e999', which is not a finite number"},
      {with("offset=\"0\"", "offset=\"99\""), "line 6: <input offset> is 99"},
      {with("<asset>", "<asset><up_axis>W_UP</up_axis>"), "line 3: <up_axis> is 'W_UP'; use X_UP, Y_UP or Z_UP"},
      {with("<asset>", "<asset><unit meter=\"0\"/>"), "line 3: <unit meter> must be a positive number"},
      {with("<node><instance_geometry url=\"#g\"/></node>", "<node><rotate>0 0 1</rotate></node>"), "line 7: <rotate> needs 4 numbers"},
      {with("<node><instance_geometry url=\"#g\"/></node>", "<node><lookat>0 0 1 0 0 0 0 1 0</lookat></node>"),
       "line 7: <lookat> is not read"},
      {Doc("", tri + "<library_nodes><node id=\"a\"><instance_node url=\"#a\"/></node></library_nodes>\n" +
                   scene("<node><instance_node url=\"#a\"/></node>")),
       "line 7: <instance_node> references nest more than 256 deep (a cycle?)"},
      {Doc("", tri + library + scene("<node><instance_node url=\"#n0\"/></node>")),
       "line 7: the scene expands to more than 1000000 nodes"},
      {Doc("", tri + scene(deep)), "line 7: elements nested more than 96 deep; this is not a Collada mesh"},
      {with("<vertices id=\"v\">", "<vertices id=\"p\">"), "line 5: the id \"p\" is used again (first on line 4); ids must be unique"},
      {with("</triangles>", "</triangle>"),
       "line 6: XML error: mismatched element (XMLElement name=triangles); fix or re-export the mesh"},
      {with("<p>0 1 2</p>", "<p>0 1 2</p"), "line 6: XML error: parsing element"},
      {" \n", "XML error: empty document; fix or re-export the mesh"},
      // tinyxml2 ends the document at an end tag outside every element and drops the rest
      {"<COLLADA version=\"1.4.1\"/>\n</asset>\n<COLLADA/>",
       "line 2: an end tag that closes no element (</asset>); this is not a Collada mesh"},
      {Doc("", tri) + "</COLLADA>", "line 8: an end tag that closes no element (</COLLADA>)"},
      {"<robot name=\"r\"/>", "line 1: the root element must be <COLLADA>"},
      {Doc("", tri) + "<COLLADA/>", "line 8: a second element after <COLLADA>"},
      {with("</COLLADA>", std::string("</COLLADA>\0", 11)), "line 9: has a NUL byte"},
  });
}

// Nesting up to 96 elements loads (below tinyxml2's own limit of 100, which
// would give the parser's message); one more is refused with ours.
TEST(Collada, ElementsNestedToTheLimitLoadAndOneMoreAreRefused) {
  ScratchDir dir("dae_depth");
  const std::string tri = "<library_geometries><geometry id=\"g\"><mesh>" + Source("p", {0, 0, 0, 1, 0, 0, 0, 1, 0}) +
                          "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
                          "<triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
                          "<p>0 1 2</p></triangles></mesh></geometry></library_geometries>\n";
  auto nested = [&](int nodes) {  // COLLADA, library_visual_scenes, visual_scene, the nodes, instance_geometry
    std::string n;
    for (int i = 0; i < nodes; ++i) n += "<node>";
    n += "<instance_geometry url=\"#g\"/>";
    for (int i = 0; i < nodes; ++i) n += "</node>";
    return Doc("", tri + "<library_visual_scenes><visual_scene id=\"s\">\n" + n +
                       "</visual_scene></library_visual_scenes>\n" + kScene);
  };
  EXPECT_EQ(LoadMesh(dir.write("at_limit.dae", nested(92))).triangleCount(), 1u);
  ExpectEachRefused(dir, {{nested(93), "line 8: elements nested more than 96 deep; this is not a Collada mesh"}});
}

// Inputs on which a reader overflowed a heap buffer, found by fuzz_mesh_dae
// (each file's first byte is the fuzzer's extension byte): assimp's Collada
// reader on a second document inside the first with broken element names;
// TinyXML on a UTF-8 sequence cut short at the end of the text.
TEST(Collada, TheFilesThatOverflowedAReaderAreRefused) {
  const std::pair<const char*, const char*> cases[] = {
      {"mesh_dae-heap-overflow", "line 2: not UTF-8 text (byte 0xCD)"},
      {"mesh_dae-tinyxml-overflow", "line 11: not UTF-8 text (byte 0xCE)"},
  };
  ScratchDir dir("dae_finding");
  for (const auto& [file, message] : cases) {
    std::ifstream in(std::string(TB_TEST_DATA_DIR) + "/" + file, std::ios::binary);
    ASSERT_TRUE(in) << file;
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string path = dir.write(std::string(file) + ".dae", bytes.str().substr(1));
    try {
      LoadMesh(path);
      ADD_FAILURE() << file << ": no error";
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string(file) + ".dae: " + message));
    }
  }
}

}  // namespace
}  // namespace tb
