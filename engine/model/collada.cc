#include "engine/model/collada.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <Eigen/Geometry>
#include <tinyxml2.h>

#include "engine/core/error.h"
#include "engine/model/mesh_text.h"
#include "engine/model/xml_check.h"

namespace tb {
namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

// Collada node hierarchies of real robots are a few dozen levels deep.
constexpr int kMaxDepth = 256;  // <instance_node> references
// Elements in the text: below tinyxml2's own limit (TINYXML2_MAX_ELEMENT_DEPTH
// = 100 refuses 99 nested elements), so a deeper file gets our message.
constexpr int kMaxXmlDepth = 96;
static_assert(kMaxXmlDepth < TINYXML2_MAX_ELEMENT_DEPTH - 2);
// What one file may expand to through repeated instances: enough for any
// robot link, small enough that a hostile file cannot take the memory.
constexpr size_t kMaxNodeVisits = 1'000'000;
constexpr double kMaxCoordinate = 1e6;  // metres, as LoadMesh allows

using mesh_text::Decimal;
using mesh_text::IsSpace;
using mesh_text::Printable;
using mesh_text::RefuseNul;
using mesh_text::kMaxTriangles;

// The whitespace-separated words of `text`.
template <class F>
void ForEachWord(std::string_view text, F&& f) {
  for (size_t i = 0; i < text.size();) {
    while (i < text.size() && IsSpace(text[i])) ++i;
    const size_t w0 = i;
    while (i < text.size() && !IsSpace(text[i])) ++i;
    if (w0 < i) f(text.substr(w0, i - w0));
  }
}

// One geometry's triangles in its own coordinates.
struct LocalMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> normals;  // NaN where the file has none
  std::vector<uint32_t> indices;
};

// A <source>: `count` items of `stride` numbers from `offset` in its array.
struct Source {
  const std::vector<double>* data = nullptr;
  size_t count = 0, stride = 0, offset = 0;
  Eigen::Vector3d item(size_t i) const {
    const double* p = data->data() + offset + i * stride;
    return Eigen::Vector3d(p[0], p[1], p[2]);
  }
};

// What tinyxml2 found wrong, in words: its error's name without the prefix,
// and the detail it gives ("XMLElement name=node"), e.g. "mismatched element
// (XMLElement name=node)".
std::string XmlErrorText(const XMLDocument& doc) {
  std::string name = doc.ErrorName() ? doc.ErrorName() : "";
  for (const char* prefix : {"XML_ERROR_", "XML_"})
    if (name.rfind(prefix, 0) == 0) {
      name.erase(0, std::strlen(prefix));
      break;
    }
  for (char& c : name) c = c == '_' ? ' ' : char(std::tolower(static_cast<unsigned char>(c)));
  // ErrorStr(): "Error=NAME ErrorID=N (0xN) Line number=L[: DETAIL]"
  const std::string str = doc.ErrorStr() ? doc.ErrorStr() : "";
  const size_t line = str.find("Line number=");
  const size_t colon = line == std::string::npos ? std::string::npos : str.find(": ", line);
  if (colon != std::string::npos && colon + 2 < str.size()) name += " (" + Printable(str.substr(colon + 2), 80) + ")";
  return name;
}

class Reader {
 public:
  Reader(const std::string& path, const std::string& xml) : path_(path), xml_(xml) {}

  MeshData read() {
    RefuseNul(path_, xml_, "a Collada file");
    CheckXmlUtf8(path_, xml_);  // TinyXML 2.6 read past the buffer on a cut UTF-8 sequence (found by fuzz_mesh_dae)
    CheckXmlDepth(path_, xml_, kMaxXmlDepth, "a Collada mesh");
    doc_.Parse(xml_.data(), xml_.size());
    if (doc_.Error())
      ThrowUserError(path_, doc_.ErrorLineNum() > 0 ? "line " + std::to_string(doc_.ErrorLineNum()) : "",
                     "XML error: " + XmlErrorText(doc_) + "; fix or re-export the mesh");
    const XMLElement* root = doc_.RootElement();
    if (root == nullptr || Name(root) != "COLLADA") fail(root, "the root element must be <COLLADA>: this is not a Collada file");
    for (const XMLNode* n = root->NextSibling(); n; n = n->NextSibling())
      if (n->ToElement()) fail(n, "a second element after <COLLADA>: one file holds one document");
    indexIds(root);

    // the unit and up axis (COLLADA/asset)
    double meter = 1.0;
    Eigen::Matrix3d up = Eigen::Matrix3d::Identity();  // Z_UP: as authored
    up << 1, 0, 0, 0, 0, -1, 0, 1, 0;                   // Y_UP, the default: y -> z, z -> -y
    if (const XMLElement* asset = root->FirstChildElement("asset")) {
      if (const XMLElement* unit = asset->FirstChildElement("unit"); unit && unit->Attribute("meter")) {
        meter = number(unit, unit->Attribute("meter"), "<unit meter>");
        if (!(meter > 0.0) || meter > 1e6) fail(unit, "<unit meter> must be a positive number of metres up to 1e6");
      }
      if (const XMLElement* axis = asset->FirstChildElement("up_axis")) {
        const std::string a = Trim(axis->GetText());
        if (a == "Z_UP") up.setIdentity();
        else if (a == "X_UP") up << 0, -1, 0, 0, 0, -1, 1, 0, 0;  // x -> z, y -> -x, z -> -y
        else if (a != "Y_UP") fail(axis, "<up_axis> is '" + Printable(a) + "'; use X_UP, Y_UP or Z_UP");
      }
    }
    Eigen::Matrix4d top = Eigen::Matrix4d::Identity();
    top.topLeftCorner<3, 3>() = up * meter;

    const XMLElement* scene = visualScene(root);
    if (scene != nullptr) {
      for (const XMLElement* n = scene->FirstChildElement("node"); n; n = n->NextSiblingElement("node"))
        node(n, top, 0);
    } else {  // no scene: every geometry once, as authored
      for (const XMLElement* lib = root->FirstChildElement("library_geometries"); lib;
           lib = lib->NextSiblingElement("library_geometries"))
        for (const XMLElement* g = lib->FirstChildElement("geometry"); g; g = g->NextSiblingElement("geometry"))
          append(geometry(g), top, g);
    }
    return std::move(out_);
  }

 private:
  static std::string Name(const XMLElement* e) { return e->Value() ? e->Value() : ""; }
  static std::string Trim(const char* text) {
    std::string_view s = text ? text : "";
    while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
    while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
    return std::string(s);
  }

  [[noreturn]] void fail(const XMLNode* at, const std::string& what) const {
    ThrowUserError(path_, at ? "line " + std::to_string(at->GetLineNum()) : "", what + "; fix or re-export the mesh");
  }

  // Every element with an id, for the "#id" references; ids are unique in a
  // Collada file (xs:ID), so a repeated one is an error rather than a guess.
  void indexIds(const XMLElement* root) {
    std::vector<const XMLElement*> stack{root};
    while (!stack.empty()) {
      const XMLElement* e = stack.back();
      stack.pop_back();
      if (const char* id = e->Attribute("id")) {
        const auto [it, added] = ids_.emplace(id, e);
        if (!added) {
          fail(e, "the id \"" + Printable(id) + "\" is used again (first on line " + std::to_string(it->second->GetLineNum()) +
                      "); ids must be unique");
        }
      }
      // children pushed last to first, so elements are visited in document order
      const size_t mark = stack.size();
      for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) stack.push_back(c);
      std::reverse(stack.begin() + long(mark), stack.end());
    }
  }

  // The element an attribute "#id" of `e` names, which must be a <kind>.
  const XMLElement* ref(const XMLElement* e, const char* attr, const std::string& kind) const {
    const char* url = e->Attribute(attr);
    if (url == nullptr) fail(e, "<" + Name(e) + "> has no " + attr + " attribute");
    if (url[0] != '#')
      fail(e, "<" + Name(e) + " " + attr + "=\"" + Printable(url) +
                  "\"> refers to another file; only references inside the file (\"#id\") are read");
    const auto it = ids_.find(url + 1);
    if (it == ids_.end()) fail(e, "<" + Name(e) + " " + attr + "=\"" + Printable(url) + "\"> names no element of the file");
    if (Name(it->second) != kind)
      fail(e, "<" + Name(e) + " " + attr + "=\"" + Printable(url) + "\"> names a <" + Name(it->second) + ">, not a <" +
                  kind + ">");
    return it->second;
  }

  double number(const XMLNode* at, std::string_view w, const std::string& what) const {
    const double v = Decimal(w);
    if (!std::isfinite(v)) fail(at, what + " has '" + Printable(w) + "', which is not a finite number");
    return v;
  }


  // A whole number >= 0 below 2^31 (an index, a count, an offset).
  size_t whole(const XMLNode* at, std::string_view w, const std::string& what) const {
    uint64_t v = 0;
    const auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || ptr != w.data() + w.size() || v >= (uint64_t(1) << 31))
      fail(at, what + " has '" + Printable(w) + "', which is not an index (a whole number >= 0)");
    return size_t(v);
  }

  size_t wholeAttr(const XMLElement* e, const char* attr, size_t fallback) const {
    const char* v = e->Attribute(attr);
    return v ? whole(e, v, "<" + Name(e) + " " + attr + ">") : fallback;
  }

  // The text of `e` (its first child when that is text) and the line it starts on.
  static std::string_view Text(const XMLElement* e, const XMLNode** at) {
    *at = e;
    const XMLNode* c = e->FirstChild();
    if (c == nullptr || c->ToText() == nullptr) return {};
    *at = c;
    return c->Value() ? std::string_view(c->Value()) : std::string_view();
  }

  const std::vector<double>& floatArray(const XMLElement* a) {
    if (auto it = arrays_.find(a); it != arrays_.end()) return it->second;
    std::vector<double> v;
    const XMLNode* at = nullptr;
    ForEachWord(Text(a, &at), [&](std::string_view w) { v.push_back(number(at, w, "<float_array>")); });
    // an array's count must be its number of words (assimp read past a wrong one)
    const char* count = a->Attribute("count");
    size_t n = 0;
    if (count == nullptr || std::from_chars(count, count + std::strlen(count), n).ptr != count + std::strlen(count) ||
        n != v.size())
      fail(a, "<float_array> holds " + std::to_string(v.size()) +
                  " numbers but its count attribute is not that number");
    return arrays_.emplace(a, std::move(v)).first->second;
  }

  // A <source> read as 3-vectors (positions or normals).
  Source source(const XMLElement* s) {
    const XMLElement* array = s->FirstChildElement("float_array");
    if (array == nullptr) fail(s, "<source> has no <float_array>: positions and normals are numbers");
    Source out;
    out.data = &floatArray(array);
    const XMLElement* tc = s->FirstChildElement("technique_common");
    const XMLElement* acc = tc ? tc->FirstChildElement("accessor") : nullptr;
    if (acc == nullptr) fail(s, "<source> has no <technique_common><accessor>");
    if (acc->Attribute("source") && ref(acc, "source", "float_array") != array)
      fail(acc, "<accessor source> names another array than its <source>'s <float_array>");
    out.count = wholeAttr(acc, "count", std::numeric_limits<size_t>::max());
    if (out.count == std::numeric_limits<size_t>::max()) fail(acc, "<accessor> has no count attribute");
    out.stride = wholeAttr(acc, "stride", 1);
    out.offset = wholeAttr(acc, "offset", 0);
    if (out.stride < 3) fail(acc, "<accessor> has a stride of " + std::to_string(out.stride) + "; a position or normal takes 3");
    if (out.count > 0 && out.offset + (out.count - 1) * out.stride + 3 > out.data->size())
      fail(acc, "<accessor> reads " + std::to_string(out.count) + " items of stride " + std::to_string(out.stride) +
                    " from offset " + std::to_string(out.offset) + ", past the " + std::to_string(out.data->size()) +
                    " numbers of its array");
    return out;
  }

  // One <mesh>'s triangles (each geometry is read once, however often it is instanced).
  const LocalMesh& geometry(const XMLElement* g) {
    if (auto it = geometries_.find(g); it != geometries_.end()) return it->second;
    LocalMesh m;
    if (const XMLElement* mesh = g->FirstChildElement("mesh")) readMesh(mesh, m);  // convex_mesh, spline: none
    return geometries_.emplace(g, std::move(m)).first->second;
  }

  void readMesh(const XMLElement* mesh, LocalMesh& m) {
    std::unordered_map<uint64_t, uint32_t> shared;  // (position, normal) -> vertex
    for (const XMLElement* prim = mesh->FirstChildElement(); prim; prim = prim->NextSiblingElement()) {
      const std::string kind = Name(prim);
      if (kind != "triangles" && kind != "polylist" && kind != "polygons" && kind != "trifans" && kind != "tristrips")
        continue;  // source, vertices, lines, linestrips, extra
      if (prim->FirstChildElement("ph"))
        fail(prim->FirstChildElement("ph"), "<polygons> with holes (<ph>) are not read; triangulate the mesh when exporting");
      // the inputs: VERTEX (required) and NORMAL at their offsets
      Source pos, nrm;
      bool has_pos = false, has_nrm = false;
      size_t pos_off = 0, nrm_off = 0, stride = 0;
      for (const XMLElement* in = prim->FirstChildElement("input"); in; in = in->NextSiblingElement("input")) {
        const std::string semantic = in->Attribute("semantic") ? in->Attribute("semantic") : "";
        const size_t off = wholeAttr(in, "offset", std::numeric_limits<size_t>::max());
        if (off == std::numeric_limits<size_t>::max()) fail(in, "<input> of a <" + kind + "> has no offset attribute");
        if (off >= 64) fail(in, "<input offset> is " + std::to_string(off) + "; a primitive has fewer than 64 inputs");
        stride = std::max(stride, off + 1);
        if (semantic == "VERTEX") {
          const XMLElement* v = ref(in, "source", "vertices");
          for (const XMLElement* vi = v->FirstChildElement("input"); vi; vi = vi->NextSiblingElement("input")) {
            const std::string vs = vi->Attribute("semantic") ? vi->Attribute("semantic") : "";
            if (vs == "POSITION") pos = source(ref(vi, "source", "source")), has_pos = true;
            if (vs == "NORMAL" && !has_nrm) nrm = source(ref(vi, "source", "source")), has_nrm = true, nrm_off = off;
          }
          if (!has_pos) fail(v, "<vertices> has no POSITION input");
          pos_off = off;
        } else if (semantic == "NORMAL") {
          nrm = source(ref(in, "source", "source")), has_nrm = true, nrm_off = off;
        }
      }
      if (!has_pos) fail(prim, "<" + kind + "> has no VERTEX input");

      auto corner = [&](const XMLNode* at, const std::vector<size_t>& p, size_t k) -> uint32_t {
        const size_t pi = p[k * stride + pos_off];
        if (pi >= pos.count)
          fail(at, "<p> has the position index " + std::to_string(pi) + " but the source holds " + std::to_string(pos.count));
        size_t ni = std::numeric_limits<uint32_t>::max();
        if (has_nrm) {
          ni = p[k * stride + nrm_off];  // a <vertices> NORMAL is at the VERTEX offset
          if (ni >= nrm.count)
            fail(at, "<p> has the normal index " + std::to_string(ni) + " but the source holds " + std::to_string(nrm.count));
        }
        const uint64_t key = (uint64_t(pi) << 32) | uint64_t(ni);
        const auto [it, added] = shared.emplace(key, uint32_t(m.positions.size()));
        if (added) {
          m.positions.push_back(pos.item(pi));
          m.normals.push_back(has_nrm ? nrm.item(ni) : Eigen::Vector3d::Constant(std::nan("")));
        }
        return it->second;
      };
      auto triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
        if (m.indices.size() / 3 >= kMaxTriangles)
          fail(prim, "has more than " + std::to_string(kMaxTriangles) + " triangles");
        m.indices.insert(m.indices.end(), {a, b, c});
      };
      // the corners of one <p> (all of them: it must hold whole corners)
      auto indices = [&](const XMLElement* pe, const XMLNode** at) {
        std::vector<size_t> p;
        ForEachWord(Text(pe, at), [&](std::string_view w) { p.push_back(whole(*at, w, "<p>")); });
        if (p.size() % stride != 0)
          fail(*at, "<p> holds " + std::to_string(p.size()) + " indices, not a multiple of the " + std::to_string(stride) +
                        " inputs of its <" + kind + ">");
        return p;
      };

      const size_t count = wholeAttr(prim, "count", 0);
      if (kind == "triangles" || kind == "polylist") {
        const XMLElement* pe = prim->FirstChildElement("p");
        if (pe == nullptr) continue;  // no primitives
        const XMLNode* at = nullptr;
        const std::vector<size_t> p = indices(pe, &at);
        // the polygon sizes: all 3 for <triangles> (not stored: count may be huge), else <vcount>
        std::vector<size_t> sizes;
        size_t corners = 0;
        if (kind == "triangles") {
          corners = count * 3;
        } else {
          const XMLElement* vc = prim->FirstChildElement("vcount");
          if (vc == nullptr) fail(prim, "<polylist> has no <vcount>");
          const XMLNode* vat = nullptr;
          ForEachWord(Text(vc, &vat), [&](std::string_view w) { sizes.push_back(whole(vat, w, "<vcount>")); });
          if (sizes.size() != count)
            fail(vc, "<vcount> holds " + std::to_string(sizes.size()) + " polygons but <polylist count> is " +
                         std::to_string(count));
          for (size_t s : sizes) corners += s;
        }
        if (corners * stride != p.size())
          fail(at, "<p> holds " + std::to_string(p.size() / stride) + " corners but its <" + kind + "> needs " +
                       std::to_string(corners));
        size_t k = 0;
        for (size_t i = 0; i < count; ++i) {
          const size_t s = sizes.empty() ? 3 : sizes[i];
          if (s >= 3) {
            const uint32_t first = corner(at, p, k);
            uint32_t prev = corner(at, p, k + 1);
            for (size_t j = 2; j < s; ++j) {  // a fan, as assimp triangulates
              const uint32_t next = corner(at, p, k + j);
              triangle(first, prev, next);
              prev = next;
            }
          }
          k += s;
        }
      } else {  // polygons, trifans, tristrips: one <p> each
        for (const XMLElement* pe = prim->FirstChildElement("p"); pe; pe = pe->NextSiblingElement("p")) {
          const XMLNode* at = nullptr;
          const std::vector<size_t> p = indices(pe, &at);
          const size_t n = p.size() / stride;
          if (n < 3) continue;
          if (kind == "tristrips") {
            for (size_t j = 2; j < n; ++j) {
              const uint32_t a = corner(at, p, j - 2), b = corner(at, p, j - 1), c = corner(at, p, j);
              if (j % 2 == 0) triangle(a, b, c);
              else triangle(b, a, c);  // every other triangle of a strip turns the other way
            }
          } else {
            const uint32_t first = corner(at, p, 0);
            uint32_t prev = corner(at, p, 1);
            for (size_t j = 2; j < n; ++j) {
              const uint32_t next = corner(at, p, j);
              triangle(first, prev, next);
              prev = next;
            }
          }
        }
      }
    }
  }

  // The <visual_scene> that <scene><instance_visual_scene> names, else the first one.
  const XMLElement* visualScene(const XMLElement* root) const {
    if (const XMLElement* s = root->FirstChildElement("scene"))
      if (const XMLElement* i = s->FirstChildElement("instance_visual_scene")) return ref(i, "url", "visual_scene");
    const XMLElement* lib = root->FirstChildElement("library_visual_scenes");
    return lib ? lib->FirstChildElement("visual_scene") : nullptr;
  }

  // The local transform of a <node>: its transform elements in document order.
  Eigen::Matrix4d local(const XMLElement* n) const {
    Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
    for (const XMLElement* e = n->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string kind = Name(e);
      size_t want = 0;
      if (kind == "matrix") want = 16;
      else if (kind == "translate" || kind == "scale") want = 3;
      else if (kind == "rotate") want = 4;
      else if (kind == "lookat" || kind == "skew") fail(e, "<" + kind + "> is not read; bake the node transforms when exporting");
      else continue;
      std::vector<double> v;
      const XMLNode* at = nullptr;
      ForEachWord(Text(e, &at), [&](std::string_view w) {
        if (v.size() <= want) v.push_back(number(at, w, "<" + kind + ">"));
      });
      if (v.size() != want) fail(e, "<" + kind + "> needs " + std::to_string(want) + " numbers");
      Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
      if (kind == "matrix") {
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) m(r, c) = v[size_t(4 * r + c)];  // row-major, column vectors
      } else if (kind == "translate") {
        m.topRightCorner<3, 1>() = Eigen::Vector3d(v[0], v[1], v[2]);
      } else if (kind == "scale") {
        m.topLeftCorner<3, 3>() = Eigen::Vector3d(v[0], v[1], v[2]).asDiagonal();
      } else {
        const Eigen::Vector3d axis(v[0], v[1], v[2]);
        if (axis.norm() < 1e-12) fail(e, "<rotate> has a zero axis");
        m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(v[3] * M_PI / 180.0, axis.normalized()).toRotationMatrix();
      }
      t = t * m;
    }
    return t;
  }

  void node(const XMLElement* n, const Eigen::Matrix4d& parent, int depth) {
    if (depth > kMaxDepth) fail(n, "<instance_node> references nest more than " + std::to_string(kMaxDepth) + " deep (a cycle?)");
    if (++visits_ > kMaxNodeVisits)
      fail(n, "the scene expands to more than " + std::to_string(kMaxNodeVisits) + " nodes through <instance_node>");
    const Eigen::Matrix4d world = parent * local(n);
    for (const XMLElement* e = n->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string kind = Name(e);
      if (kind == "instance_geometry") {
        const XMLElement* g = ref(e, "url", "geometry");
        append(geometry(g), world, e);
      } else if (kind == "instance_node") {
        node(ref(e, "url", "node"), world, depth + 1);
      } else if (kind == "node") {
        node(e, world, depth + 1);
      }
    }
  }

  // Adds one instance of `m` under the transform `t`.
  void append(const LocalMesh& m, const Eigen::Matrix4d& t, const XMLElement* at) {
    if (out_.indices.size() / 3 + m.indices.size() / 3 > kMaxTriangles)
      fail(at, "the scene expands to more than " + std::to_string(kMaxTriangles) + " triangles");
    const Eigen::Matrix3d lin = t.topLeftCorner<3, 3>();
    const Eigen::Matrix3d normal_matrix = lin.inverse().transpose();
    const bool flip = lin.determinant() < 0.0;  // a mirroring transform turns the winding
    const uint32_t base = uint32_t(out_.positions.size());
    for (size_t v = 0; v < m.positions.size(); ++v) {
      const Eigen::Vector3d p = lin * m.positions[v] + t.topRightCorner<3, 1>();
      if (!p.allFinite() || p.cwiseAbs().maxCoeff() > kMaxCoordinate)
        fail(at, "has a vertex that is not finite or lies beyond 1e6 m");
      out_.positions.emplace_back(p.cast<float>());
      Eigen::Vector3d n = normal_matrix * m.normals[v];
      out_.normals.emplace_back(n.cast<float>());  // LoadMesh normalises them (NaN: from the faces)
    }
    for (size_t i = 0; i + 2 < m.indices.size(); i += 3) {
      out_.indices.push_back(base + m.indices[i]);
      out_.indices.push_back(base + m.indices[i + (flip ? 2 : 1)]);
      out_.indices.push_back(base + m.indices[i + (flip ? 1 : 2)]);
    }
  }

  const std::string& path_;
  const std::string& xml_;
  XMLDocument doc_;
  std::unordered_map<std::string, const XMLElement*> ids_;
  std::map<const XMLElement*, std::vector<double>> arrays_;
  std::map<const XMLElement*, LocalMesh> geometries_;
  size_t visits_ = 0;
  MeshData out_;
};

}  // namespace

MeshData ReadCollada(const std::string& path, const std::string& xml) {
  return Reader(path, xml).read();
}

}  // namespace tb
