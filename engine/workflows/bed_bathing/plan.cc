#include "engine/workflows/bed_bathing/plan.h"

#include <map>

#include "engine/core/error.h"

namespace tb {
namespace {

Eigen::Quaterniond quat(const Eigen::VectorXd& pose7) {
  return Eigen::Quaterniond(pose7[3], pose7[4], pose7[5], pose7[6]).normalized();
}

}  // namespace

Eigen::Quaterniond SegmentAlignment(const Trajectory& part, const Eigen::VectorXd& start, const Eigen::VectorXd& goal) {
  if (part.samples() < 2) return Eigen::Quaterniond::Identity();
  const Eigen::Vector3d from = (part.positions.row(part.samples() - 1).head<3>() - part.positions.row(0).head<3>()).transpose();
  const Eigen::Vector3d to = goal.head<3>() - start.head<3>();
  // below 1 cm of travel the direction is noise: keep the demo as it is
  if (from.norm() < 0.01 || to.norm() < 0.01) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond::FromTwoVectors(from, to).normalized();
}

Trajectory RotateTrajectory(const Trajectory& part, const Eigen::Quaterniond& turn) {
  Trajectory out = part;
  if (part.samples() == 0) return out;
  const Eigen::Vector3d pivot = part.positions.row(0).head<3>().transpose();
  const Eigen::Matrix3d r = turn.toRotationMatrix();
  Eigen::Vector4d prev = part.positions.row(0).tail<4>().transpose();
  for (Eigen::Index k = 0; k < part.samples(); ++k) {
    const Eigen::Vector3d p = part.positions.row(k).head<3>().transpose();
    out.positions.row(k).head<3>() = (pivot + r * (p - pivot)).transpose();
    const Eigen::VectorXd row = part.positions.row(k).transpose();
    Eigen::Quaterniond q = turn * quat(row);  // world-frame turn of the cloth
    Eigen::Vector4d c(q.w(), q.x(), q.y(), q.z());
    if (c.dot(prev) < 0) c = -c;  // keep the demo's sign continuity
    prev = c;
    out.positions.row(k).tail<4>() = c.transpose();
  }
  return out;
}

BedBathingPlan MakeBedBathingPlan(const WipeDemo& demo, const std::vector<WipeMotionSpec>& motions,
                                  const BedBathingPlanOptions& options) {
  if (!(options.tau_scale > 0)) ThrowUserError("--tau", "", "expected a positive duration scale");
  std::map<std::string, PoseDmp> learned;
  BedBathingPlan plan;
  for (const WipeMotionSpec& m : motions) {
    BedBathingMotion motion;
    motion.name = m.name;
    for (const WipeSegmentSpec& s : m.segments) {
      // the DMP's forcing term is in world units, not scaled by (goal - start):
      // a demo part learned along one direction and run along another pushes
      // sideways off the limb (the flexed forearm runs 90 deg from the straight
      // demo's). Each segment learns from the demo turned onto its own pair.
      Trajectory part = SegmentDemo(demo, s);
      const Eigen::Quaterniond turn = options.align_demo ? SegmentAlignment(part, s.start, s.goal)
                                                         : Eigen::Quaterniond::Identity();
      const bool aligned = turn.angularDistance(Eigen::Quaterniond::Identity()) > 1e-9;
      if (aligned) part = RotateTrajectory(part, turn);
      const std::string key = s.stroke + "/" + s.part + (aligned ? "/" + std::to_string(plan.size()) : "");
      if (!learned.count(key)) {
        DmpLearnOptions lo = options.dmp;
        lo.source = "demonstration " + s.stroke + "/" + s.part;
        learned.emplace(key, LearnPoseDmp(part, lo, options.orientation));
      }
      BedBathingSegment seg;
      seg.stroke = s.stroke;
      seg.part = s.part;
      seg.dmp = learned.at(key);
      seg.start = s.start;
      seg.goal = s.goal;
      seg.tau_s = options.tau_scale * seg.dmp.tau();
      motion.segments.push_back(std::move(seg));
    }
    plan.push_back(std::move(motion));
  }
  return plan;
}

}  // namespace tb
