#include "engine/workflows/workflows.h"

#include "engine/workflows/bed_bathing/task.h"

namespace tb {

void RegisterWorkflows() {
  RegisterBedBathingReplayDriver();
}

}  // namespace tb
