#include "engine/scene/scene.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/core/pose.h"

#ifndef TB_DEFAULT_ASSETS_DIR
#define TB_DEFAULT_ASSETS_DIR "assets"
#endif

namespace tb {
namespace {

namespace fs = std::filesystem;

constexpr double kDegToRad = M_PI / 180.0;
// what an unknown key's message points at
constexpr const char* kSceneHint = "see assets/scenes/README.md";

// Bounds of a scene's numbers: a workbench scene is a room, not a planet
// (beyond them ODE loses all precision or overflows).
constexpr double kMaxCoordinate_m = 1e4, kMaxSize_m = 1e3, kMaxMass_kg = 1e6;

// Checks a vector key's components lie in [-bound, bound] (a present key only).
void RequireBounded(const JsonValue& r, const char* key, const Eigen::Vector3d& v, double bound, const char* unit) {
  if (r.find(key) && v.cwiseAbs().maxCoeff() > bound)
    r.fail(key, "components must be within +-" + std::to_string(int(bound)) + " " + unit);
}

Eigen::Isometry3d ReadPose(const JsonValue& r) {
  Eigen::Vector3d xyz = r.vector3("position", Eigen::Vector3d::Zero());
  Eigen::Vector3d rpy = r.vector3("rpy", Eigen::Vector3d::Zero());
  RequireBounded(r, "position", xyz, kMaxCoordinate_m, "m");
  RequireBounded(r, "rpy", rpy, 1e3, "rad");
  return MakePose(xyz, rpy);
}

std::string ResolveAsset(const JsonValue& r, const char* key) {
  const std::string rel = r.string(key);
  fs::path p(rel);
  std::vector<fs::path> candidates;
  if (p.is_absolute()) {
    candidates.push_back(p);
  } else {
    candidates.push_back(fs::path(r.file()).parent_path() / p);
    candidates.push_back(fs::path(AssetsDir()) / p);
  }
  for (const auto& c : candidates)
    if (Exists(c)) return fs::weakly_canonical(c).string();
  r.fail(key, "file '" + rel + "' not found (relative paths are tried against the scene's folder and " +
                  AssetsDir() + ")");
}

Geometry ReadGeometry(const JsonValue& r) {
  Geometry g;
  std::string shape = r.string("shape");
  if (shape == "box") {
    g.type = GeometryType::kBox;
    g.size = r.vector3("size", Eigen::Vector3d(0.1, 0.1, 0.1));
    if ((g.size.array() <= 0).any()) r.fail("size", "all extents must be > 0");
    RequireBounded(r, "size", g.size, kMaxSize_m, "m");
  } else if (shape == "sphere") {
    g.type = GeometryType::kSphere;
    g.size = Eigen::Vector3d(r.number("radius", 0.05, 0.0, kMaxSize_m), 0, 0);
    if (g.size.x() <= 0) r.fail("radius", "must be > 0");
  } else if (shape == "cylinder" || shape == "capsule") {
    g.type = shape == "cylinder" ? GeometryType::kCylinder : GeometryType::kCapsule;
    g.size = Eigen::Vector3d(r.number("radius", 0.05, 0.0, kMaxSize_m), r.number("length", 0.1, 0.0, kMaxSize_m), 0);
    if (g.size.x() <= 0) r.fail("radius", "must be > 0");
    if (g.size.y() < 0) r.fail("length", "must be >= 0");
  } else if (shape == "mesh") {
    g.type = GeometryType::kMesh;
    g.mesh_path = ResolveAsset(r, "mesh");
    g.mesh_scale = r.vector3("scale", Eigen::Vector3d::Ones());
    if ((g.mesh_scale.array() == 0.0).any() || g.mesh_scale.cwiseAbs().maxCoeff() > 1e3)
      r.fail("scale", "each factor must be non-zero and at most 1000");
  } else {
    r.fail("shape", "unknown shape '" + shape + "' (use box, sphere, cylinder, capsule or mesh)");
  }
  if (JsonValue c = r.find("color")) {
    if (!c.isArray() || (c.size() != 3 && c.size() != 4)) c.fail("expected [r, g, b] or [r, g, b, a] in 0..1");
    for (size_t i = 0; i < c.size(); ++i) {
      if (!c[i].isNumber() || c[i].asNumber() < 0 || c[i].asNumber() > 1)
        c[i].fail("component " + std::to_string(i) + " must be a number in 0..1");
      g.rgba[int(i)] = float(c[i].asNumber());
    }
  }
  return g;
}

}  // namespace

std::string AssetsDir() {
  if (const char* env = std::getenv("TEACHBENCH_ASSETS")) return env;
  if (Exists(TB_DEFAULT_ASSETS_DIR)) return TB_DEFAULT_ASSETS_DIR;
  return "assets";
}

std::string ResolveScenePath(const std::string& name_or_path) {
  std::error_code ec;  // a name too long for the file system is a name, not an exception
  if (fs::exists(name_or_path, ec) || name_or_path.find('/') != std::string::npos ||
      name_or_path.find(".json") != std::string::npos)
    return name_or_path;
  return (fs::path(AssetsDir()) / "scenes" / (name_or_path + ".json")).string();
}

std::string CheckedScenePath(const std::string& scene) {
  std::string p = ResolveScenePath(scene);
  if (!Exists(p))
    ThrowUserError(p, "", "scene file not found (give a path or a bundled scene name: see " + AssetsDir() + "/scenes)");
  return p;
}

const RobotDesc* WorkflowRobotDesc(const SceneDesc& desc) {
  for (const RobotDesc& r : desc.robots)
    if (r.name == desc.workflow.robot) return &r;
  return desc.robots.empty() ? nullptr : &desc.robots[0];
}

RobotDesc* WorkflowRobotDesc(SceneDesc& desc) {
  return const_cast<RobotDesc*>(WorkflowRobotDesc(static_cast<const SceneDesc&>(desc)));
}

SceneDesc LoadScene(const std::string& path) {
  if (!Exists(path))
    ThrowUserError(path, "", "scene file not found (give a path or a bundled scene name such as bed_bathing)");
  return ParseScene(ReadFile(path), path);
}

SceneDesc ParseScene(const std::string& text, const std::string& file) {
  const JsonValue top = JsonDocument::Parse(text, file).root();
  SceneDesc s;
  s.source_path = file;
  s.version = CheckFormatVersion(top, "teachbench-scene", kSceneFormatVersion, FormatKey::kOptional);
  s.name = top.string("name", fs::path(file).stem().string());
  s.ground = top.boolean("ground", true);
  try {
    s.stepper = ParseStepper(top.string("stepper", "auto"));
  } catch (const std::invalid_argument& e) {
    top.fail("stepper", e.what());
  }
  s.light_direction = top.vector3("light_direction", s.light_direction);
  if (s.light_direction.norm() < 1e-9) top.fail("light_direction", "must not be zero");

  if (JsonValue c = top.find("camera")) {
    s.camera.target = c.vector3("target", s.camera.target);
    s.camera.distance = c.number("distance", s.camera.distance);
    s.camera.yaw_deg = c.number("yaw_deg", s.camera.yaw_deg);
    s.camera.pitch_deg = c.number("pitch_deg", s.camera.pitch_deg);
    s.camera.fov_deg = c.number("fov_deg", s.camera.fov_deg);
    if (s.camera.distance <= 0 || s.camera.distance > 1e5) c.fail("distance", "must be in (0, 1e5] m");
    RequireBounded(c, "target", s.camera.target, kMaxCoordinate_m, "m");
    if (s.camera.fov_deg <= 1 || s.camera.fov_deg >= 170) c.fail("fov_deg", "must be between 1 and 170");
    c.finish(kSceneHint);
  }

  if (JsonValue objs = top.find("objects")) {
    if (!objs.isArray()) objs.fail("expected an array");
    for (size_t i = 0; i < objs.size(); ++i) {
      const JsonValue o = objs[i];
      ObjectDesc d;
      d.name = o.string("name", "object" + std::to_string(i));
      for (size_t k = 0; k < s.objects.size(); ++k)
        if (s.objects[k].name == d.name)
          o.fail("name", "duplicate object name '" + d.name + "' (objects[" + std::to_string(k) +
                             "] has it); give each object its own name");
      d.geometry = ReadGeometry(o);
      d.pose = ReadPose(o);
      d.group = o.string("group", d.name);
      d.dynamic = o.boolean("dynamic", false);
      d.mass = o.number("mass", 1.0);
      if (!(d.mass > 0) || d.mass > kMaxMass_kg) o.fail("mass", "must be in (0, 1e6] kg");
      o.finish(kSceneHint);
      s.objects.push_back(std::move(d));
    }
  }

  if (JsonValue robots = top.find("robots")) {
    if (!robots.isArray()) robots.fail("expected an array");
    for (size_t i = 0; i < robots.size(); ++i) {
      const JsonValue o = robots[i];
      RobotDesc d;
      d.urdf_path = ResolveAsset(o, "urdf");
      d.name = o.string("name", fs::path(d.urdf_path).stem().string());
      for (size_t k = 0; k < s.robots.size(); ++k)
        if (s.robots[k].name == d.name)
          o.fail(o.has("name") ? "name" : "urdf", "duplicate robot name '" + d.name + "' (robots[" + std::to_string(k) +
                                                      "] has it); give each robot its own \"name\"");
      d.base_pose = ReadPose(o);
      d.group = o.string("group", "robot");
      if (JsonValue jj = o.find("joints")) {
        if (!jj.isObject()) jj.fail("expected an object {\"joint_name\": value}");
        for (const JsonValue& j : jj.members()) {
          if (!j.isNumber()) j.fail("expected a number (rad or m)");
          if (std::abs(j.asNumber()) > 1e3) j.fail("must be within +-1000 (rad or m)");
          d.initial_joints[j.key()] = j.asNumber();
        }
      }
      if (JsonValue lg = o.find("link_groups")) {
        if (!lg.isObject()) lg.fail("expected an object {\"link_name\": \"group\"}");
        for (const JsonValue& l : lg.members()) {
          if (!l.isString()) l.fail("expected a group name string");
          d.link_groups[l.key()] = l.asString();
        }
      }
      o.finish(kSceneHint);
      s.robots.push_back(std::move(d));
    }
  }

  if (JsonValue p = top.find("person")) {
    s.person.present = true;
    s.person.arm_pose = p.string("arm", "straight");
    if (s.person.arm_pose != "straight" && s.person.arm_pose != "flexed")
      p.fail("arm", "unknown arm pose '" + s.person.arm_pose + "' (use straight or flexed)");
    s.person.pose = ReadPose(p);
    s.person.skin_stiffness_N_m = p.number("skin_stiffness_N_m", s.person.skin_stiffness_N_m);
    if (s.person.skin_stiffness_N_m < 0) p.fail("skin_stiffness_N_m", "must be >= 0 (0: rigid)");
    s.person.skin_damping_N_s_m = p.number("skin_damping_N_s_m", s.person.skin_damping_N_s_m);
    if (s.person.skin_damping_N_s_m < 0) p.fail("skin_damping_N_s_m", "must be >= 0");
    if (s.person.skin_stiffness_N_m == 0 && s.person.skin_damping_N_s_m > 0) s.person.skin_damping_N_s_m = 0;
    p.finish(kSceneHint);
  }
  if (JsonValue w = top.find("workflow")) {
    s.workflow.type = w.string("type", "");
    s.workflow.robot = w.string("robot", "");
    s.workflow.tool_link = w.string("tool_link", "");
    s.workflow.joint = w.string("joint", "");
    if (w.has("arm_links")) {
      s.workflow.arm_links = w.strings("arm_links");
      if (s.workflow.arm_links.size() != 3) w.fail("arm_links", "expected [shoulder, elbow, wrist] link names");
    }
    if (!s.workflow.robot.empty()) {
      bool found = false;
      std::string names;
      for (const RobotDesc& r : s.robots) {
        found = found || r.name == s.workflow.robot;
        names += (names.empty() ? "" : ", ") + r.name;
      }
      if (!found) w.fail("robot", "no robot named '" + s.workflow.robot + "' in this scene (robots: " + names + ")");
    }
    w.finish(kSceneHint);
  }
  top.finishAll(kSceneHint);
  (void)kDegToRad;
  return s;
}

}  // namespace tb
