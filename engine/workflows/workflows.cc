#include "engine/workflows/workflows.h"

#include "engine/workflows/bed_bathing/task.h"
#include "engine/workflows/teachme/task.h"

namespace tb {

void RegisterWorkflows() {
  RegisterBedBathingReplayDriver();
  RegisterTeachMeReplayDriver();
}

}  // namespace tb
