#include "engine/scene/scene.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/pose.h"

#ifndef TB_DEFAULT_ASSETS_DIR
#define TB_DEFAULT_ASSETS_DIR "assets"
#endif

namespace tb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kDegToRad = M_PI / 180.0;

// Reads fields of one JSON object, naming the key path in every error and
// rejecting keys it was not asked for (a typo should not pass silently).
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string path, const std::string& file)
      : j_(j), path_(std::move(path)), file_(file) {
    if (!j_.is_object()) fail(path_, "expected an object, got " + std::string(j_.type_name()));
  }

  bool has(const char* key) {
    seen_.insert(key);
    return j_.contains(key);
  }
  const json& get(const char* key) { seen_.insert(key); return j_.at(key); }
  std::string key(const char* k) const { return path_.empty() ? k : path_ + "." + k; }

  double number(const char* k, double def) {
    if (!has(k)) return def;
    const json& v = j_.at(k);
    if (!v.is_number()) fail(key(k), "expected a number, got " + std::string(v.type_name()));
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(key(k), "must be finite");
    return d;
  }
  bool boolean(const char* k, bool def) {
    if (!has(k)) return def;
    const json& v = j_.at(k);
    if (!v.is_boolean()) fail(key(k), "expected true or false");
    return v.get<bool>();
  }
  std::string string(const char* k, const std::string& def, bool required = false) {
    if (!has(k)) {
      if (required) fail(key(k), "missing (required)");
      return def;
    }
    const json& v = j_.at(k);
    if (!v.is_string()) fail(key(k), "expected a string, got " + std::string(v.type_name()));
    return v.get<std::string>();
  }
  template <int N>
  Eigen::Matrix<double, N, 1> vec(const char* k, const Eigen::Matrix<double, N, 1>& def) {
    if (!has(k)) return def;
    const json& v = j_.at(k);
    if (!v.is_array() || v.size() != N)
      fail(key(k), "expected an array of " + std::to_string(N) + " numbers");
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) {
      if (!v[i].is_number()) fail(key(k), "element " + std::to_string(i) + " is not a number");
      out[i] = v[i].get<double>();
    }
    return out;
  }
  void finish() {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key()))
        fail(key(it.key().c_str()), "unknown key (check the spelling; see assets/scenes/README.md)");
  }
  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    ThrowUserError(file_, where, what);
  }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> seen_;
};

Eigen::Isometry3d ReadPose(ObjectReader& r) {
  Eigen::Vector3d xyz = r.vec<3>("position", Eigen::Vector3d::Zero());
  Eigen::Vector3d rpy = r.vec<3>("rpy", Eigen::Vector3d::Zero());
  return MakePose(xyz, rpy);
}

std::string ResolveAsset(const std::string& rel, const std::string& scene_file, ObjectReader& r,
                         const char* key) {
  fs::path p(rel);
  std::vector<fs::path> candidates;
  if (p.is_absolute()) {
    candidates.push_back(p);
  } else {
    candidates.push_back(fs::path(scene_file).parent_path() / p);
    candidates.push_back(fs::path(AssetsDir()) / p);
  }
  for (const auto& c : candidates)
    if (fs::exists(c)) return fs::weakly_canonical(c).string();
  r.fail(r.key(key), "file '" + rel + "' not found (relative paths are tried against the scene's folder and " +
                         AssetsDir() + ")");
}

Geometry ReadGeometry(ObjectReader& r, const std::string& file) {
  Geometry g;
  std::string shape = r.string("shape", "", true);
  if (shape == "box") {
    g.type = GeometryType::kBox;
    g.size = r.vec<3>("size", Eigen::Vector3d(0.1, 0.1, 0.1));
    if ((g.size.array() <= 0).any()) r.fail(r.key("size"), "all extents must be > 0");
  } else if (shape == "sphere") {
    g.type = GeometryType::kSphere;
    g.size = Eigen::Vector3d(r.number("radius", 0.05), 0, 0);
    if (g.size.x() <= 0) r.fail(r.key("radius"), "must be > 0");
  } else if (shape == "cylinder" || shape == "capsule") {
    g.type = shape == "cylinder" ? GeometryType::kCylinder : GeometryType::kCapsule;
    g.size = Eigen::Vector3d(r.number("radius", 0.05), r.number("length", 0.1), 0);
    if (g.size.x() <= 0) r.fail(r.key("radius"), "must be > 0");
    if (g.size.y() < 0) r.fail(r.key("length"), "must be >= 0");
  } else if (shape == "mesh") {
    g.type = GeometryType::kMesh;
    g.mesh_path = ResolveAsset(r.string("mesh", "", true), file, r, "mesh");
    g.mesh_scale = r.vec<3>("scale", Eigen::Vector3d::Ones());
  } else {
    r.fail(r.key("shape"), "unknown shape '" + shape + "' (use box, sphere, cylinder, capsule or mesh)");
  }
  if (r.has("color")) {
    const json& c = r.get("color");
    if (!c.is_array() || (c.size() != 3 && c.size() != 4))
      r.fail(r.key("color"), "expected [r, g, b] or [r, g, b, a] in 0..1");
    for (size_t i = 0; i < c.size(); ++i) {
      if (!c[i].is_number() || c[i].get<double>() < 0 || c[i].get<double>() > 1)
        r.fail(r.key("color"), "component " + std::to_string(i) + " must be a number in 0..1");
      g.rgba[int(i)] = c[i].get<float>();
    }
  }
  return g;
}

}  // namespace

std::string AssetsDir() {
  if (const char* env = std::getenv("TEACHBENCH_ASSETS")) return env;
  if (fs::exists(TB_DEFAULT_ASSETS_DIR)) return TB_DEFAULT_ASSETS_DIR;
  return "assets";
}

std::string ResolveScenePath(const std::string& name_or_path) {
  if (fs::exists(name_or_path) || name_or_path.find('/') != std::string::npos ||
      name_or_path.find(".json") != std::string::npos)
    return name_or_path;
  return (fs::path(AssetsDir()) / "scenes" / (name_or_path + ".json")).string();
}

SceneDesc LoadScene(const std::string& path) {
  if (!fs::exists(path))
    ThrowUserError(path, "", "scene file not found (give a path or a bundled scene name such as bed_bathing)");
  return ParseScene(ReadFile(path), path);
}

SceneDesc ParseScene(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    // nlohmann reports a byte offset; turn it into a line number
    size_t line = 1;
    for (size_t i = 0; i < e.byte && i < text.size(); ++i) line += text[i] == '\n';
    ThrowUserError(file, "line " + std::to_string(line), "invalid JSON (check commas, quotes and brackets)");
  }
  SceneDesc s;
  s.source_path = file;
  ObjectReader top(j, "", file);
  if (!top.has("version")) top.fail("version", "missing; add \"version\": 1");
  const json& v = top.get("version");
  if (!v.is_number_integer()) top.fail("version", "expected an integer");
  s.version = v.get<int>();
  if (s.version > kSceneFormatVersion || s.version < 1)
    top.fail("version", "version " + std::to_string(s.version) + " is not supported (this program reads version " +
                            std::to_string(kSceneFormatVersion) + "; update teachbench)");
  s.name = top.string("name", fs::path(file).stem().string());
  s.ground = top.boolean("ground", true);
  s.light_direction = top.vec<3>("light_direction", s.light_direction);
  if (s.light_direction.norm() < 1e-9) top.fail("light_direction", "must not be zero");

  if (top.has("camera")) {
    ObjectReader c(top.get("camera"), "camera", file);
    s.camera.target = c.vec<3>("target", s.camera.target);
    s.camera.distance = c.number("distance", s.camera.distance);
    s.camera.yaw_deg = c.number("yaw_deg", s.camera.yaw_deg);
    s.camera.pitch_deg = c.number("pitch_deg", s.camera.pitch_deg);
    s.camera.fov_deg = c.number("fov_deg", s.camera.fov_deg);
    if (s.camera.distance <= 0) c.fail(c.key("distance"), "must be > 0");
    if (s.camera.fov_deg <= 1 || s.camera.fov_deg >= 170) c.fail(c.key("fov_deg"), "must be between 1 and 170");
    c.finish();
  }

  if (top.has("objects")) {
    const json& objs = top.get("objects");
    if (!objs.is_array()) top.fail("objects", "expected an array");
    for (size_t i = 0; i < objs.size(); ++i) {
      ObjectReader o(objs[i], "objects[" + std::to_string(i) + "]", file);
      ObjectDesc d;
      d.name = o.string("name", "object" + std::to_string(i));
      d.geometry = ReadGeometry(o, file);
      d.pose = ReadPose(o);
      d.group = o.string("group", d.name);
      d.dynamic = o.boolean("dynamic", false);
      d.mass = o.number("mass", 1.0);
      if (d.mass <= 0) o.fail(o.key("mass"), "must be > 0");
      o.finish();
      s.objects.push_back(std::move(d));
    }
  }

  if (top.has("robots")) {
    const json& robots = top.get("robots");
    if (!robots.is_array()) top.fail("robots", "expected an array");
    for (size_t i = 0; i < robots.size(); ++i) {
      ObjectReader o(robots[i], "robots[" + std::to_string(i) + "]", file);
      RobotDesc d;
      d.urdf_path = ResolveAsset(o.string("urdf", "", true), file, o, "urdf");
      d.name = o.string("name", fs::path(d.urdf_path).stem().string());
      d.base_pose = ReadPose(o);
      d.group = o.string("group", "robot");
      if (o.has("joints")) {
        const json& jj = o.get("joints");
        if (!jj.is_object()) o.fail(o.key("joints"), "expected an object {\"joint_name\": value}");
        for (auto it = jj.begin(); it != jj.end(); ++it) {
          if (!it.value().is_number()) o.fail(o.key("joints") + "." + it.key(), "expected a number (rad or m)");
          d.initial_joints[it.key()] = it.value().get<double>();
        }
      }
      if (o.has("link_groups")) {
        const json& lg = o.get("link_groups");
        if (!lg.is_object()) o.fail(o.key("link_groups"), "expected an object {\"link_name\": \"group\"}");
        for (auto it = lg.begin(); it != lg.end(); ++it) {
          if (!it.value().is_string()) o.fail(o.key("link_groups") + "." + it.key(), "expected a group name string");
          d.link_groups[it.key()] = it.value().get<std::string>();
        }
      }
      o.finish();
      s.robots.push_back(std::move(d));
    }
  }

  if (top.has("person")) {
    ObjectReader p(top.get("person"), "person", file);
    s.person.present = true;
    s.person.arm_pose = p.string("arm", "straight");
    if (s.person.arm_pose != "straight" && s.person.arm_pose != "flexed")
      p.fail(p.key("arm"), "unknown arm pose '" + s.person.arm_pose + "' (use straight or flexed)");
    s.person.pose = ReadPose(p);
    s.person.skin_stiffness_N_m = p.number("skin_stiffness_N_m", s.person.skin_stiffness_N_m);
    if (s.person.skin_stiffness_N_m < 0) p.fail(p.key("skin_stiffness_N_m"), "must be >= 0 (0: rigid)");
    s.person.skin_damping_N_s_m = p.number("skin_damping_N_s_m", s.person.skin_damping_N_s_m);
    if (s.person.skin_damping_N_s_m < 0) p.fail(p.key("skin_damping_N_s_m"), "must be >= 0");
    if (s.person.skin_stiffness_N_m == 0 && s.person.skin_damping_N_s_m > 0) s.person.skin_damping_N_s_m = 0;
    p.finish();
  }
  if (top.has("workflow")) {
    ObjectReader w(top.get("workflow"), "workflow", file);
    s.workflow.type = w.string("type", "");
    s.workflow.robot = w.string("robot", "");
    s.workflow.tool_link = w.string("tool_link", "");
    s.workflow.joint = w.string("joint", "");
    if (w.has("arm_links")) {
      const json& a = w.get("arm_links");
      if (!a.is_array() || a.size() != 3)
        w.fail(w.key("arm_links"), "expected [shoulder, elbow, wrist] link names");
      for (const json& l : a) {
        if (!l.is_string()) w.fail(w.key("arm_links"), "expected link names (strings)");
        s.workflow.arm_links.push_back(l.get<std::string>());
      }
    }
    if (!s.workflow.robot.empty()) {
      bool found = false;
      std::string names;
      for (const RobotDesc& r : s.robots) {
        found = found || r.name == s.workflow.robot;
        names += (names.empty() ? "" : ", ") + r.name;
      }
      if (!found) w.fail(w.key("robot"), "no robot named '" + s.workflow.robot + "' in this scene (robots: " + names + ")");
    }
    w.finish();
  }
  top.finish();
  (void)kDegToRad;
  return s;
}

}  // namespace tb
