#include "engine/model/stl_obj.h"

#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/core/error.h"
#include "engine/model/mesh_text.h"

namespace tb {
namespace {

using mesh_text::Decimal;
using mesh_text::IsSpace;
using mesh_text::Printable;
using mesh_text::RefuseNul;
using mesh_text::kMaxTriangles;

// Vertices shared by a key of the corner (its position and normal, or their
// indices), so identical corners become one vertex as assimp's
// JoinIdenticalVertices made them.
class MeshBuilder {
 public:
  explicit MeshBuilder(const std::string& path) : path_(path) {}
  template <class Key>
  uint32_t vertex(const Key& key, const Eigen::Vector3f& p, const Eigen::Vector3f& n) {
    std::string bytes(reinterpret_cast<const char*>(&key), sizeof key);
    const auto [it, added] = shared_.emplace(std::move(bytes), uint32_t(mesh_.positions.size()));
    if (added) {
      mesh_.positions.push_back(p);
      mesh_.normals.push_back(n);
    }
    return it->second;
  }
  // `unit` `n` ("line 12", "triangle 3") names the place in an error
  void triangle(uint32_t a, uint32_t b, uint32_t c, const char* unit, long n) {
    if (mesh_.indices.size() / 3 >= kMaxTriangles)
      ThrowUserError(path_, std::string(unit) + " " + std::to_string(n),
                     "has more than " + std::to_string(kMaxTriangles) + " triangles; simplify the mesh");
    mesh_.indices.insert(mesh_.indices.end(), {a, b, c});
  }
  MeshData take() { return std::move(mesh_); }

 private:
  const std::string& path_;
  std::unordered_map<std::string, uint32_t> shared_;
  MeshData mesh_;
};

// A facet's normal from the file, or NaN (taken from the faces later) when it is zero or not finite.
Eigen::Vector3f FacetNormal(const Eigen::Vector3f& n) {
  const float len = n.norm();
  return std::isfinite(len) && len > 1e-12f ? Eigen::Vector3f(n / len) : Eigen::Vector3f::Constant(std::nanf(""));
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
  float number(const char* what) {
    const std::string_view got = next();
    const double v = Decimal(got);
    if (!std::isfinite(v) || std::abs(v) > 3e38) fail(got, "a number", what);
    return float(v);
  }
  Eigen::Vector3f vector(const char* what) {
    const float x = number(what), y = number(what), z = number(what);
    return Eigen::Vector3f(x, y, z);
  }
  int line() const { return line_; }
  [[noreturn]] void fail(std::string_view got, const std::string& expected, const char* what) const {
    const std::string shown = got.empty() ? std::string("the end of the file") : "'" + Printable(got) + "'";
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

MeshData ReadAsciiStl(const std::string& path, const std::string& text) {
  RefuseNul(path, text, "an ASCII STL");
  StlWords words(path, text);
  MeshBuilder mesh(path);
  do {
    words.expect("solid", "to start a solid");
    words.skipLine();
    for (std::string_view w = words.next(); w != "endsolid"; w = words.next()) {
      if (w != "facet") words.fail(w, "'facet' or 'endsolid'", "in a solid");
      words.expect("normal", "after 'facet'");
      const Eigen::Vector3f n = FacetNormal(words.vector("in 'facet normal'"));
      words.expect("outer", "after the facet normal");
      words.expect("loop", "after 'outer'");
      uint32_t corner[3];
      for (uint32_t& c : corner) {
        words.expect("vertex", "(a facet has three vertices)");
        const Eigen::Vector3f p = words.vector("in 'vertex'");
        c = mesh.vertex(std::array<float, 6>{p.x(), p.y(), p.z(), n.x(), n.y(), n.z()}, p, n);
      }
      words.expect("endloop", "after the third vertex");
      words.expect("endfacet", "after 'endloop'");
      mesh.triangle(corner[0], corner[1], corner[2], "line", words.line());
    }
    words.skipLine();
  } while (!words.atEnd());
  return mesh.take();
}

}  // namespace

MeshData ReadStl(const std::string& path, const std::string& bytes) {
  uint32_t triangles = 0;
  if (bytes.size() >= 84) std::memcpy(&triangles, bytes.data() + 80, 4);
  const bool binary = bytes.size() >= 84 && 84 + 50 * uint64_t(triangles) == bytes.size();
  if (!binary) {
    const size_t start = bytes.find_first_not_of(" \t\r\n\f\v");
    if (start != std::string::npos && bytes.compare(start, 5, "solid") == 0) return ReadAsciiStl(path, bytes);
    ThrowUserError(path, "mesh",
                   bytes.size() < 84 ? "is neither an ASCII STL ('solid ...') nor a binary one (84 bytes or more)"
                                     : "is neither an ASCII STL ('solid ...') nor a binary one: " +
                                           std::to_string(bytes.size()) + " bytes where its header's " +
                                           std::to_string(triangles) + " triangles take " +
                                           std::to_string(84 + 50 * uint64_t(triangles)) + "; re-export the mesh");
  }
  MeshBuilder mesh(path);
  for (uint32_t t = 0; t < triangles; ++t) {
    float f[12];  // normal, then three corners
    std::memcpy(f, bytes.data() + 84 + 50 * size_t(t), sizeof f);
    for (int k = 3; k < 12; ++k)
      if (!std::isfinite(f[k]))
        ThrowUserError(path, "triangle " + std::to_string(t + 1),
                       "has a corner that is not a finite number; fix or re-export the mesh");
    const Eigen::Vector3f n = FacetNormal(Eigen::Vector3f(f[0], f[1], f[2]));
    uint32_t corner[3];
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3f p(f[3 + 3 * c], f[4 + 3 * c], f[5 + 3 * c]);
      corner[c] = mesh.vertex(std::array<float, 6>{p.x(), p.y(), p.z(), n.x(), n.y(), n.z()}, p, n);
    }
    mesh.triangle(corner[0], corner[1], corner[2], "triangle", long(t) + 1);
  }
  return mesh.take();
}

MeshData ReadObj(const std::string& path, const std::string& text) {
  RefuseNul(path, text, "an OBJ file");
  static const char* const kSkipped[] = {"o", "g", "s", "mtllib", "usemtl", "mg", "usemap", "maplib", "lod",
                                         "shadow_obj", "trace_obj", "bevel", "c_interp", "d_interp", "vp"};
  std::vector<Eigen::Vector3f> positions, normals;
  long texcoords = 0;
  MeshBuilder mesh(path);
  std::vector<uint32_t> face;
  size_t pos = 0;
  long line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line = std::string_view(text).substr(pos, end - pos);
    pos = end + 1;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.remove_suffix(1);
    if (!line.empty() && line.back() == '\\')
      ThrowUserError(path, "line " + std::to_string(line_no), "continues on the next line ('\\'); join the lines");
    line = line.substr(0, line.find('#'));
    std::vector<std::string_view> words;
    for (size_t i = 0; i < line.size();) {
      while (i < line.size() && IsSpace(line[i])) ++i;
      const size_t w = i;
      while (i < line.size() && !IsSpace(line[i])) ++i;
      if (i > w) words.push_back(line.substr(w, i - w));
    }
    if (words.empty()) continue;
    const std::string_view key = words[0];
    auto fail = [&](const std::string& what) {
      ThrowUserError(path, "line " + std::to_string(line_no), "'" + Printable(key) + "' " + what + "; fix or re-export the mesh");
    };
    // the statement's numbers (between lo and hi of them)
    auto numbers = [&](size_t lo, size_t hi) {
      if (words.size() - 1 < lo || words.size() - 1 > hi)
        fail("needs " + std::to_string(lo) + (hi > lo ? " to " + std::to_string(hi) : "") + " numbers");
      std::array<float, 3> v{0, 0, 0};
      for (size_t i = 1; i < words.size(); ++i) {
        const double d = Decimal(words[i]);
        if (!std::isfinite(d) || std::abs(d) > 3e38) fail("has '" + Printable(words[i]) + "', which is not a finite number");
        if (i <= 3) v[i - 1] = float(d);
      }
      return Eigen::Vector3f(v[0], v[1], v[2]);
    };
    if (key == "v") {
      positions.push_back(numbers(3, 7));  // x y z [w] or x y z r g b
    } else if (key == "vt") {
      numbers(1, 3);
      ++texcoords;
    } else if (key == "vn") {
      normals.push_back(numbers(3, 3));
    } else if (key == "f" || key == "l" || key == "p") {
      const size_t least = key == "f" ? 3 : key == "l" ? 2 : 1;
      if (words.size() - 1 < least) fail("needs at least " + std::to_string(least) + " vertices");
      face.clear();
      for (size_t i = 1; i < words.size(); ++i) {
        // v, v/vt, v//vn or v/vt/vn
        std::string_view ref = words[i];
        long index[3] = {0, 0, 0};  // from 1; 0: not given
        const long counts[3] = {long(positions.size()), texcoords, long(normals.size())};
        for (int kind = 0; kind < 3; ++kind) {
          const size_t slash = ref.find('/');
          const std::string_view text_index = ref.substr(0, slash);
          if (!(kind == 1 && text_index.empty() && slash != std::string_view::npos)) {
            long value = 0;
            const auto [end_ptr, ec] = std::from_chars(text_index.data(), text_index.data() + text_index.size(), value);
            if (text_index.empty() || ec != std::errc() || end_ptr != text_index.data() + text_index.size() || value == 0)
              fail("has '" + Printable(words[i]) + "', not an index like 3, 3/1, 3//2 or 3/1/2");
            if (value < 0) value += counts[kind] + 1;
            static const char* const kKinds[] = {"vertex", "texture coordinate", "normal"};
            if (value < 1 || value > counts[kind])
              fail("refers to " + std::string(kKinds[kind]) + " " + std::string(text_index) + " of " +
                   std::to_string(counts[kind]) + " defined above");
            index[kind] = value;
          }
          if (slash == std::string_view::npos) break;
          ref = ref.substr(slash + 1);
          if (kind == 2) fail("has '" + Printable(words[i]) + "', not an index like 3, 3/1, 3//2 or 3/1/2");
        }
        if (key != "f") continue;  // points and lines are no triangles
        const Eigen::Vector3f n = index[2] > 0 ? normals[size_t(index[2] - 1)] : Eigen::Vector3f::Constant(std::nanf(""));
        const Eigen::Vector3f nn = n.norm() > 1e-12f ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::Constant(std::nanf(""));
        face.push_back(mesh.vertex(std::array<long, 2>{index[0], index[2]}, positions[size_t(index[0] - 1)], nn));
      }
      for (size_t j = 2; j < face.size(); ++j) mesh.triangle(face[0], face[j - 1], face[j], "line", line_no);
    } else if (std::find(std::begin(kSkipped), std::end(kSkipped), key) == std::end(kSkipped)) {
      fail("is not an OBJ statement this loader reads (v, vt, vn, f, l, p, o, g, s, mtllib, usemtl)");
    }
  }
  return mesh.take();
}

}  // namespace tb
