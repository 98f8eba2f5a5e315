// The workflow panels of the side area, created for a workbench.
#pragma once

#include <memory>

#include "ui/workbench.h"

namespace tb {

// Robot: teach mode, joint sliders, named poses.
std::unique_ptr<Panel> MakeRobotPanel(Workbench& workbench);
// Recording: record/stop, recordings browser, replay with a timeline, scripts.
std::unique_ptr<Panel> MakeRecordingPanel(Workbench& workbench);
// DMP editing, compliance and avoid-zone painting for bed bathing
// (RL for Robotic Assisted Tasks, n.d., §4.2-4.3, §5.3-5.4; docs/papers.md).
std::unique_ptr<Panel> MakeDmpPanel(Workbench& workbench);
// Kinesthetic frame-by-frame teaching for TeachMe phase 3 (TeachMe, n.d.), with a journal.
std::unique_ptr<Panel> MakeTeachPanel(Workbench& workbench);
// Adaptive motion imitation: adapt, train DDPG, replay with the R_m rule (the AMI workflow).
std::unique_ptr<Panel> MakeAmiPanel(Workbench& workbench);

// Adds every panel, the shell's tabs then the workflows' (the GUI and the
// headless mode call this).
void AddWorkflowPanels(Workbench& workbench);

}  // namespace tb
