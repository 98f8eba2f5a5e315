#include "engine/model/mesh_loader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <string_view>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/model/collada.h"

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
        // a file's NaN normal (or a singular node transform): taken from the faces below
        if (!n.allFinite()) n.setConstant(std::numeric_limits<double>::quiet_NaN());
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

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// `text` with every byte outside printable ASCII as '?' (a message stays one line).
std::string Printable(std::string text) {
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return text;
}

// Line number (1-based) of byte `pos`.
std::string LineOf(const std::string& text, size_t pos) {
  return "line " + std::to_string(1 + std::count(text.begin(), text.begin() + long(pos), '\n'));
}

// A text mesh format (`kind`) cannot hold a NUL byte.
void RefuseNul(const std::string& path, const std::string& text, const char* kind) {
  if (const size_t nul = text.find('\0'); nul != std::string::npos)
    ThrowUserError(path, LineOf(text, nul),
                   std::string("has a NUL byte, which ") + kind + " cannot hold; fix or re-export the mesh");
}

// Reads the file when it is an ASCII STL (as assimp decides: not a binary STL,
// whose size is 84 + 50 bytes per triangle, and starting with "solid").
bool ReadAsciiStl(const std::string& path, std::string* text) {
  *text = ReadFile(path);
  if (text->size() >= 84) {
    uint32_t triangles = 0;
    std::memcpy(&triangles, text->data() + 80, 4);
    if (84 + 50 * uint64_t(triangles) == text->size()) return false;
  }
  const size_t start = text->find_first_not_of(" \t\r\n\f\v");
  return start != std::string::npos && text->compare(start, 5, "solid") == 0;
}

// [+-] digits [. digits] [e [+-] digits], at least one digit before the exponent
bool IsDecimal(std::string_view w) {
  size_t i = 0, digits = 0;
  if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
  for (; i < w.size() && std::isdigit(static_cast<unsigned char>(w[i])); ++i) ++digits;
  if (i < w.size() && w[i] == '.')
    for (++i; i < w.size() && std::isdigit(static_cast<unsigned char>(w[i])); ++i) ++digits;
  if (digits == 0) return false;
  if (i < w.size() && (w[i] == 'e' || w[i] == 'E')) {
    ++i;
    if (i < w.size() && (w[i] == '+' || w[i] == '-')) ++i;
    const size_t exponent = i;
    while (i < w.size() && std::isdigit(static_cast<unsigned char>(w[i]))) ++i;
    if (i == exponent) return false;
  }
  return i == w.size();
}

// The words of an ASCII STL with their lines.
class StlWords {
 public:
  StlWords(const std::string& path, const std::string& text) : path_(path), text_(text) {}
  bool atEnd() {
    skipSpace();
    return pos_ == text_.size();
  }
  std::string_view next() {
    skipSpace();
    const size_t start = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    return std::string_view(text_).substr(start, pos_ - start);
  }
  // The rest of the line (a solid's name).
  void skipLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  void expect(std::string_view word, const char* what) {
    const std::string_view got = next();
    if (got != word) fail(got, "'" + std::string(word) + "'", what);
  }
  void expectNumber(const char* what) {
    const std::string_view got = next();
    if (!IsDecimal(got)) fail(got, "a number", what);
  }
  [[noreturn]] void fail(std::string_view got, const std::string& expected, const char* what) const {
    const std::string shown =
        got.empty() ? std::string("the end of the file") : Printable("'" + std::string(got.substr(0, 24)) + "'");
    ThrowUserError(path_, "line " + std::to_string(line_),
                   "expected " + expected + " " + what + ", got " + shown +
                       "; an ASCII STL facet is 'facet normal x y z', 'outer loop', three 'vertex x y z', "
                       "'endloop', 'endfacet' (or export a binary STL)");
  }

 private:
  void skipSpace() {
    for (; pos_ < text_.size() && IsSpace(text_[pos_]); ++pos_)
      if (text_[pos_] == '\n') ++line_;
  }
  const std::string& path_;
  const std::string& text_;
  size_t pos_ = 0;
  int line_ = 1;
};

// assimp's ASCII STL reader leaks the mesh it builds when it gives up (a facet
// without three vertices, a NUL byte), and reads a malformed number as 0; so
// the grammar is checked here first, and a broken file is refused with its line.
void CheckAsciiStl(const std::string& path, const std::string& text) {
  RefuseNul(path, text, "an ASCII STL");
  StlWords words(path, text);
  do {
    words.expect("solid", "to start a solid");
    words.skipLine();
    for (std::string_view w = words.next(); w != "endsolid"; w = words.next()) {
      if (w != "facet") words.fail(w, "'facet' or 'endsolid'", "in a solid");
      words.expect("normal", "after 'facet'");
      for (int k = 0; k < 3; ++k) words.expectNumber("in 'facet normal'");
      words.expect("outer", "after the facet normal");
      words.expect("loop", "after 'outer'");
      for (int v = 0; v < 3; ++v) {
        words.expect("vertex", "(a facet has three vertices)");
        for (int k = 0; k < 3; ++k) words.expectNumber("in 'vertex'");
      }
      words.expect("endloop", "after the third vertex");
      words.expect("endfacet", "after 'endloop'");
    }
    words.skipLine();
  } while (!words.atEnd());
}

// assimp's OBJ reader leaks the meshes it has built when a face refers to a
// vertex, texture coordinate or normal that is not there, and takes a
// malformed statement as another; so every statement and index is checked
// here first (an index counts from 1, a negative one back from the last).
void CheckObj(const std::string& path, const std::string& text) {
  RefuseNul(path, text, "an OBJ file");
  static const char* const kSkipped[] = {"o", "g", "s", "mtllib", "usemtl", "mg", "usemap", "maplib", "lod",
                                         "shadow_obj", "trace_obj", "bevel", "c_interp", "d_interp", "vp"};
  long counts[3] = {0, 0, 0};  // v, vt, vn
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t line_start = pos;
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (!line.empty() && line.back() == '\\')
      ThrowUserError(path, LineOf(text, line_start), "continues on the next line ('\\'); join the lines");
    line = line.substr(0, line.find('#'));
    std::vector<std::string_view> words;
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      const size_t w = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i > w) words.push_back(std::string_view(line).substr(w, i - w));
    }
    if (words.empty()) continue;
    const std::string key(words[0]);
    auto fail = [&](const std::string& what) {
      ThrowUserError(path, LineOf(text, line_start), Printable("'" + key.substr(0, 24) + "' " + what) +
                                                          "; fix or re-export the mesh");
    };
    auto numbers = [&](size_t lo, size_t hi) {
      if (words.size() - 1 < lo || words.size() - 1 > hi)
        fail("needs " + std::to_string(lo) + (hi > lo ? " to " + std::to_string(hi) : "") + " numbers");
      for (size_t i = 1; i < words.size(); ++i)
        if (!IsDecimal(words[i])) fail("has '" + std::string(words[i].substr(0, 24)) + "', which is not a number");
    };
    if (key == "v") {
      numbers(3, 7);  // x y z [w] or x y z r g b
      ++counts[0];
    } else if (key == "vt") {
      numbers(1, 3);
      ++counts[1];
    } else if (key == "vn") {
      numbers(3, 3);
      ++counts[2];
    } else if (key == "f" || key == "l" || key == "p") {
      const size_t least = key == "f" ? 3 : key == "l" ? 2 : 1;
      if (words.size() - 1 < least) fail("needs at least " + std::to_string(least) + " vertices");
      for (size_t i = 1; i < words.size(); ++i) {
        // v, v/vt, v//vn or v/vt/vn
        std::string_view ref = words[i];
        for (int kind = 0; kind < 3; ++kind) {
          const size_t slash = ref.find('/');
          const std::string_view index = ref.substr(0, slash);
          if (!(kind == 1 && index.empty() && slash != std::string_view::npos)) {
            long value = 0;
            const auto [end_ptr, ec] = std::from_chars(index.data(), index.data() + index.size(), value);
            if (index.empty() || ec != std::errc() || end_ptr != index.data() + index.size() || value == 0)
              fail("has '" + std::string(words[i].substr(0, 24)) + "', not an index like 3, 3/1, 3//2 or 3/1/2");
            if (value < 0) value += counts[kind] + 1;
            static const char* const kKinds[] = {"vertex", "texture coordinate", "normal"};
            if (value < 1 || value > counts[kind])
              fail("refers to " + std::string(kKinds[kind]) + " " + std::string(index) + " of " +
                   std::to_string(counts[kind]) + " defined above");
          }
          if (slash == std::string_view::npos) break;
          ref = ref.substr(slash + 1);
          if (kind == 2) fail("has '" + std::string(words[i].substr(0, 24)) + "', not an index like 3, 3/1, 3//2 or 3/1/2");
        }
      }
    } else if (std::find(std::begin(kSkipped), std::end(kSkipped), key) == std::end(kSkipped)) {
      fail("is not an OBJ statement this loader reads (v, vt, vn, f, l, p, o, g, s, mtllib, usemtl)");
    }
  }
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
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    ThrowUserError(path, "mesh", "file not found");
  if (!scale.allFinite() || (scale.array() == 0.0).any())
    ThrowUserError(path, "mesh", "scale must be finite and non-zero");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (std::string text; ext == ".stl" && ReadAsciiStl(path, &text)) CheckAsciiStl(path, text);
  if (ext == ".obj") CheckObj(path, ReadFile(path));
  if (ext == ".dae") {  // our own reader: assimp's crashes on malformed files (engine/model/collada.h)
    MeshData out = ReadCollada(path, ReadFile(path), scale);
    if (out.indices.empty()) ThrowUserError(path, "mesh", "contains no triangles");
    RepairNormals(out);
    return out;
  }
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
  const Eigen::Matrix4d root = Eigen::Matrix4d::Identity();
  MeshData out;
  bool bad_vertex = false;
  AppendNode(*scene, *scene->mRootNode, root, scale, out, &bad_vertex);
  if (bad_vertex)
    ThrowUserError(path, "mesh", "has a vertex that is not finite or lies beyond 1e6 m; fix or re-export the mesh");
  if (out.indices.empty()) ThrowUserError(path, "mesh", "contains no triangles");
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
