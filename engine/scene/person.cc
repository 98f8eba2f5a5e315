#include "engine/scene/person.h"

#include <cmath>

namespace tb {
namespace {

constexpr float kSkin[4] = {0.87f, 0.70f, 0.58f, 1.0f};
constexpr float kGown[4] = {0.55f, 0.72f, 0.80f, 1.0f};

Geometry Capsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, const float* rgba) {
  Geometry g;
  g.type = GeometryType::kCapsule;
  Eigen::Vector3d axis = b - a;
  g.size = Eigen::Vector3d(radius, axis.norm(), 0);
  g.origin = Eigen::Isometry3d::Identity();
  g.origin.translation() = (a + b) / 2;
  g.origin.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
  g.rgba = Eigen::Vector4f(rgba[0], rgba[1], rgba[2], rgba[3]);
  return g;
}

Geometry Sphere(const Eigen::Vector3d& c, double radius, const float* rgba) {
  Geometry g;
  g.type = GeometryType::kSphere;
  g.size = Eigen::Vector3d(radius, 0, 0);
  g.origin = Eigen::Isometry3d::Identity();
  g.origin.translation() = c;
  g.rgba = Eigen::Vector4f(rgba[0], rgba[1], rgba[2], rgba[3]);
  return g;
}

}  // namespace

PersonBody MakePerson(const PersonDesc& desc) {
  PersonBody body;
  const Eigen::Isometry3d& T = desc.pose;
  auto W = [&](double x, double y, double z) { return Eigen::Vector3d(T * Eigen::Vector3d(x, y, z)); };
  auto add = [&](const std::string& name, Geometry g) { body.parts.push_back({name, std::move(g)}); };

  // trunk: pelvis at x = 0, shoulders at x = 0.50; axes rest on the mattress
  const double trunk_r = 0.12, limb_z_upper = body.upper_arm_radius;
  add("pelvis", Capsule(W(0.0, -0.09, trunk_r * 0.9), W(0.0, 0.09, trunk_r * 0.9), 0.11, kGown));
  add("torso", Capsule(W(0.05, 0, trunk_r), W(0.40, 0, trunk_r), 0.14, kGown));
  add("neck", Capsule(W(0.50, 0, 0.09), W(0.58, 0, 0.09), 0.05, kSkin));
  add("head", Sphere(W(0.68, 0, 0.10), 0.10, kSkin));

  // right arm: shoulder on the +y side, arm resting beside the trunk, angled 12 deg out
  body.right_shoulder = W(0.44, 0.20, limb_z_upper);
  const double out = 12.0 * M_PI / 180.0;
  Eigen::Vector3d dir_upper(-std::cos(out), std::sin(out), 0);
  Eigen::Vector3d elbow_local = Eigen::Vector3d(0.44, 0.20, limb_z_upper) + body.upper_arm_length * dir_upper;
  Eigen::Vector3d dir_fore = dir_upper;
  if (desc.arm_pose == "flexed") dir_fore = Eigen::Vector3d(0, 1, 0);  // forearm bent 90 deg out onto the mattress
  Eigen::Vector3d elbow_fore = elbow_local;
  elbow_fore.z() = body.forearm_radius;
  Eigen::Vector3d wrist_local = elbow_fore + body.forearm_length * dir_fore;
  body.right_elbow = W(elbow_local.x(), elbow_local.y(), elbow_local.z());
  body.right_wrist = W(wrist_local.x(), wrist_local.y(), wrist_local.z());
  add(body.right_arm.shoulder, Sphere(body.right_shoulder, 0.055, kGown));
  add(body.right_arm.upper_arm, Capsule(body.right_shoulder, body.right_elbow, body.upper_arm_radius, kSkin));
  add(body.right_arm.forearm, Capsule(W(elbow_fore.x(), elbow_fore.y(), elbow_fore.z()), body.right_wrist,
                               body.forearm_radius, kSkin));
  Eigen::Vector3d hand_end = wrist_local + 0.16 * dir_fore;
  add(body.right_arm.hand, Capsule(body.right_wrist, W(hand_end.x(), hand_end.y(), 0.025), 0.025, kSkin));

  // left arm mirrors the straight pose
  Eigen::Vector3d ls(0.44, -0.20, limb_z_upper);
  Eigen::Vector3d ldir(-std::cos(out), -std::sin(out), 0);
  Eigen::Vector3d le = ls + body.upper_arm_length * ldir;
  Eigen::Vector3d lw = Eigen::Vector3d(le.x(), le.y(), body.forearm_radius) + body.forearm_length * ldir;
  add("left_shoulder", Sphere(W(ls.x(), ls.y(), ls.z()), 0.055, kGown));
  add("left_upper_arm", Capsule(W(ls.x(), ls.y(), ls.z()), W(le.x(), le.y(), le.z()), body.upper_arm_radius, kSkin));
  add("left_forearm", Capsule(W(le.x(), le.y(), body.forearm_radius), W(lw.x(), lw.y(), lw.z()), body.forearm_radius, kSkin));
  Eigen::Vector3d lh = lw + 0.16 * ldir;
  add("left_hand", Capsule(W(lw.x(), lw.y(), lw.z()), W(lh.x(), lh.y(), 0.025), 0.025, kSkin));

  // legs
  for (int side : {1, -1}) {
    std::string s = side > 0 ? "right" : "left";
    add(s + "_thigh", Capsule(W(-0.05, side * 0.10, 0.08), W(-0.47, side * 0.11, 0.07), 0.075, kGown));
    add(s + "_shin", Capsule(W(-0.50, side * 0.11, 0.055), W(-0.90, side * 0.11, 0.05), 0.05, kGown));
    add(s + "_foot", Capsule(W(-0.94, side * 0.11, 0.05), W(-0.96, side * 0.11, 0.15), 0.04, kSkin));
  }
  return body;
}

std::string PersonBodyName(const std::string& part) { return std::string(kPersonGroup) + "/" + part; }

const std::vector<std::string>& PersonPartNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const PersonPart& p : MakePerson(PersonDesc{}).parts) v.push_back(p.name);
    return v;
  }();
  return names;
}

}  // namespace tb
