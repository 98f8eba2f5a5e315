// A 7-D tool-pose DMP (x, y, z, qw, qx, qy, qz): a 3-D position Dmp plus an
// orientation part sharing its phase, either a unit-quaternion DMP (default)
// or the per-component mode of the ROS dmp package as the bed-bathing thesis
// used it (RL for Robotic Assisted Tasks, n.d., §4.2; docs/papers.md): 4 scalar
// DMPs over the quaternion components, renormalised at the output, kept for comparison.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/motion/dmp.h"
#include "engine/motion/quaternion_dmp.h"

namespace tb {

enum class OrientationMode { kQuaternion, kComponents };
const char* orientationModeName(OrientationMode mode);  // "quaternion" / "components"
// Throws UserError "SOURCE: PLACE: expected quaternion or components, got 'x'".
OrientationMode ParseOrientationMode(const std::string& text, const std::string& source,
                                     const std::string& place);

struct PoseDmpState {
  CanonicalState canonical;        // the shared phase
  DmpState position;               // 3-D
  QuaternionDmpState orientation;  // quaternion mode
  DmpState components;             // components mode: raw (qw, qx, qy, qz)
  Eigen::Vector3d p = Eigen::Vector3d::Zero();            // commanded position (m)
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // commanded orientation (unit)
};

class PoseDmp {
 public:
  PoseDmp() = default;
  PoseDmp(Dmp position, QuaternionDmp orientation);  // quaternion mode
  PoseDmp(Dmp position, Dmp components);             // components mode (4-D components)

  OrientationMode orientationMode() const { return mode_; }
  const Dmp& position() const { return position_; }
  const QuaternionDmp& orientation() const { return orientation_; }  // quaternion mode
  const Dmp& components() const { return components_; }              // components mode
  double tau() const { return position_.tau(); }
  ForcingMode forcingMode() const { return position_.forcing().mode(); }
  // Learned start / goal as 7-vectors (x, y, z, qw, qx, qy, qz).
  Eigen::VectorXd start() const;
  Eigen::VectorXd goal() const;

  // The same DMP (gains, forcing) with other default start, goal (7-vectors)
  // and tau, e.g. to save an edited run as a DMP file that rolls out as edited.
  PoseDmp withDefaults(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, double tau) const;

  PoseDmpState makeState() const;
  void reset(PoseDmpState& state) const;
  // start / goal are 7-vectors (x, y, z, qw, qx, qy, qz); quaternions are normalised.
  void reset(PoseDmpState& state, const Eigen::Ref<const Eigen::VectorXd>& start,
             const Eigen::Ref<const Eigen::VectorXd>& goal, double tau) const;

  // One step of dt seconds; no allocation. In components mode the angular
  // acceleration coupling is ignored (there is no angular velocity state).
  void step(PoseDmpState& state, double dt) const;
  void step(PoseDmpState& state, double dt, const PoseCoupling& coupling) const;

  // poses.rows() samples (n x 7), first the current output; no allocation.
  void rollout(PoseDmpState& state, double dt, Eigen::Ref<Eigen::MatrixXd> poses) const;
  // Convenience (allocates): start / goal 7-D or empty.
  Trajectory rollout(const DmpRolloutOptions& options) const;

 private:
  void updateOutput(PoseDmpState& state) const;
  void stepImpl(PoseDmpState& state, double dt, const PoseCoupling* coupling) const;

  OrientationMode mode_ = OrientationMode::kQuaternion;
  Dmp position_;
  QuaternionDmp orientation_;
  Dmp components_;
};

// Learns from a 7-column demonstration (x, y, z, qw, qx, qy, qz). Quaternions are
// normalised and made continuous (MakeQuaternionsContinuous) in both modes.
PoseDmp LearnPoseDmp(const Trajectory& demo, const DmpLearnOptions& options,
                     OrientationMode orientation);

}  // namespace tb
