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
                   "the preview physics needs the tool link named (it hangs on the wrist spring)");
  robot->drive.kinematic = true;
  robot->drive.compliant_link = desc.workflow.tool_link;
  robot->drive.wrist_stiffness = kPreviewWristStiffness;
  robot->drive.wrist_damping = kPreviewWristDamping;
  robot->drive.wrist_mass = kPreviewWristMass;
}

}  // namespace tb
