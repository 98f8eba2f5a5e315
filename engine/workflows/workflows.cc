#include "engine/workflows/workflows.h"

#include "engine/workflows/ami/ddpg_estimator.h"
#include "engine/workflows/ami/multijoint_task.h"
#include "engine/workflows/ami/task.h"
#include "engine/workflows/bed_bathing/task.h"
#include "engine/workflows/teachme/task.h"

namespace tb {

void RegisterWorkflows() {
  RegisterBedBathingReplayDriver();
  RegisterTeachMeReplayDriver();
  RegisterDdpgEstimator();  // `ami adapt --method ddpg`
  RegisterAmiReplayDriver();
  RegisterAmiMultiJointDriver();
}

}  // namespace tb
