// Registers every workflow's replay-script driver (the task types a script's
// "driver" block may name). Call once before reading any replay script.
#pragma once

namespace tb {

void RegisterWorkflows();

}  // namespace tb
