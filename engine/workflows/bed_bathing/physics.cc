#include "engine/workflows/bed_bathing/physics.h"

#include "engine/core/error.h"

namespace tb {

const char* bedBathingPhysicsName(BedBathingPhysics physics) {
  return physics == BedBathingPhysics::kPreview ? "preview" : "full";
}

BedBathingPhysics ParseBedBathingPhysics(const std::string& text, const std::string& file, const std::string& place) {
  if (text == "full") return BedBathingPhysics::kFull;
  if (text == "preview") return BedBathingPhysics::kPreview;
  ThrowUserError(file, place, "expected full or preview, got '" + text + "'");
}

void ApplyBedBathingPhysics(BedBathingPhysics physics, SceneDesc& desc) {
  RobotDesc* robot = WorkflowRobotDesc(desc);
  if (!robot) return;
  robot->drive = RobotDesc::Drive{};
  if (physics != BedBathingPhysics::kPreview) return;
  if (desc.workflow.tool_link.empty())
    ThrowUserError(desc.source_path, "workflow.tool_link",
                   "the preview physics needs the tool link named (it rides on the wrist)");
  robot->drive.kinematic = true;
  robot->drive.compliant_link = desc.workflow.tool_link;
  robot->drive.compliant_whole_group = true;
  robot->drive.wrist_from_arm = true;
  robot->drive.wrist_gain_timestep = kFullPhysicsTimestep;
  robot->drive.wrist_stiffness = kPreviewFallbackWristStiffness;
  robot->drive.wrist_damping = kPreviewFallbackWristDamping;
}

}  // namespace tb
