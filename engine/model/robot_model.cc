#include "engine/model/robot_model.h"

#include <algorithm>

#include "engine/core/error.h"

namespace tb {

int RobotModel::linkIndex(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == link_name) return static_cast<int>(i);
  return -1;
}

int RobotModel::jointIndex(const std::string& joint_name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == joint_name) return static_cast<int>(i);
  return -1;
}

std::vector<int> MatchJointColumns(const RobotModel& model, const std::string& robot_name,
                                   const std::vector<std::string>& names, const std::string& csv, int header_line,
                                   int first_column) {
  std::vector<int> dofs(names.size(), -1);
  size_t matched = 0;
  for (size_t k = 0; k < names.size(); ++k) {
    const int j = model.jointIndex(names[k]);
    if (j >= 0 && model.joints[size_t(j)].dof >= 0) {
      dofs[k] = model.joints[size_t(j)].dof;
      ++matched;
    }
  }
  if (matched == names.size()) return dofs;
  // the joints no column names: what a misspelt column was meant to be
  std::vector<std::string> missing;
  for (int d = 0; d < model.numDofs(); ++d)
    if (std::find(names.begin(), names.end(), model.dofJoint(d).name) == names.end()) missing.push_back(model.dofJoint(d).name);
  for (size_t k = 0; k < names.size(); ++k) {
    if (dofs[k] >= 0) continue;
    const std::string near = DidYouMean(names[k], missing);
    if (matched == 0 && near.empty()) continue;  // another robot's table, or by position
    std::string list;
    for (const std::string& m : missing) list += (list.empty() ? "" : ", ") + m;
    ThrowUserError(csv,
                   "line " + std::to_string(header_line) + ", column " + std::to_string(first_column + int(k)) + " ('" +
                       names[k] + "')",
                   "robot '" + robot_name + "' has no joint '" + names[k] + "'" + (near.empty() ? "" : "; " + near) +
                       (list.empty() ? " (every joint of it has a column already)"
                                     : " (its joints without a column: " + list + ")"));
  }
  std::fill(dofs.begin(), dofs.end(), -1);
  return dofs;
}

}  // namespace tb
