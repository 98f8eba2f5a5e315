#include "ui/panels/robot_panel.h"

#include <algorithm>

#include <imgui.h>

#include "engine/core/error.h"

namespace tb {
namespace {

std::vector<std::string> DofNames(const RobotModel& m) {
  std::vector<std::string> names;
  for (int d = 0; d < m.numDofs(); ++d) names.push_back(m.dofJoint(d).name);
  return names;
}

}  // namespace

RobotPanel::RobotPanel(Workbench& wb) : wb_(wb) {
  wb_.onSceneOpened([this] { rebind(); });
  rebind();
}

void RobotPanel::rebind() {
  libraries_.clear();
  Simulation* sim = wb_.simulation();
  if (!sim) return;
  for (int r = 0; r < sim->numRobots(); ++r) {
    const SimRobot& robot = sim->robot(r);
    const std::string path = PoseLibraryPath(wb_.configDir(), robot.desc.name);
    std::vector<std::string> skipped;
    try {
      libraries_.push_back(LoadPoseLibrary(path, robot.desc.name, DofNames(robot.model), &skipped));
    } catch (const UserError& e) {
      wb_.post(Message::kWarning, std::string(e.what()) + " (ignoring the saved poses)");
      libraries_.push_back({robot.desc.name, DofNames(robot.model), {}});
    }
    if (!skipped.empty())
      wb_.post(Message::kWarning, path + ": " + std::to_string(skipped.size()) +
                                      " saved pose(s) are for another joint list and were skipped");
  }
}

void RobotPanel::draw() {
  Simulation* sim = wb_.simulation();
  if (!sim || sim->numRobots() == 0) {
    ImGui::TextWrapped("No robot in this scene.");
    return;
  }
  if (int(libraries_.size()) != sim->numRobots()) rebind();
  for (int r = 0; r < sim->numRobots(); ++r) {
    if (!ImGui::CollapsingHeader(sim->robot(r).desc.name.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) continue;
    ImGui::PushID(r);
    drawRobot(*sim, r);
    ImGui::PopID();
  }
  ImGui::TextWrapped("Drag a robot link with the left button in the 3D view: a spring pulls it while "
                     "running; while paused, IK poses the arm.");
}

void RobotPanel::drawRobot(Simulation& sim, int ri) {
  SimRobot& r = sim.robot(ri);
  World& w = sim.world();
  bool teach = w.teachMode(r.world_index);
  if (ImGui::Checkbox("teach mode", &teach))
    wb_.enqueue([this, ri, teach] {
      if (Simulation* s = wb_.simulation()) s->world().setTeachMode(s->robot(ri).world_index, teach);
    });
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("servo off, gravity compensated: push the arm by dragging its links");
  const Eigen::VectorXd q = w.q(r.world_index);
  for (int d = 0; d < r.model.numDofs(); ++d) {
    const Joint& j = r.model.dofJoint(d);
    float v = float(q[d]);
    const float lo = j.type == JointType::kContinuous ? -3.1416f : float(j.lower);
    const float hi = j.type == JointType::kContinuous ? 3.1416f : float(j.upper);
    ImGui::PushID(d);
    ImGui::SetNextItemWidth(150);
    bool changed = ImGui::SliderFloat("##s", &v, lo, hi, "%.3f");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(70);
    changed |= ImGui::InputFloat("##n", &v, 0, 0, "%.3f");
    ImGui::SameLine();
    if (ImGui::SmallButton("R")) {  // reset to the scene's initial value
      auto it = r.desc.initial_joints.find(j.name);
      v = std::clamp(it == r.desc.initial_joints.end() ? 0.0f : float(it->second), lo, hi);
      changed = true;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("reset %s to its initial value", j.name.c_str());
    ImGui::SameLine();
    ImGui::TextUnformatted(j.name.c_str());
    if (changed) {
      v = std::clamp(v, lo, hi);
      wb_.enqueue([this, ri, d, v] {
        Simulation* s = wb_.simulation();
        if (!s) return;
        Eigen::VectorXd qq = s->world().q(s->robot(ri).world_index);
        qq[d] = v;
        s->setJointPositions(ri, qq);
      });
    }
    ImGui::PopID();
  }
  ImGui::SetNextItemWidth(120);
  ImGui::InputText("##posename", pose_name_buf_, sizeof pose_name_buf_);
  ImGui::SameLine();
  if (ImGui::Button("Save pose")) {
    const std::string name = pose_name_buf_;
    wb_.enqueue([this, ri, name] { savePose(ri, name); });
  }
  if (size_t(ri) >= libraries_.size()) return;
  const auto& poses = libraries_[size_t(ri)].poses;
  for (size_t k = 0; k < poses.size(); ++k) {
    const auto& [name, values] = poses[k];
    ImGui::PushID(int(k));
    if (ImGui::SmallButton(name.c_str())) {
      const Eigen::VectorXd qq = Eigen::Map<const Eigen::VectorXd>(values.data(), Eigen::Index(values.size()));
      wb_.enqueue([this, ri, qq] {
        if (Simulation* s = wb_.simulation()) s->setJointPositions(ri, qq);
      });
    }
    ImGui::SameLine();
    ImGui::PopID();
  }
  ImGui::NewLine();
}

void RobotPanel::savePose(int ri, const std::string& name) {
  Simulation* sim = wb_.simulation();
  if (!sim || size_t(ri) >= libraries_.size()) return;
  const SimRobot& r = sim->robot(ri);
  const Eigen::VectorXd q = sim->world().q(r.world_index);
  PoseLibrary& lib = libraries_[size_t(ri)];
  lib.set(name, std::vector<double>(q.data(), q.data() + q.size()));
  try {
    SavePoseLibrary(PoseLibraryPath(wb_.configDir(), r.desc.name), lib);
    wb_.post(Message::kInfo, "saved pose '" + name + "' of " + r.desc.name);
  } catch (const UserError& e) {
    wb_.post(Message::kError, e.what());
  }
}

std::unique_ptr<Panel> MakeRobotPanel(Workbench& workbench) { return std::make_unique<RobotPanel>(workbench); }

}  // namespace tb
