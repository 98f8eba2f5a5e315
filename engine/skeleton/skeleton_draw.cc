#include "engine/skeleton/skeleton_draw.h"

#include "engine/core/mesh.h"

namespace tb {

const std::array<std::array<int, 2>, kNtuBoneCount> kNtuBones = {{
    // spine and head
    {kNtuSpineBase, kNtuSpineMid},
    {kNtuSpineMid, kNtuSpineShoulder},
    {kNtuSpineShoulder, kNtuNeck},
    {kNtuNeck, kNtuHead},
    // left arm
    {kNtuSpineShoulder, kNtuLeftShoulder},
    {kNtuLeftShoulder, kNtuLeftElbow},
    {kNtuLeftElbow, kNtuLeftWrist},
    {kNtuLeftWrist, kNtuLeftHand},
    {kNtuLeftHand, kNtuLeftHandTip},
    {kNtuLeftWrist, kNtuLeftThumb},
    // right arm
    {kNtuSpineShoulder, kNtuRightShoulder},
    {kNtuRightShoulder, kNtuRightElbow},
    {kNtuRightElbow, kNtuRightWrist},
    {kNtuRightWrist, kNtuRightHand},
    {kNtuRightHand, kNtuRightHandTip},
    {kNtuRightWrist, kNtuRightThumb},
    // legs
    {kNtuSpineBase, kNtuLeftHip},
    {kNtuLeftHip, kNtuLeftKnee},
    {kNtuLeftKnee, kNtuLeftAnkle},
    {kNtuLeftAnkle, kNtuLeftFoot},
    {kNtuSpineBase, kNtuRightHip},
    {kNtuRightHip, kNtuRightKnee},
    {kNtuRightKnee, kNtuRightAnkle},
    {kNtuRightAnkle, kNtuRightFoot},
}};

// ur, lr: warm (right arm); ul, ll: cool (left arm); upper darker than lower
const std::array<Eigen::Vector4f, kArmSegmentCount> kArmSegmentColors = {
    Eigen::Vector4f(0.95f, 0.30f, 0.15f, 1.0f), Eigen::Vector4f(1.00f, 0.75f, 0.15f, 1.0f),
    Eigen::Vector4f(0.15f, 0.40f, 0.95f, 1.0f), Eigen::Vector4f(0.25f, 0.85f, 0.95f, 1.0f)};
const Eigen::Vector4f kSkeletonBoneColor(0.80f, 0.80f, 0.82f, 1.0f);
const Eigen::Vector4f kSkeletonJointColor(0.95f, 0.95f, 0.95f, 1.0f);

SkeletonDrawOptions SkeletonBesideRobot(const SkeletonJoints& calibrated, const Eigen::Isometry3d& robot_torso,
                                        double robot_shoulder_width_m, const Eigen::Vector3d& offset_in_robot) {
  SkeletonDrawOptions o;
  o.placement = robot_torso * Eigen::Translation3d(offset_in_robot);
  const double width =
      (calibrated[size_t(NtuIndex(kNtuLeftShoulder))] - calibrated[size_t(NtuIndex(kNtuRightShoulder))]).norm();
  o.scale = width > 1e-6 ? robot_shoulder_width_m / width : 0.5;
  return o;
}

void AppendSkeletonDraw(const SkeletonJoints& calibrated, const SkeletonDrawOptions& o, DrawList& out,
                        MeshLibrary* meshes) {
  auto world = [&](int ntu) -> Eigen::Vector3f {
    return (o.placement * (o.scale * calibrated[size_t(NtuIndex(ntu))])).cast<float>();
  };
  std::vector<DrawLine>& lines = o.overlay ? out.overlay_lines : out.lines;
  for (const auto& bone : kNtuBones) {
    Eigen::Vector4f color = kSkeletonBoneColor;
    for (int s = 0; s < kArmSegmentCount; ++s)
      if (bone[0] == kArmSegmentNtuJoints[size_t(s)][0] && bone[1] == kArmSegmentNtuJoints[size_t(s)][1])
        color = kArmSegmentColors[size_t(s)];
    lines.push_back({world(bone[0]), world(bone[1]), color});
  }
  const float r = float(o.marker_radius_m);
  int sphere = -1;
  if (meshes) {
    sphere = meshes->find("skeleton_joint_marker");
    if (sphere < 0) sphere = meshes->add(MakeSphere(1.0, 12, 6), "skeleton_joint_marker");
  }
  for (int j = 1; j <= kNtuJointCount; ++j) {
    const Eigen::Vector3f p = world(j);
    if (sphere >= 0) {
      DrawItem item;
      item.mesh = sphere;
      item.model.block<3, 3>(0, 0) = Eigen::Matrix3f::Identity() * r;
      item.model.block<3, 1>(0, 3) = p;
      item.color = kSkeletonJointColor;
      out.items.push_back(item);
    } else {
      for (int axis = 0; axis < 3; ++axis) {
        Eigen::Vector3f d = Eigen::Vector3f::Zero();
        d[axis] = r;
        lines.push_back({p - d, p + d, kSkeletonJointColor});
      }
    }
  }
}

}  // namespace tb
