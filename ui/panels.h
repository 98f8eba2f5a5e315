// The workflow panels of the side area, created for a workbench.
#pragma once

#include <memory>

#include "ui/workbench.h"

namespace tb {

// Recording: record/stop, recordings browser, replay with a timeline (issue 4).
std::unique_ptr<Panel> MakeRecordingPanel(Workbench& workbench);
// DMP editing, compliance and avoid-zone painting (workflow B, issue 5).
std::unique_ptr<Panel> MakeDmpPanel(Workbench& workbench);

// Adds every workflow panel (the GUI and headless mode call this).
void AddWorkflowPanels(Workbench& workbench);

}  // namespace tb
