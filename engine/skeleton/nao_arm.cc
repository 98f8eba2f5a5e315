#include "engine/skeleton/nao_arm.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/model/kinematics.h"
#include "engine/skeleton/ntu_skeleton.h"
#include "engine/scene/scene.h"

namespace tb {

const std::array<const char*, kNaoArmJointCount> kNaoArmJointNames = {
    "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
    "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"};

const std::array<const char*, kArmSegmentCount> kArmSegmentNames = {"ur", "lr", "ul", "ll"};

const std::array<std::array<int, 2>, kArmSegmentCount> kArmSegmentNtuJoints = {
    {{kNtuRightShoulder, kNtuRightElbow},
     {kNtuRightElbow, kNtuRightWrist},
     {kNtuLeftShoulder, kNtuLeftElbow},
     {kNtuLeftElbow, kNtuLeftWrist}}};

int NaoArmJointIndex(const std::string& name) {
  for (int i = 0; i < kNaoArmJointCount; ++i)
    if (name == kNaoArmJointNames[size_t(i)]) return i;
  return -1;
}

std::string NaoUrdfPath() { return AssetsDir() + "/robots/nao/nao_upper.urdf"; }

NaoArmKinematics::NaoArmKinematics(const RobotModel& model) : model_(&model) {
  for (int i = 0; i < kNaoArmJointCount; ++i) {
    const char* name = kNaoArmJointNames[size_t(i)];
    int j = model.jointIndex(name);
    if (j < 0 || model.joints[size_t(j)].dof < 0)
      ThrowUserError(model.source_path, name, "the NAO arm joint is missing (or fixed) in this model");
    dofs_[size_t(i)] = model.joints[size_t(j)].dof;
    lower_[i] = model.joints[size_t(j)].lower;
    upper_[i] = model.joints[size_t(j)].upper;
  }
  // shoulder, elbow, wrist points: child links of ShoulderPitch, ElbowYaw, WristYaw
  const int point_joints[3] = {kLShoulderPitch, kLElbowYaw, kLWristYaw};
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < 3; ++k) {
      const char* name = kNaoArmJointNames[size_t(point_joints[k] + 5 * side)];
      links_[size_t(side)][size_t(k)] = model.joints[size_t(model.jointIndex(name))].child_link;
    }
  q_model_ = Eigen::VectorXd::Zero(model.numDofs());
  poses_.resize(model.links.size());
}

unsigned NaoArmKinematics::armPoints(const Eigen::Ref<const Eigen::VectorXd>& q,
                                     std::array<std::array<Eigen::Vector3d, 2>, kArmSegmentCount>& points) {
  unsigned clamped = 0;
  for (int i = 0; i < kNaoArmJointCount; ++i) {
    double v = q[i];
    if (!(v >= lower_[i] && v <= upper_[i])) clamped |= 1u << i;
    // a NaN is clamped to the lower limit so FK never sees it
    v = v >= lower_[i] ? std::min(v, upper_[i]) : lower_[i];
    q_model_[dofs_[size_t(i)]] = v;
  }
  forwardKinematics(*model_, q_model_, poses_);
  // segment order ur, lr, ul, ll: right arm is side 1
  const int sides[kArmSegmentCount] = {1, 1, 0, 0};
  const int firsts[kArmSegmentCount] = {0, 1, 0, 1};
  for (int s = 0; s < kArmSegmentCount; ++s) {
    const auto& l = links_[size_t(sides[s])];
    points[size_t(s)][0] = poses_[size_t(l[size_t(firsts[s])])].translation();
    points[size_t(s)][1] = poses_[size_t(l[size_t(firsts[s] + 1)])].translation();
  }
  return clamped;
}

unsigned NaoArmKinematics::armSegments(const Eigen::Ref<const Eigen::VectorXd>& q,
                                       std::array<Eigen::Vector3d, kArmSegmentCount>& segments) {
  std::array<std::array<Eigen::Vector3d, 2>, kArmSegmentCount> p;
  unsigned clamped = armPoints(q, p);
  for (int s = 0; s < kArmSegmentCount; ++s) segments[size_t(s)] = p[size_t(s)][1] - p[size_t(s)][0];
  return clamped;
}

Eigen::VectorXd ParseNaoArmPoseJson(const std::string& json_text, const std::string& source) {
  JsonParseOptions options;
  options.lines = false;  // an option's text, not a file
  options.hint = "expected an object like {\"LShoulderPitch\": 0.3}";
  const JsonValue parsed = JsonDocument::Parse(json_text, source, options).root();
  if (!parsed.isObject()) ThrowUserError(source, "", "expected a JSON object like {\"LShoulderPitch\": 0.3}");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNaoArmJointCount);
  for (const JsonValue& value : parsed.members()) {
    const int i = NaoArmJointIndex(value.key());
    if (i < 0) {
      std::string known;
      std::vector<std::string> names;
      for (const char* n : kNaoArmJointNames) {
        known += std::string(known.empty() ? "" : ", ") + n;
        names.push_back(n);
      }
      const std::string near = DidYouMean(value.key(), names);
      value.fail("unknown joint; " + (near.empty() ? "" : near + " ") + "the NAO arm joints are " + known);
    }
    if (!value.isNumber()) value.fail("expected a finite number (rad), got " + value.dump());
    q[i] = value.asNumber();
  }
  return q;
}

std::string ClampedJointNames(unsigned mask) {
  std::string out;
  for (int i = 0; i < kNaoArmJointCount; ++i)
    if (mask & (1u << i)) {
      if (!out.empty()) out += ",";
      out += kNaoArmJointNames[size_t(i)];
    }
  return out;
}

}  // namespace tb
