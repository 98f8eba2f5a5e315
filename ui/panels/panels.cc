#include "ui/panels/panels.h"

namespace tb {

void AddWorkflowPanels(Workbench& workbench) {
  if (auto p = MakeRobotPanel(workbench)) workbench.addPanel(std::move(p));
  if (auto p = MakeRecordingPanel(workbench)) workbench.addPanel(std::move(p));
  if (auto p = MakeDmpPanel(workbench)) workbench.addPanel(std::move(p));
  if (auto p = MakeTeachPanel(workbench)) workbench.addPanel(std::move(p));
  if (auto p = MakeAmiPanel(workbench)) workbench.addPanel(std::move(p));
}

}  // namespace tb
