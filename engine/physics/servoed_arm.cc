#include "engine/physics/servoed_arm.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/physics/multibody.h"

namespace tb {

ServoedArm::ServoedArm(const RobotModel& model, const Eigen::Isometry3d& base, const Eigen::VectorXd& q0,
                       const Gains& gains) {
  const int n = model.numDofs();
  if (q0.size() != n || !q0.allFinite())
    throw std::invalid_argument("ServoedArm: robot '" + model.name + "': q0 must hold " + std::to_string(n) +
                                " finite values");
  if (!(gains.gain_timestep > 0) || !std::isfinite(gains.gain_timestep) || !(gains.kp_per_effort >= 0) ||
      !(gains.default_kp >= 0) || !(gains.min_body_mass > 0))
    throw std::invalid_argument("ServoedArm: robot '" + model.name +
                                "': the gain timestep and minimum body mass must be positive");

  // the arm's bodies and default gains as World makes them for a dynamic arm
  const Multibody mb = Multibody::Build(model, base, gains.min_body_mass);
  forest_ = mb.forest();
  for (const Multibody::Body& b : mb.bodies) {
    body_link_.push_back(b.link);
    body_com_.push_back(b.mass.com);
    body_dof_.push_back(b.dof);
  }
  body_of_link_ = mb.body_of_link;
  GainRule rule;
  rule.timestep = gains.gain_timestep;
  rule.kp_per_effort = gains.kp_per_effort;
  rule.default_kp = gains.default_kp;
  rule.kp = gains.kp;
  rule.kd = gains.kd;
  const ServoGains g = DefaultServoGains(mb, q0, rule);
  kp_ = g.kp;
  kd_ = g.kd;
  damping_ = Eigen::VectorXd::Zero(n);
  for (int d = 0; d < n; ++d) damping_[d] = std::max(0.0, model.dofJoint(d).damping);
  if (!kp_.allFinite() || !kd_.allFinite() || (kp_.array() < 0.0).any() || (kd_.array() < 0.0).any())
    throw std::invalid_argument("ServoedArm: robot '" + model.name + "': the servo gains must be finite and >= 0");
}

}  // namespace tb
